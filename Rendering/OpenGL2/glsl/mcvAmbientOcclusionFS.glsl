//VTK::System::Dec
//VTK::Output::Dec
// Ambient occlusion pass (paper 6.2): uniform hemisphere rays around the normal (the paper's flip
// under its strategy, else the exact warp, which keeps the sequence stratified), marched to the
// radius uAORadius (the settings' steps x step size) at the march's own step: the paper's few
// large steps miss thin occluders that the reference's exact test finds (AO bias of 0.3-7 % on
// the shared scans), and skipping makes the fine step cheap. A ray is open when no surface is
// crossed.
// The bent normal is the mean of (direction if open, else 0).
// Moments: 0 open fraction mean and count, 1 its M2, 2 bent-normal mean and count, 3 its M2.
//MCV::Shading::Dec
//MCV::Quad::Dec
// The march depth is not used here, so bricks may be skipped under any attenuation.
#define MCV_MARCH_IGNORES_DEPTH 1
//MCV::Volume::Dec
//MCV::Sampling::Dec
#define MCV_PASS_MOMENTS 4
//MCV::PassInputs::Dec
uniform int uRays;
uniform float uAORadius;

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 hitP = texelFetch(uHitPosition, px, 0);
  vec4 aoMean;
  vec4 aoM2;
  vec4 bentMean;
  vec4 bentM2;
  mcvKeepPreviousMoments(px, aoMean, aoM2, bentMean, bentM2);
  if (int(hitP.w) < 0 || !mcvPixelActive(px))
  {
    return;
  }
  vec3 n = texelFetch(uHitNormal, px, 0).xyz;
  uint pixel = mcvPixelKey(px);
  McvOrigin origin = mcvOrigin(mcvToIndex(hitP.xyz), int(hitP.w));
  vec3 o = origin.p;
  float count = 0.0f;
  vec3 openMean = vec3(0.0f);
  vec3 openM2 = vec3(0.0f);
  float bentCount = 0.0f;
  vec3 bMean = vec3(0.0f);
  vec3 bM2 = vec3(0.0f);
  for (int j = 0; j < uRays; ++j)
  {
    uint index = mcvFirstSample(aoMean, uRays) + uint(j);
    vec3 dir = mcvSampleOcclusionRay(MCV_STRATEGY, mcvSample2D(pixel, index, MCV_DIM_AO), n);
    vec3 d = uWorldToIndex * dir;
    float tHit;
    float depth = 0.0f;
    // Outside the box the volume is empty (DESIGN 1.1): the ray ends where it leaves the box,
    // not in the border's clamped extension (which made AO at a scan's cut faces too dark).
    float t0;
    float t1;
    bool open = !mcvClipBox(o, d, t0, t1) || t1 <= uRayOffset;
    if (!open)
    {
      int mask = mcvStartMask(origin, d);
      open = mcvMarch(o, d, uRayOffset, min(uAORadius, t1), uStep, mask, origin.iso, 0, tHit, depth) < 0;
    }
    mcvWelford(vec3(open ? 1.0f : 0.0f), count, openMean, openM2);
    mcvWelford(open ? dir : vec3(0.0f), bentCount, bMean, bM2);
  }
  vec4 outMean;
  vec3 outM2;
  mcvMergeMoments(aoMean, aoM2.xyz, openMean, openM2, count, outMean, outM2);
  gl_FragData[0] = outMean;
  gl_FragData[1] = vec4(outM2, 0.0f);
  mcvMergeMoments(bentMean, bentM2.xyz, bMean, bM2, bentCount, outMean, outM2);
  gl_FragData[2] = outMean;
  gl_FragData[3] = vec4(outM2, 0.0f);
}
