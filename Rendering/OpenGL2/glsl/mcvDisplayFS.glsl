//VTK::System::Dec
//VTK::Output::Dec
// Shows the running composite in the renderer's viewport.
uniform sampler2D uComposite;
in vec2 texCoord;

void main()
{
  gl_FragData[0] = texture(uComposite, texCoord);
}
