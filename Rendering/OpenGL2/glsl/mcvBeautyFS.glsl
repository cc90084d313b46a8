//VTK::System::Dec
//VTK::Output::Dec
// Beauty pass (paper 6.1): unshadowed environment lighting of the first hit, each lobe's light
// gathered under the sampling strategy (mcvLightFS.glsl), merged into running moments.
// Moments: 0 diffuse mean and count, 1 its M2, 2 specular mean and count, 3 its M2.
//MCV::Shading::Dec
//MCV::Quad::Dec
//MCV::Camera::Dec
//MCV::Environment::Dec
//MCV::Sampling::Dec
//MCV::Light::Dec
//MCV::Material::Dec
#define MCV_PASS_MOMENTS 4
//MCV::PassInputs::Dec
uniform int uDiffuseSamples;
uniform int uSpecularSamples;

// One iteration of a lobe's samples (drawn at dimension dim) merged into its running moments.
// The samples continue the pixel's own sequence (mcvFirstSample).
void mcvBeautyLobe(McvLobe lobe, uint dim, int samples, uint pixel, vec4 prevMean, vec4 prevM2,
  MCV_OUT(vec4) outMean, MCV_OUT(vec4) outM2)
{
  float count = 0.0f;
  vec3 mean = vec3(0.0f);
  vec3 m2 = vec3(0.0f);
  uint first = mcvFirstSample(prevMean, samples);
  for (int j = 0; j < samples; ++j)
  {
    mcvWelford(mcvGatherEnvironment(lobe, pixel, first + uint(j), dim), count, mean, m2);
  }
  vec3 merged;
  mcvMergeMoments(prevMean, prevM2.xyz, mean, m2, count, outMean, merged);
  outM2 = vec4(merged, 0.0f);
}

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 hitP = texelFetch(uHitPosition, px, 0);
  vec4 hitN = texelFetch(uHitNormal, px, 0);
  vec4 dMean;
  vec4 dM2;
  vec4 sMean;
  vec4 sM2;
  mcvKeepPreviousMoments(px, dMean, dM2, sMean, sM2);
  int k = int(hitP.w);
  if (k < 0 || !mcvPixelActive(px))
  {
    return;
  }
  uint pixel = mcvPixelKey(px);
  vec3 v = mcvViewDirection(hitP.xyz);
  vec4 mean;
  vec4 m2;
#if MCV_RUN_DIFFUSE
  mcvBeautyLobe(mcvDiffuseLobe(hitN.xyz, uKd[k]), MCV_DIM_DIFFUSE, uDiffuseSamples, pixel, dMean, dM2, mean, m2);
  gl_FragData[0] = mean;
  gl_FragData[1] = m2;
#endif
#if MCV_RUN_SPECULAR
  McvLobe specular = mcvSpecularLobe(hitN.xyz, v, uKs[k], mcvSpecularExponent(k, hitN.w), uLobeThreshold);
  mcvBeautyLobe(specular, MCV_DIM_SPECULAR, uSpecularSamples, pixel, sMean, sM2, mean, m2);
  gl_FragData[2] = mean;
  gl_FragData[3] = m2;
#endif
}
