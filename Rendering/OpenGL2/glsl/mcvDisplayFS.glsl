//VTK::System::Dec
//VTK::Output::Dec
// Shows a layer in the renderer's viewport: the running composite (alpha kept for misses without
// background), or one pass's running mean over the hit pixels (the sum of two for beauty).
// Radiance is encoded with the sRGB transfer curve, as the command line's PNG; normals are
// mapped from [-1, 1] to [0, 1] and shown linearly.
// VTK's conventions in a render window (Documentation/VTKMapper.md): a hit writes its depth, so
// props drawn after the volume composite with it; a miss leaves colour and depth as the renderer
// left them, except that the environment, where shown, replaces the renderer's background where
// no prop was drawn. An interactive frame rendered at a reduced size is brought up to the
// viewport by a depth- and normal-aware filter (mcvUpsampled).
//MCV::Shading::Dec
uniform sampler2D uLayer;
uniform sampler2D uSecondLayer;
uniform sampler2D uHitPosition;
uniform sampler2D uHitNormal;
uniform sampler2D uHitDepth;   // camera-space depth of the hit (hit.depth)
uniform sampler2D uSceneDepth; // camera-space depth of the props drawn before, 3.4e38 for none
uniform int uAddSecond;
uniform int uGrey;
uniform int uNormal;
uniform int uComposite;
uniform int uParallel;
uniform int uUpsample;        // the layers are smaller than the viewport
uniform vec2 uLayerSize;      // their size
uniform vec2 uClippingRange;  // the camera's near and far planes
in vec2 texCoord;

// Window depth in [0, 1] of camera-space depth z under the camera's projection.
float mcvWindowDepth(float z)
{
  float n = uClippingRange.x;
  float f = uClippingRange.y;
  float d = uParallel != 0 ? (z - n) / (f - n) : f * (z - n) / (z * (f - n));
  return clamp(d, 0.0f, 1.0f);
}

// The layer texel nearest to the fragment.
ivec2 mcvNearestTexel()
{
  return clamp(ivec2(floor(texCoord * uLayerSize)), ivec2(0), ivec2(uLayerSize) - 1);
}

// A joint bilateral upsampling (Kopf et al. 2007, with the first hit as the guide): the four
// layer texels around the fragment, each with its bilinear weight times its agreement with the
// nearest one: the same surface (a hit never blends with a miss), a depth within 2 % of it and a
// normal within about 30 degrees. The nearest texel's bilinear weight is at least 1/4, so the sum
// of weights is never 0.
vec4 mcvUpsampled(sampler2D layer)
{
  vec2 p = texCoord * uLayerSize - 0.5f;
  ivec2 base = ivec2(floor(p));
  vec2 f = p - floor(p);
  ivec2 nearest = mcvNearestTexel();
  float surface = texelFetch(uHitPosition, nearest, 0).w;
  float depth = texelFetch(uHitDepth, nearest, 0).r;
  vec3 normal = texelFetch(uHitNormal, nearest, 0).xyz;
  vec4 sum = vec4(0.0f);
  float total = 0.0f;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      ivec2 q = clamp(base + ivec2(i, j), ivec2(0), ivec2(uLayerSize) - 1);
      float w = (i == 1 ? f.x : 1.0f - f.x) * (j == 1 ? f.y : 1.0f - f.y);
      if (texelFetch(uHitPosition, q, 0).w != surface)
      {
        continue;
      }
      if (surface >= 0.0f)
      {
        float dz = abs(texelFetch(uHitDepth, q, 0).r - depth) / max(0.02f * depth, 1e-30f);
        float cosine = max(dot(texelFetch(uHitNormal, q, 0).xyz, normal), 0.0f);
        w *= exp(-dz * dz) * pow(cosine, 8.0f);
      }
      sum += w * texelFetch(layer, q, 0);
      total += w;
    }
  }
  return total > 0.0f ? sum / total : texelFetch(layer, nearest, 0);
}

vec4 mcvLayerAt(sampler2D layer)
{
  return uUpsample != 0 ? mcvUpsampled(layer) : texelFetch(layer, mcvNearestTexel(), 0);
}

void main()
{
  ivec2 nearest = mcvNearestTexel();
  bool hit = texelFetch(uHitPosition, nearest, 0).w >= 0.0f;
  bool propBehind = texture(uSceneDepth, texCoord).r < 3.0e38f;
  if (!hit && propBehind)
  {
    discard;
  }
  vec4 c = mcvLayerAt(uLayer);
  if (uAddSecond != 0)
  {
    c.rgb += mcvLayerAt(uSecondLayer).rgb;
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
  gl_FragDepth = hit ? mcvWindowDepth(texelFetch(uHitDepth, nearest, 0).r) : 1.0f;
  if (uNormal != 0)
  {
    gl_FragData[0] = vec4(0.5f * c.rgb + vec3(0.5f), alpha);
    return;
  }
  gl_FragData[0] = vec4(mcvEncodeSRGB(c.r), mcvEncodeSRGB(c.g), mcvEncodeSRGB(c.b), alpha);
}
