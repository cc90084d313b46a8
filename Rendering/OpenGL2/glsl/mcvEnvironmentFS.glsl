// mcvEnvironmentFS.glsl -- the environment concern of the GPU passes, paired with the mapper's
// SetEnvironmentShaderParameters(): the sky, a constant, or the equirectangular float texture.
#ifndef MCV_ENVIRONMENT_FS_GLSL
#define MCV_ENVIRONMENT_FS_GLSL

uniform float uEnvIntensity;
uniform float uEnvRotation;
uniform vec3 uEnvColor;
uniform sampler2D uEnvMap;
uniform ivec2 uEnvSize;

// L_env(w): the analytic sky, a constant, or an equirectangular map with the reference's
// bilinear lookup between texel centres (wrapping in u).
vec3 mcvEnvironment(vec3 w)
{
#if MCV_ENVIRONMENT == 0
  return uEnvIntensity * mcvSkyRadiance(mcvEnvironmentFrame(w, uEnvRotation));
#elif MCV_ENVIRONMENT == 1
  return uEnvIntensity * uEnvColor;
#else
  vec2 uv = mcvDirectionToEquirect(w, uEnvRotation);
  float x = uv.x * float(uEnvSize.x) - 0.5f;
  float y = clamp(uv.y * float(uEnvSize.y) - 0.5f, 0.0f, float(uEnvSize.y - 1));
  float x0f = floor(x);
  float y0f = floor(y);
  float fx = x - x0f;
  float fy = y - y0f;
  int x0 = int(x0f);
  int x1 = x0 + 1;
  // Wrap in u (GLSL leaves % of negative integers undefined).
  x0 -= uEnvSize.x * int(floor(float(x0) / float(uEnvSize.x)));
  x1 -= uEnvSize.x * int(floor(float(x1) / float(uEnvSize.x)));
  int y0 = int(y0f);
  int y1 = min(y0 + 1, uEnvSize.y - 1);
  vec3 a = mix(texelFetch(uEnvMap, ivec2(x0, y0), 0).rgb, texelFetch(uEnvMap, ivec2(x1, y0), 0).rgb, fx);
  vec3 b = mix(texelFetch(uEnvMap, ivec2(x0, y1), 0).rgb, texelFetch(uEnvMap, ivec2(x1, y1), 0).rgb, fx);
  return uEnvIntensity * mix(a, b, fy);
#endif
}

#endif
