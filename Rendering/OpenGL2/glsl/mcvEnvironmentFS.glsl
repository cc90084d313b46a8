// mcvEnvironmentFS.glsl -- the environment concern of the GPU passes, paired with the mapper's
// SetEnvironmentShaderParameters(): the sky, a constant, or the equirectangular float texture,
// and its importance sampling from the tables of mcv::EnvironmentDistribution.
#ifndef MCV_ENVIRONMENT_FS_GLSL
#define MCV_ENVIRONMENT_FS_GLSL

// Environment texture fetches count as kind 3 in the fetch-counting variant (mcvVolumeFS.glsl).
#ifndef MCV_COUNT_FETCHES_OF
#define MCV_COUNT_FETCHES_OF(kind, n)
#endif

uniform float uEnvIntensity;
uniform float uEnvRotation;
uniform vec3 uEnvColor;
uniform sampler2D uEnvMap;
uniform ivec2 uEnvSize;
// Sampling tables: row j < H the conditional cdf of row j (R) and the cells' (u, v) density
// (G), row H the marginal cdf (R); uEnvSamplingSize = (W, H).
uniform sampler2D uEnvSampling;
uniform ivec2 uEnvSamplingSize;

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
  MCV_COUNT_FETCHES_OF(3, 4);
  vec3 a = mix(texelFetch(uEnvMap, ivec2(x0, y0), 0).rgb, texelFetch(uEnvMap, ivec2(x1, y0), 0).rgb, fx);
  vec3 b = mix(texelFetch(uEnvMap, ivec2(x0, y1), 0).rgb, texelFetch(uEnvMap, ivec2(x1, y1), 0).rgb, fx);
  return uEnvIntensity * mix(a, b, fy);
#endif
}

float mcvEnvironmentCdf(int i, int row)
{
  MCV_COUNT_FETCHES_OF(3, 1);
  return texelFetch(uEnvSampling, ivec2(i, row), 0).r;
}

// Largest i in [0, n) with cdf[i] <= u along a row of the table (the reference's FindCell).
int mcvEnvironmentCell(int row, int n, float u)
{
  int lo = 0;
  int hi = n;
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (mcvEnvironmentCdf(mid, row) <= u)
    {
      lo = mid;
    }
    else
    {
      hi = mid;
    }
  }
  return lo;
}

// A direction drawn by the environment's radiance, and its density in solid angle
// (mcv::EnvironmentDistribution::Sample).
vec3 mcvSampleEnvironment(vec2 u, MCV_OUT(float) pdf)
{
  int w = uEnvSamplingSize.x;
  int h = uEnvSamplingSize.y;
  int row = mcvEnvironmentCell(h, h, u.y);
  float v = mcvCdfCellOffset(u.y, mcvEnvironmentCdf(row, h), mcvEnvironmentCdf(row + 1, h), row, h);
  int column = mcvEnvironmentCell(row, w, u.x);
  float x = mcvCdfCellOffset(u.x, mcvEnvironmentCdf(column, row), mcvEnvironmentCdf(column + 1, row), column, w);
  MCV_COUNT_FETCHES_OF(3, 1);
  pdf = mcvEquirectSolidAnglePdf(texelFetch(uEnvSampling, ivec2(column, row), 0).g, sin(MCV_PI * v));
  return mcvEquirectToDirection(vec2(x, v), uEnvRotation);
}

// The density of mcvSampleEnvironment at unit direction w.
float mcvEnvironmentPdf(vec3 w)
{
  ivec2 cell = mcvEquirectCell(mcvDirectionToEquirect(w, uEnvRotation), uEnvSamplingSize);
  MCV_COUNT_FETCHES_OF(3, 1);
  return mcvEquirectSolidAnglePdf(texelFetch(uEnvSampling, cell, 0).g, sqrt(max(0.0f, 1.0f - w.z * w.z)));
}

#endif
