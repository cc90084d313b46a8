//VTK::System::Dec
//VTK::Output::Dec
// Shows a layer in the renderer's viewport: the running composite (alpha kept for misses without
// background), or one pass's running mean over the hit pixels (the sum of two for beauty).
// Radiance is encoded with the sRGB transfer curve, as the command line's PNG; normals are
// mapped from [-1, 1] to [0, 1] and shown linearly.
// VTK's conventions in a render window (Documentation/VTKMapper.md): a hit writes its depth, so
// props drawn after the volume composite with it; a miss leaves colour and depth as the renderer
// left them, except that the environment, where shown, replaces the renderer's background where
// no prop was drawn.
//MCV::Shading::Dec
uniform sampler2D uLayer;
uniform sampler2D uSecondLayer;
uniform sampler2D uHitPosition;
uniform sampler2D uHitDepth;   // camera-space depth of the hit (hit.depth)
uniform sampler2D uSceneDepth; // camera-space depth of the props drawn before, 3.4e38 for none
uniform int uAddSecond;
uniform int uGrey;
uniform int uNormal;
uniform int uComposite;
uniform int uParallel;
uniform vec2 uClippingRange; // the camera's near and far planes
in vec2 texCoord;

// Window depth in [0, 1] of camera-space depth z under the camera's projection.
float mcvWindowDepth(float z)
{
  float n = uClippingRange.x;
  float f = uClippingRange.y;
  float d = uParallel != 0 ? (z - n) / (f - n) : f * (z - n) / (z * (f - n));
  return clamp(d, 0.0f, 1.0f);
}

void main()
{
  bool hit = texture(uHitPosition, texCoord).w >= 0.0f;
  bool propBehind = texture(uSceneDepth, texCoord).r < 3.0e38f;
  if (!hit && propBehind)
  {
    discard;
  }
  vec4 c = texture(uLayer, texCoord);
  if (uAddSecond != 0)
  {
    c.rgb += texture(uSecondLayer, texCoord).rgb;
  }
  if (uGrey != 0)
  {
    c.rgb = vec3(c.r);
  }
  float alpha = uComposite != 0 ? c.a : (hit ? 1.0f : 0.0f);
  if (alpha <= 0.0f)
  {
    discard;
  }
  gl_FragDepth = hit ? mcvWindowDepth(texture(uHitDepth, texCoord).r) : 1.0f;
  if (uNormal != 0)
  {
    gl_FragData[0] = vec4(0.5f * c.rgb + vec3(0.5f), alpha);
    return;
  }
  gl_FragData[0] = vec4(mcvEncodeSRGB(c.r), mcvEncodeSRGB(c.g), mcvEncodeSRGB(c.b), alpha);
}
