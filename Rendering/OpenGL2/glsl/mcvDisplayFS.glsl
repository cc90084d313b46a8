//VTK::System::Dec
//VTK::Output::Dec
// Shows the running composite in the renderer's viewport, linear radiance encoded with the sRGB
// transfer curve (as the command line's PNG), alpha kept for misses without background.
uniform sampler2D uComposite;
in vec2 texCoord;

void main()
{
  vec4 c = texture(uComposite, texCoord);
  vec3 x = clamp(c.rgb, vec3(0.0f), vec3(1.0f));
  vec3 srgb = mix(12.92f * x, 1.055f * pow(x, vec3(1.0f / 2.4f)) - 0.055f, step(vec3(0.0031308f), x));
  gl_FragData[0] = vec4(srgb, c.a);
}
