// mcvComposite.glsl -- section 6.4 compositing.
#ifndef MCV_COMPOSITE_GLSL
#define MCV_COMPOSITE_GLSL

// composite = w (beauty . ao) + (1 - w) sss, with w the Fresnel term or the first surface's
// opacity (DESIGN 1.8).
MCV_FN vec3 mcvComposite(vec3 beauty, float ao, vec3 sss, float w)
{
  return w * ao * beauty + (1.0f - w) * sss;
}

#endif
