//VTK::System::Dec
//VTK::Output::Dec
// Eye path pass (section 7, computed once per view): backlit translucency, the environment seen
// through every transmissive surface behind the first hit (target 0), and the volume's emission
// reaching the eye (target 1): in front of the first hit (or through the whole box on a miss)
// and, weighted by 1 - w of the first surface, along the path behind it (mcvPathFS.glsl).
//MCV::Shading::Dec
//MCV::Quad::Dec
//MCV::Volume::Dec
//MCV::Camera::Dec
//MCV::Environment::Dec
//MCV::Material::Dec
//MCV::Path::Dec
//MCV::PassInputs::Dec

void main()
{
  MCV_KEEP_QUAD_ATTRIBUTE
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 hitP = texelFetch(uHitPosition, px, 0);
  vec4 hitN = texelFetch(uHitNormal, px, 0);
  int k = int(hitP.w);
  vec3 origin;
  vec3 dir;
  mcvCameraRay(gl_FragCoord.xy, origin, dir);
  vec3 emission = vec3(0.0f);
#if MCV_RUN_EMISSION
  vec3 o = mcvToIndex(origin);
  vec3 d = uWorldToIndex * dir;
  float b0;
  float b1;
  float depth = 0.0f;
  if (mcvClipBox(o, d, b0, b1))
  {
    // On a miss the emission reaches the eye from in front of the props drawn before the volume.
    float end = k >= 0 ? dot(hitP.xyz - origin, dir) : min(b1, mcvSceneDepthLimit(gl_FragCoord.xy, dir));
    mcvPathSegment(o, d, max(b0, 0.0f), end, emission, depth);
  }
#endif
  vec3 translucency = vec3(0.0f);
  if (k >= 0 && mcvTransmissive(k))
  {
    McvPathVertex p = McvPathVertex(hitP.xyz, hitN.xyz, mcvViewDirection(hitP.xyz), hitN.w, k);
    vec3 behind;
    translucency = mcvPathBehind(p, behind);
    emission += mcvVertexTransmission(p) * behind; // the first surface's 1 - w
  }
  gl_FragData[0] = vec4(translucency, 0.0f);
  gl_FragData[1] = vec4(emission, 0.0f);
}
