// mcvComposite.glsl -- section 6.4 compositing.
#ifndef MCV_COMPOSITE_GLSL
#define MCV_COMPOSITE_GLSL

// composite = w (beauty . ao) + (1 - w) below + emission, with w the Fresnel term or the first
// surface's opacity (DESIGN 1.8), `below` what shows through the first surface (sss and, where
// the plan runs it, translucency) and the volume's emission reaching the eye, already attenuated
// and weighted on its way.
MCV_FN vec3 mcvComposite(vec3 beauty, float ao, vec3 below, float w, vec3 emission)
{
  return w * ao * beauty + (1.0f - w) * below + emission;
}

// Display encoding of linear radiance: clamped to [0, 1], then the sRGB transfer curve (IEC
// 61966-2-1), as the command line's PNG and the GPU mapper's window show it.
MCV_FN float mcvEncodeSRGB(float linear)
{
  float x = clamp(linear, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * pow(x, 1.0f / 2.4f) - 0.055f;
}

#endif
