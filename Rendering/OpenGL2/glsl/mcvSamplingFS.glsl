// mcvSamplingFS.glsl -- the sampling concern of the GPU passes, paired with the mapper's
// SetSamplingShaderParameters(): the random-number key of a pixel, the sequence (MCV_SEQUENCE in
// the key), the estimator, the lobe threshold, the firefly clamp, the adaptive-sampling mask and
// the paper's direction table.
#ifndef MCV_SAMPLING_FS_GLSL
#define MCV_SAMPLING_FS_GLSL
//MCV::ImageRows::Dec

uniform int uSeedValue; // GLSL 1.50 has no unsigned uniforms in VTK's setters
uniform int uWidth;
uniform int uEstimator;
uniform float uLobeThreshold;
uniform float uFireflyClamp;
// Adaptive sampling (MCV_ADAPTIVE): R > 0.5 where this iteration samples the pixel (uAdaptive =
// 1), else all.
#if MCV_ADAPTIVE
uniform int uAdaptive;
uniform sampler2D uActivePixels;
#endif
// The paper's pre-computed random directions (MCV_DIRECTION_TABLE_EDGE^3 texels, x fastest).
uniform sampler3D uDirections;

uint mcvSeed()
{
  return uint(uSeedValue);
}

// The key of a target's pixel, as the reference numbers the image's (rows bottom to top); the
// benchmark's variant gives every pixel pixel 0's numbers (vtkMCVolumeMapper::SamePixelSamples).
uint mcvPixelKey(ivec2 px)
{
#if MCV_SAME_PIXEL_SAMPLES
  return 0u;
#else
  return uint(px.x) + uint(uWidth) * uint(mcvTargetImageRow(px.y));
#endif
}

// The two uniform numbers of a sampling decision (pixel, sample, dimension): the sequence's, or
// the paper's table entry at the hashed index turned back into the numbers that give it, as the
// reference's U2().
vec2 mcvSample2D(uint pixel, uint sampleIndex, uint dimension)
{
#if MCV_DIRECTION_TEXTURE
  uint i = mcvDirectionTableIndex(pixel, sampleIndex, dimension, mcvSeed());
  uint edge = MCV_DIRECTION_TABLE_EDGE;
  return mcvUniformSphereInverse(
    texelFetch(uDirections, ivec3(int(i % edge), int((i / edge) % edge), int(i / (edge * edge))), 0).xyz);
#else
  return mcvSequence2D(MCV_SEQUENCE, pixel, sampleIndex, dimension, mcvSeed());
#endif
}

// Whether this iteration samples pixel px (adaptive sampling's mask).
bool mcvPixelActive(ivec2 px)
{
#if MCV_ADAPTIVE
  return uAdaptive == 0 || texelFetch(uActivePixels, px, 0).r > 0.5f;
#else
  return true;
#endif
}

#endif
