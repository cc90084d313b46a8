// mcvMaterialFS.glsl -- the material concern of the GPU passes, paired with the mapper's
// SetMaterialShaderParameters(): the snapshot's materials (mcv::Material), one entry a surface.
#ifndef MCV_MATERIAL_FS_GLSL
#define MCV_MATERIAL_FS_GLSL

uniform vec3 uKd[4];
uniform vec3 uKs[4];
uniform vec3 uKt[4];
uniform float uExponent[4];
uniform float uTransmissionExponent[4];
uniform float uExponentGradientScale[4];
uniform float uIor[4];
uniform float uF0[4];
uniform float uOpacity[4];
// Composite weights: the opacity (1) or the Fresnel term (0).
uniform int uOpacityWeight;

bool mcvTransmissive(int k)
{
  return uKt[k].x + uKt[k].y + uKt[k].z > 0.0f;
}

// The specular exponent at a hit: s, or s |g| scale with the gradient-scaled exponent (Fig. 5).
float mcvSpecularExponent(int k, float signedGradient)
{
  return mcvGradientScaledExponent(uExponent[k], signedGradient, uExponentGradientScale[k]);
}

#endif
