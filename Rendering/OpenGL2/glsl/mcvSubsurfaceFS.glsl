//VTK::System::Dec
//VTK::Output::Dec
// Subsurface scattering pass (paper 6.3). Accurate: transmit in the f_t lobe, march with
// attenuation to the next crossing, bounce diffusely there and march out without turning, each
// crossed surface filtering by its kt. Fast (MCV_SSS_FAST): light the second hit directly, the
// way back costing what the way in did. The light at the second hit is gathered under the
// sampling strategy (mcvLightFS.glsl). Layered (uLayer = j > 0): the same below the eye path's
// vertex j (mcvPathVertexAt), weighted by the path above it and 1 - w there, on dimensions of its
// own.
// Moments: 0 mean and count, 1 M2.
//MCV::Shading::Dec
//MCV::Quad::Dec
//MCV::Volume::Dec
//MCV::Camera::Dec
//MCV::Environment::Dec
//MCV::Sampling::Dec
//MCV::Light::Dec
//MCV::Material::Dec
//MCV::Path::Dec
//MCV::PassInputs::Dec
uniform int uPrimary;
uniform int uSecondary;
uniform int uLayer;
// The layer's offset of every random dimension (MCV_DIM_LAYER).
uint mcvLayerDimension()
{
  return uint(uLayer) * MCV_DIM_LAYER;
}

// kt^n by channel (pow(0, 0) is undefined in GLSL).
vec3 mcvPower(vec3 kt, int n)
{
  return n == 0 ? vec3(1.0f) : pow(kt, vec3(float(n)));
}

// Accurate variant: the throughput of leaving the volume from the second crossing x2 along world
// direction outDir without turning: the medium attenuates, each crossed surface filters by its kt;
// a path of MCV_MAX_EXIT_CROSSINGS crossings is absorbed.
vec3 mcvExitThroughput(McvOrigin x2, vec3 outDir)
{
  vec3 e = uWorldToIndex * outDir;
  float e0;
  float e1;
  vec3 throughput = vec3(1.0f);
  if (!mcvClipBox(x2.p, e, e0, e1))
  {
    return throughput;
  }
  // Past the offset that leaves x2's surface, one march through every crossing (the steps tile
  // the path); a surface that transmits nothing ends it.
  float depth = mcvStepDepth(x2.p, e, 0.0f, uRayOffset);
  int opaque = 0;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    opaque |= mcvPositive(uKt[k]) ? 0 : 1 << k;
  }
  ivec4 crossings;
  if (mcvMarchThrough(x2.p, e, uRayOffset, e1, uStep, mcvStartMask(x2, e), x2.iso, opaque,
        crossings, depth) >= 0)
  {
    return vec3(0.0f);
  }
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    throughput *= mcvPower(uKt[k], crossings[k]);
  }
  return throughput * exp(-depth);
}

// The environment's light reaching `from` along world direction dir through the medium, or
// nothing where a surface is crossed first (the reference's EscapingLight()).
vec3 mcvEscapingLight(McvOrigin from, vec3 dir)
{
  vec3 o = from.p;
  vec3 d = uWorldToIndex * dir;
  float t0;
  float t1;
  float depth = 0.0f;
  float tHit;
  bool crossed = mcvClipBox(o, d, t0, t1) &&
    mcvMarch(o, d, uRayOffset, t1, uStep, mcvStartMask(from, d), from.iso, 0, tHit, depth) >= 0;
  return crossed ? vec3(0.0f) : exp(-depth) * mcvEnvironment(dir);
}

