//VTK::System::Dec
//VTK::Output::Dec
// Composite pass (paper 6.4): w (beauty ao) + (1 - w) (sss + sss.1 + ... + translucency) +
// emission, w the
// Fresnel term or the opacity of a transmissive first surface and 1 on an opaque one; misses show
// the environment (or alpha 0) and the emission.
// Also writes the composite's delta-method variance and the Fresnel layer.
//MCV::Shading::Dec
//MCV::Quad::Dec
//MCV::Camera::Dec
//MCV::Environment::Dec
//MCV::Material::Dec
//MCV::PassInputs::Dec
uniform sampler2D uDiffuseMean;
uniform sampler2D uDiffuseM2;
uniform sampler2D uSpecularMean;
uniform sampler2D uSpecularM2;
uniform sampler2D uAOMean;
uniform sampler2D uAOM2;
uniform sampler2D uSSSMean;
uniform sampler2D uSSSM2;
uniform sampler2D uSSS1Mean;
uniform sampler2D uSSS1M2;
uniform sampler2D uSSS2Mean;
uniform sampler2D uSSS2M2;
uniform sampler2D uSSS3Mean;
uniform sampler2D uSSS3M2;

// Adds a subsurface layer's mean and the variance of its mean.
void mcvAddLayer(sampler2D mean, sampler2D m2, ivec2 px, MCV_INOUT(vec3) sum, MCV_INOUT(vec3) variance)
{
  vec4 m = texelFetch(mean, px, 0);
  sum += m.xyz;
  variance += mcvVarianceOfMean(texelFetch(m2, px, 0).xyz, m.w);
}
uniform int uShowBackground;
// The eye path (translucency, emission), where the plan runs it.
uniform sampler2D uTranslucency;
uniform sampler2D uEmission;

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 hitP = texelFetch(uHitPosition, px, 0);
  int k = int(hitP.w);
  vec3 emission = vec3(0.0f);
#if MCV_RUN_EMISSION
  emission = texelFetch(uEmission, px, 0).rgb;
#endif
  if (k < 0)
  {
    vec3 origin;
    vec3 dir;
    mcvCameraRay(gl_FragCoord.xy, origin, dir);
    gl_FragData[0] = uShowBackground != 0 ? vec4(mcvEnvironment(dir) + emission, 1.0f) : vec4(emission, 0.0f);
    gl_FragData[1] = vec4(0.0f);
    return;
  }
  vec3 n = texelFetch(uHitNormal, px, 0).xyz;
  vec3 v = mcvViewDirection(hitP.xyz);
  float F = mcvFresnelSchlick(dot(n, v), mcvFresnelF0(uIor[k], uF0[k]));
  vec3 beauty = vec3(0.0f);
  vec3 beautyVar = vec3(0.0f);
  float ao = 1.0f;
  float aoVar = 0.0f;
  vec3 sss = vec3(0.0f);
  vec3 sssVar = vec3(0.0f);
#if MCV_RUN_DIFFUSE
  vec4 dm = texelFetch(uDiffuseMean, px, 0);
  beauty += dm.xyz;
  beautyVar += mcvVarianceOfMean(texelFetch(uDiffuseM2, px, 0).xyz, dm.w);
#endif
#if MCV_RUN_SPECULAR
  vec4 sm = texelFetch(uSpecularMean, px, 0);
  beauty += sm.xyz;
  beautyVar += mcvVarianceOfMean(texelFetch(uSpecularM2, px, 0).xyz, sm.w);
#endif
#if MCV_RUN_AO
  vec4 am = texelFetch(uAOMean, px, 0);
  ao = am.x;
  aoVar = mcvVarianceOfMean(texelFetch(uAOM2, px, 0).xyz, am.w).x;
#endif
  // Layered SSS composited back to front: each layer already carries the path above it.
#if MCV_RUN_SSS
  mcvAddLayer(uSSSMean, uSSSM2, px, sss, sssVar);
#endif
#if MCV_SSS_LAYERS > 1
  mcvAddLayer(uSSS1Mean, uSSS1M2, px, sss, sssVar);
#endif
#if MCV_SSS_LAYERS > 2
  mcvAddLayer(uSSS2Mean, uSSS2M2, px, sss, sssVar);
#endif
#if MCV_SSS_LAYERS > 3
  mcvAddLayer(uSSS3Mean, uSSS3M2, px, sss, sssVar);
#endif
#if MCV_RUN_TRANSLUCENCY
  sss += texelFetch(uTranslucency, px, 0).rgb;
#endif
  float w = mcvCompositeWeight(mcvTransmissive(k), uOpacityWeight != 0, uOpacity[k], F);
  gl_FragData[0] = vec4(mcvComposite(beauty, ao, sss, w, emission), 1.0f);
  gl_FragData[1] = vec4(mcvCompositeVariance(beauty, beautyVar, ao, aoVar, sssVar, w), F);
}
