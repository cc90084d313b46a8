//VTK::System::Dec
//VTK::Output::Dec
// Beauty pass (paper 6.1): unshadowed environment lighting of the first hit, diffuse samples by
// the hemisphere flip and specular samples by the focus warp, merged into running moments.
// Moments: 0 diffuse mean and count, 1 its M2, 2 specular mean and count, 3 its M2.
//MCV::Shading::Dec
//MCV::Quad::Dec
//MCV::Camera::Dec
//MCV::Environment::Dec
//MCV::Sampling::Dec
//MCV::Material::Dec
#define MCV_PASS_MOMENTS 4
//MCV::PassInputs::Dec
uniform int uDiffuseSamples;
uniform int uSpecularSamples;

// One iteration of a lobe's samples (the specular lobe when `specular`, else the diffuse one)
// merged into its running moments.
void mcvBeautyLobe(bool specular, int samples, uint pixel, int k, vec3 n, vec3 v, float s, vec4 prevMean,
  vec4 prevM2, MCV_OUT(vec4) outMean, MCV_OUT(vec4) outM2)
{
  float count = 0.0f;
  vec3 mean = vec3(0.0f);
  vec3 m2 = vec3(0.0f);
  for (int j = 0; j < samples; ++j)
  {
    uint index = uint(uIteration * samples + j);
    vec3 dir;
    vec3 w = specular
      ? mcvSampleSpecular(n, v, uKs[k], s, uLobeThreshold, mcvUniformDirection(pixel, index, MCV_DIM_SPECULAR), uEstimator, dir)
      : mcvSampleDiffuse(n, uKd[k], mcvUniformDirection(pixel, index, MCV_DIM_DIFFUSE), uEstimator, dir);
    mcvWelford(w.x + w.y + w.z > 0.0f ? w * mcvEnvironment(dir) : vec3(0.0f), count, mean, m2);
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
  if (k < 0)
  {
    return;
  }
  uint pixel = mcvPixelKey(px);
  vec3 v = mcvViewDirection(hitP.xyz);
  vec4 mean;
  vec4 m2;
#if MCV_RUN_DIFFUSE
  mcvBeautyLobe(false, uDiffuseSamples, pixel, k, hitN.xyz, v, 0.0f, dMean, dM2, mean, m2);
  gl_FragData[0] = mean;
  gl_FragData[1] = m2;
#endif
#if MCV_RUN_SPECULAR
  mcvBeautyLobe(true, uSpecularSamples, pixel, k, hitN.xyz, v, mcvSpecularExponent(k, hitN.w), sMean, sM2, mean, m2);
  gl_FragData[2] = mean;
  gl_FragData[3] = m2;
#endif
}
