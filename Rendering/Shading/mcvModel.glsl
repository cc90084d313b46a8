// mcvModel.glsl -- the model's decisions where the paper is silent (Documentation/Model.md),
// each written once for both renderers: the image plane and a render's rows in it, the cap at the box entry, the
// transmission axis, the fast subsurface return, the composite weight and its variance, the
// transmission of a crossing along the eye path, the emission of a piece of path, the environment's
// rotation, and the constants they share.
#ifndef MCV_MODEL_GLSL
#define MCV_MODEL_GLSL

// Camera-space depth of a pixel that hits nothing: finite, as compositors expect (Blender's).
#define MCV_MISS_DEPTH 1e10f
// A subsurface exit path that crosses more surfaces than this is taken as absorbed.
#define MCV_MAX_EXIT_CROSSINGS 64

// The image-plane point of a pixel centre (x + 1/2, y + 1/2) of an image of `size` pixels, at
// unit distance for a perspective camera (halfHeight = tan(angle / 2)) or in world units for a
// parallel one (halfHeight = the parallel scale); aspect = width / height.
MCV_FN vec2 mcvImagePlanePoint(vec2 pixelCentre, vec2 size, float halfHeight, float aspect)
{
  return vec2((2.0f * pixelCentre.x / size.x - 1.0f) * halfHeight * aspect,
    (2.0f * pixelCentre.y / size.y - 1.0f) * halfHeight);
}

// The image row of row `row` of a render that covers the image's rows first, first + stride,
// first + 2 stride, ... (tile-parallel rendering interleaves the ranks' rows, so that each gets
// its share of the object; one process: first 0, stride 1).
MCV_FN int mcvImageRow(int row, int first, int stride)
{
  return first + stride * row;
}

// The box's exterior is below every isovalue, so a ray entering the box where s >= c_k is
// inside surface k there: it hits a cap of the outermost such surface, the lowest isovalue.
// Returns its index, or -1 when the entry point is outside every surface.
MCV_FN int mcvEntryCap(float s, vec4 isovalues, int surfaces)
{
  int cap = -1;
  for (int k = 0; k < surfaces; ++k)
  {
    if (s >= isovalues[k] && (cap < 0 || isovalues[k] < isovalues[cap]))
    {
      cap = k;
    }
  }
  return cap;
}

// The axis of the transmission lobe at a hit seen along -v with normal n (DESIGN 1.6): -v, or
// the refraction of -v when the surface has an index of refraction (the side where s > c has
// index ior; the ray enters it when the gradient was turned towards the viewer, signed |g| < 0).
// A flagged zero gradient does not refract. Returns false on total internal reflection, where
// the axis is the mirror direction.
MCV_FN bool mcvTransmissionAxis(vec3 v, vec3 n, float signedGradient, float ior, MCV_OUT(vec3) axis)
{
  axis = -v;
  if (ior == 1.0f || signedGradient == 0.0f)
  {
    return true;
  }
  float etaRatio = signedGradient < 0.0f ? 1.0f / ior : ior;
  return mcvRefract(v, n, etaRatio, axis);
}

// Fast subsurface variant (paper 6.3): the way back out costs what the way in did, the medium's
// transmittance and the first surface's kt once more (the paper squares the accumulated
// attenuation).
MCV_FN vec3 mcvFastSubsurfaceReturn(float transmittanceIn, vec3 kt)
{
  return transmittanceIn * kt;
}

// The specular exponent at a hit (paper Fig. 5): s, or s |g| scale where the material scales it
// with the gradient magnitude (scale > 0).
MCV_FN float mcvGradientScaledExponent(float s, float signedGradient, float scale)
{
  return scale > 0.0f ? s * abs(signedGradient) * scale : s;
}

// The composite's weight w (DESIGN 1.8): the Fresnel term, or the surface's opacity, of a
// transmissive first surface; 1 on an opaque one (nothing of the subsurface shows through it).
MCV_FN float mcvCompositeWeight(bool transmissive, bool opacityWeight, float opacity, float fresnel)
{
  return transmissive ? (opacityWeight ? opacity : fresnel) : 1.0f;
}

// What a transmissive crossing behind the first hit passes on of the light from below it towards
// the eye (layered compositing back to front, paper 6.4; backlit translucency, section 7):
// 1 - w, with w its compositing weight for the normal n turned towards v, the direction the path
// came from. Light transmitted through it is filtered by (1 - w) kt; light scattered below it
// (its subsurface layer, whose lobe carries kt) by 1 - w. The first hit's own weight is the
// composite's, applied there.
MCV_FN float mcvPathTransmission(vec3 n, vec3 v, float ior, float f0, bool opacityWeight,
  float opacity)
{
  float fresnel = mcvFresnelSchlick(dot(n, v), mcvFresnelF0(ior, f0));
  return 1.0f - mcvCompositeWeight(true, opacityWeight, opacity, fresnel);
}

// Volume emission over one piece of a path of length h where the extinction sigma and the
// emission epsilon are constant: what reaches the piece's near end is
//   integral_0^h epsilon e^(-sigma t) dt = epsilon h E(sigma h),  E(x) = (1 - e^-x) / x,
// i.e. epsilon / sigma (1 - e^(-sigma h)), and epsilon h as sigma -> 0. Below x = 0.2 the series
// to x^5 (truncation x^6 / 5040 < 2e-8; the closed form there would lose 1 - e^-x to rounding:
// no 0/0, no cancellation); E -> 1 / x in a stiff medium.
MCV_FN float mcvEmissionFactor(float x)
{
  if (x < 0.2f)
  {
    return 1.0f - x * (1.0f / 2.0f - x * (1.0f / 6.0f - x * (1.0f / 24.0f - x * (1.0f / 120.0f - x / 720.0f))));
  }
  return (1.0f - exp(-x)) / x;
}

// Variance of w (beauty ao) + (1 - w) sss by the delta method, for independent passes:
// w^2 (ao^2 Var[beauty] + beauty^2 Var[ao]) + (1 - w)^2 Var[sss].
MCV_FN vec3 mcvCompositeVariance(vec3 beauty, vec3 beautyVariance, float ao, float aoVariance,
  vec3 sssVariance, float w)
{
  return w * w * (ao * ao * beautyVariance + beauty * beauty * aoVariance) +
    (1.0f - w) * (1.0f - w) * sssVariance;
}

// A world direction in the environment's own frame: the environment is turned by `rotation`
// (radians) about +Z, so the direction turns by -rotation.
MCV_FN vec3 mcvEnvironmentFrame(vec3 w, float rotation)
{
  float c = cos(rotation);
  float s = sin(rotation);
  return vec3(c * w.x + s * w.y, -s * w.x + c * w.y, w.z);
}

#endif