// The mean light of the secondary samples at the second crossing x2 (index space, surface
// `second`, reached along dir): the bounce that leaves the volume (accurate), or the diffuse and
// specular lobes lit directly (fast).
vec3 mcvSecondHitLight(uint pixel, uint index, vec3 x2, vec3 dir, int second)
{
  float g2;
  vec3 n2 = mcvShadingNormal(mcvWorldGradient(x2), -dir, uMinGradient, g2);
#if !MCV_SSS_FAST
  McvOrigin exit = mcvOrigin(x2, second);
#endif
  McvLobe diffuse = mcvDiffuseLobe(n2, uKd[second]);
  vec3 sum = vec3(0.0f);
  for (int m = 0; m < uSecondary; ++m)
  {
    uint sub = index * uint(uSecondary) + uint(m);
#if MCV_SSS_FAST
    sum += mcvGatherEnvironment(diffuse, pixel, sub, MCV_DIM_SSS_DIFFUSE + mcvLayerDimension());
    sum += mcvGatherEnvironment(mcvSpecularLobe(n2, -dir, uKs[second], uExponent[second], uLobeThreshold), pixel, sub, MCV_DIM_SSS_SPECULAR + mcvLayerDimension());
#else
    vec3 dirA;
    vec3 ownA;
    vec3 wA;
    vec3 dirB;
    vec3 wB;
    mcvGatherDirections(diffuse, pixel, sub, MCV_DIM_SSS_DIFFUSE + mcvLayerDimension(), dirA, ownA, wA, dirB, wB);
    if (mcvPositive(wA))
    {
      sum += mcvLightTerm(wA, mcvExitThroughput(exit, dirA) * mcvEnvironment(dirA));
    }
    if (mcvPositive(wB))
    {
      sum += mcvLightTerm(wB, mcvExitThroughput(exit, dirB) * mcvEnvironment(dirB));
    }
#endif
  }
  return sum / float(uSecondary);
}

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 hitP = texelFetch(uHitPosition, px, 0);
  vec4 hitN = texelFetch(uHitNormal, px, 0);
  vec4 prevMean;
  vec4 prevM2;
  vec4 unused2;
  vec4 unused3;
  mcvKeepPreviousMoments(px, prevMean, prevM2, unused2, unused3);
  int k = int(hitP.w);
  if (k < 0 || !mcvTransmissive(k) || !mcvPixelActive(px))
  {
    return;
  }
  McvPathVertex vertex = McvPathVertex(hitP.xyz, hitN.xyz, mcvViewDirection(hitP.xyz), hitN.w, k);
  vec3 layerWeight = vec3(1.0f);
  if (uLayer > 0 && !mcvPathVertexAt(vertex, uLayer, layerWeight))
  {
    return;
  }
  k = vertex.k;
  uint pixel = mcvPixelKey(px);
  vec3 axis;
  mcvTransmissionAxis(vertex.v, vertex.n, vertex.g, uIor[k], axis); // total internal reflection takes t = r
  McvLobe transmission = mcvTransmissionLobe(axis, uKt[k], uTransmissionExponent[k], uLobeThreshold);
  McvOrigin origin = mcvOrigin(mcvToIndex(vertex.x), k);
  vec3 o = origin.p;
  float count = 0.0f;
  vec3 mean = vec3(0.0f);
  vec3 m2 = vec3(0.0f);
  for (int j = 0; j < uPrimary; ++j)
  {
    uint index = mcvFirstSample(prevMean, uPrimary) + uint(j);
    // The transmitted light splits in two: what escapes the volume straight to the environment
    // (environment light, sampled by the strategy: MIS against a probe's windows), and what
    // reaches another crossing and scatters back (sampled by the lobe alone).
    vec3 dir;
    vec3 lobe;
    vec3 escapeWeight;
    vec3 envDir;
    vec3 envWeight;
    mcvGatherDirections(transmission, pixel, index, MCV_DIM_SSS_LOBE + mcvLayerDimension(), dir, lobe, escapeWeight, envDir, envWeight);
    vec3 value = mcvPositive(envWeight) ? mcvLightTerm(envWeight, mcvEscapingLight(origin, envDir)) : vec3(0.0f);
    if (mcvPositive(lobe))
    {
      vec3 d = uWorldToIndex * dir;
      float t0;
      float t1;
      bool inBox = mcvClipBox(o, d, t0, t1);
      float depth = 0.0f;
      float tSecond;
      int second = inBox ? mcvMarch(o, d, uRayOffset, t1, uStep, mcvStartMask(origin, d),
                             origin.iso, uBisection, tSecond, depth)
                         : -1;
      if (second < 0)
      {
        // Nothing more to scatter from: the light shines straight through.
        value += mcvPositive(escapeWeight) ? mcvLightTerm(escapeWeight, exp(-depth) * mcvEnvironment(dir)) : vec3(0.0f);
      }
      else
      {
        float t1In = exp(-depth);
#if MCV_SSS_FAST
        vec3 back = mcvFastSubsurfaceReturn(t1In, uKt[k]);
#else
        vec3 back = vec3(1.0f);
#endif
        value += lobe * t1In * back * mcvSecondHitLight(pixel, index, o + tSecond * d, dir, second);
      }
    }
    mcvWelford(layerWeight * value, count, mean, m2);
  }
  vec4 outMean;
  vec3 outM2;
  mcvMergeMoments(prevMean, prevM2.xyz, mean, m2, count, outMean, outM2);
  gl_FragData[0] = outMean;
  gl_FragData[1] = vec4(outM2, 0.0f);
}
