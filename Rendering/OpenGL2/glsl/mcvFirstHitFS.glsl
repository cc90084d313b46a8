//VTK::System::Dec
//VTK::Output::Dec
// First-hit pass (paper sec. 3): march each pixel-centre ray with step uStep from where it enters
// the volume, detect the first change of inside-ness of any surface, refine it by bisection, and
// store position and surface, the turned normal and signed gradient magnitude, and depth.
//MCV::Shading::Dec
//MCV::Quad::Dec
// The march depth is not used here, so bricks may be skipped under any attenuation.
#define MCV_MARCH_IGNORES_DEPTH 1
//MCV::Volume::Dec
//MCV::Camera::Dec

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  vec3 origin;
  vec3 dir;
  mcvCameraRay(gl_FragCoord.xy, origin, dir);
  vec3 o = mcvToIndex(origin);
  vec3 d = uWorldToIndex * dir;
  float t0;
  float t1;
  gl_FragData[0] = vec4(0.0f, 0.0f, 0.0f, -1.0f);
  gl_FragData[1] = vec4(0.0f);
  gl_FragData[2] = vec4(MCV_MISS_DEPTH, 0.0f, 0.0f, 0.0f);
  // The props drawn before the volume end the ray where they are (a box entered behind them is
  // hidden).
  float hidden = mcvSceneDepthLimit(gl_FragCoord.xy, dir);
  if (!mcvClipBox(o, d, t0, t1) || t1 < 0.0f || t0 > hidden)
  {
    return;
  }
  t1 = min(t1, hidden);
  float tHit = 0.0f;
  int surface = -1;
  float depth = 0.0f;
  // One exact sample where the ray enters (or at the eye, inside the box) serves the cap test and
  // the march's start.
  float start = max(t0, 0.0f);
  float entry = mcvSampleField(o + start * d);
  if (t0 > 0.0f)
  {
    // Entering from the empty exterior inside a surface: a cap.
    surface = mcvEntryCap(entry, mcvIsovalues(), MCV_SURFACES);
    tHit = t0;
  }
  if (surface < 0)
  {
    surface = mcvMarch(o, d, start, t1, uStep, mcvInsideMask(entry), mcvIsovalues(), uBisection, tHit, depth);
  }
  if (surface < 0)
  {
    return;
  }
  vec3 position = origin + tHit * dir;
  float signedGradient;
  vec3 n = mcvShadingNormal(mcvWorldGradient(o + tHit * d), -dir, uMinGradient, signedGradient);
  gl_FragData[0] = vec4(position, float(surface));
  gl_FragData[1] = vec4(n, signedGradient);
  gl_FragData[2] = vec4(tHit * dot(dir, uForward), 0.0f, 0.0f, 1.0f);
}
