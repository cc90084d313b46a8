// mcvEnvironment.glsl -- environment parameterisations and the built-in analytic sky. World +Z is
// up for every environment.
#ifndef MCV_ENVIRONMENT_GLSL
#define MCV_ENVIRONMENT_GLSL

// Equirectangular (latitude-longitude) coordinates of direction w, the map as photographed from
// inside (Documentation/Model.md, "Environment"): u = 1/2 - phi / 2pi with phi measured from +X
// towards +Y and reduced by the map's rotation about +Z (radians), so +X is the map's middle
// column and u grows as the view turns right (clockwise seen from above, +Z up), as a panorama
// reads left to right; v = theta / pi from the zenith, so v = 0 is the top row of the image. (The
// frame of VTK's image-based lighting with EnvironmentUp +Z and EnvironmentRight +X, and
// Mitsuba's.)
MCV_FN vec2 mcvDirectionToEquirect(vec3 w, float rotation)
{
  float phi = atan(w.y, w.x) - rotation;
  float u = fract(0.5f - phi * MCV_INV_TWO_PI);
  float v = acos(clamp(w.z, -1.0f, 1.0f)) * MCV_INV_PI;
  return vec2(u, v);
}

// Inverse of mcvDirectionToEquirect.
MCV_FN vec3 mcvEquirectToDirection(vec2 uv, float rotation)
{
  float phi = (0.5f - uv.x) * MCV_TWO_PI + rotation;
  float theta = uv.y * MCV_PI;
  float st = sin(theta);
  return vec3(st * cos(phi), st * sin(phi), cos(theta));
}

// Environment importance sampling (mcvEnvironmentDistribution.h): a piecewise-constant density
// p(u, v) over the equirectangular square, sampled by inverting a marginal cdf over rows and the
// chosen row's conditional cdf. Both renderers find the cell the same way -- the largest i with
// cdf[i] <= u, so a cell of zero width is never chosen -- and then place the sample in it:
//   x = (i + (u - cdf[i]) / (cdf[i + 1] - cdf[i])) / n.
MCV_FN float mcvCdfCellOffset(float u, float cdfLo, float cdfHi, int i, int n)
{
  float t = clamp((u - cdfLo) / (cdfHi - cdfLo), 0.0f, 1.0f);
  return min((float(i) + t) / float(n), 1.0f - 1.0f / 16777216.0f);
}

// The cell of (u, v) in a width x height table.
MCV_FN ivec2 mcvEquirectCell(vec2 uv, ivec2 size)
{
  return ivec2(min(int(uv.x * float(size.x)), size.x - 1), min(int(uv.y * float(size.y)), size.y - 1));
}

// Density in solid angle of a direction whose (u, v) density is pdfUV: with u = phi / 2pi and
// v = theta / pi, d(omega) = sin(theta) d(theta) d(phi) = 2 pi^2 sin(theta) du dv, so
// p(omega) = pdfUV / (2 pi^2 sin(theta)); 0 at the poles, which have no area.
MCV_FN float mcvEquirectSolidAnglePdf(float pdfUV, float sinTheta)
{
  return sinTheta > 0.0f ? pdfUV / (2.0f * MCV_PI * MCV_PI * sinTheta) : 0.0f;
}

// Cube-map face (0..5 = +X, -X, +Y, -Y, +Z, -Z) and face coordinates st in [0, 1]^2, t growing
// downwards (t = 0 the face's first row), as OpenGL selects them for direction d in the cube
// map's own frame.
MCV_FN int mcvCubeMapFace(vec3 d, MCV_OUT(vec2) st)
{
  vec3 a = abs(d);
  int face;
  float sc;
  float tc;
  float ma;
  if (a.x >= a.y && a.x >= a.z)
  {
    face = d.x >= 0.0f ? 0 : 1;
    ma = a.x;
    sc = d.x >= 0.0f ? -d.z : d.z;
    tc = -d.y;
  }
  else if (a.y >= a.z)
  {
    face = d.y >= 0.0f ? 2 : 3;
    ma = a.y;
    sc = d.x;
    tc = d.y >= 0.0f ? d.z : -d.z;
  }
  else
  {
    face = d.z >= 0.0f ? 4 : 5;
    ma = a.z;
    sc = d.z >= 0.0f ? d.x : -d.x;
    tc = -d.y;
  }
  st = vec2(0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f));
  return face;
}

// The face and st of world direction worldDir in a cube map whose +Y is world +Z (cube maps such
// as the usual px/nx/py/ny/pz/nz sets are Y-up): (x, y, z)_cube = (x, z, -y)_world, the frame of
// VTK's image-based lighting with EnvironmentUp +Z and EnvironmentRight +X too.
MCV_FN int mcvCubeFace(vec3 worldDir, MCV_OUT(vec2) st)
{
  return mcvCubeMapFace(vec3(worldDir.x, worldDir.z, -worldDir.y), st);
}

// The built-in sky: a horizon-to-zenith gradient, a darker ground below the horizon, and a soft
// sun, in linear radiance of order 1, so that the default scene needs no files.
MCV_FN vec3 mcvSkySunDirection()
{
  return normalize(vec3(0.48f, -0.36f, 0.8f));
}

MCV_FN vec3 mcvSkyRadiance(vec3 w)
{
  vec3 zenith = vec3(0.22f, 0.42f, 0.95f);
  vec3 horizon = vec3(0.9f, 0.93f, 1.0f);
  vec3 ground = vec3(0.3f, 0.27f, 0.24f);
  float z = clamp(w.z, -1.0f, 1.0f);
  vec3 sky = mix(horizon, zenith, sqrt(max(z, 0.0f)));
  vec3 base = z >= 0.0f ? sky : mix(0.6f * horizon, ground, min(-8.0f * z, 1.0f));
  float sun = mcvPowCos(w, mcvSkySunDirection(), 16.0f);
  return base + vec3(2.0f, 1.8f, 1.5f) * sun;
}

#endif
