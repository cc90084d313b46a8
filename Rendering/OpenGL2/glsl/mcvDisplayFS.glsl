//VTK::System::Dec
//VTK::Output::Dec
// Shows a layer in the renderer's viewport: the running composite (alpha kept for misses without
// background), or one pass's running mean over the hit pixels (the sum of two for beauty).
// Radiance is encoded with the sRGB transfer curve, as the command line's PNG; normals are
// mapped from [-1, 1] to [0, 1] and shown linearly.
//MCV::Shading::Dec
uniform sampler2D uLayer;
uniform sampler2D uSecondLayer;
uniform sampler2D uHitPosition;
uniform int uAddSecond;
uniform int uGrey;
uniform int uNormal;
uniform int uComposite;
in vec2 texCoord;

void main()
{
  vec4 c = texture(uLayer, texCoord);
  if (uAddSecond != 0)
  {
    c.rgb += texture(uSecondLayer, texCoord).rgb;
  }
  if (uGrey != 0)
  {
    c.rgb = vec3(c.r);
  }
  float alpha = uComposite != 0 ? c.a : (texture(uHitPosition, texCoord).w >= 0.0f ? 1.0f : 0.0f);
  if (uNormal != 0)
  {
    gl_FragData[0] = vec4(0.5f * c.rgb + vec3(0.5f), alpha);
    return;
  }
  gl_FragData[0] = vec4(mcvEncodeSRGB(c.r), mcvEncodeSRGB(c.g), mcvEncodeSRGB(c.b), alpha);
}
