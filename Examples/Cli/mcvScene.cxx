#include "mcvScene.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mcvcli
{
namespace
{
using nlohmann::json;
const double kInf = std::numeric_limits<double>::infinity();

struct SceneError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& key, const std::string& what)
{
  throw SceneError("scene key '" + key + "': " + what);
}

void Keys(const json& j, const std::string& path, const std::set<std::string>& allowed)
{
  if (!j.is_object())
  {
    Fail(path, "must be an object");
  }
  for (auto it = j.begin(); it != j.end(); ++it)
  {
    if (!allowed.count(it.key()))
    {
      Fail(path.empty() ? it.key() : path + "." + it.key(), "unknown key");
    }
  }
}

// A bound as a reader writes it: 1000, 1e+06, inf (std::to_string gives 1000.000000).
std::string Bound(double x)
{
  std::ostringstream text;
  text << x;
  return text.str();
}

std::string Join(const std::string& path, const std::string& key)
{
  return path.empty() ? key : path + "." + key;
}

void Number(
  const json& j, const std::string& path, const std::string& key, double lo, double hi, double& out)
{
  if (!j.contains(key))
  {
    return;
  }
  const json& v = j[key];
  if (!v.is_number())
  {
    Fail(Join(path, key), "must be a number");
  }
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
  {
    Fail(Join(path, key), "must be in [" + Bound(lo) + ", " + Bound(hi) + "], got " + v.dump());
  }
  out = x;
}

// An integer in [lo, hi], refused (as written) rather than wrapped when it does not fit.
int IntegerIn(const json& v, const std::string& name, int lo, int hi)
{
  const std::string range =
    "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer())
  {
    Fail(name, range + ", got " + v.dump());
  }
  // nlohmann keeps non-negative integers unsigned: compare in the type it holds.
  const bool fits = v.is_number_unsigned()
    ? v.get<unsigned long long>() <= static_cast<unsigned long long>(hi) &&
      (lo <= 0 || v.get<unsigned long long>() >= static_cast<unsigned long long>(lo))
    : v.get<long long>() >= lo && v.get<long long>() <= hi;
  if (!fits)
  {
    Fail(name, range + ", got " + v.dump());
  }
  return static_cast<int>(v.get<long long>());
}

void Integer(
  const json& j, const std::string& path, const std::string& key, int lo, int hi, int& out)
{
  if (j.contains(key))
  {
    out = IntegerIn(j[key], Join(path, key), lo, hi);
  }
}

void Text(const json& j, const std::string& path, const std::string& key,
  const std::set<std::string>& choices, std::string& out)
{
  if (!j.contains(key))
  {
    return;
  }
  if (!j[key].is_string())
  {
    Fail(Join(path, key), "must be a string");
  }
  const std::string s = j[key].get<std::string>();
  if (!choices.empty() && !choices.count(s))
  {
    std::string list;
    for (const auto& c : choices)
    {
      list += (list.empty() ? "" : ", ") + c;
    }
    Fail(Join(path, key), "must be one of " + list + ", got '" + s + "'");
  }
  out = s;
}

// A file or folder path: a string, not empty (an empty one names nothing, and is not the key's
// absence).
void PathText(const json& j, const std::string& path, const std::string& key, std::string& out)
{
  Text(j, path, key, {}, out);
  if (j.contains(key) && out.empty())
  {
    Fail(Join(path, key), "must not be empty");
  }
}

void Vector(const json& j, const std::string& path, const std::string& key, double lo, double hi,
  Vec3& out, bool& given)
{
  if (!j.contains(key))
  {
    return;
  }
  const json& v = j[key];
  if (v.is_number())
  {
    // A single number means a grey colour.
    double x = 0;
    Number(j, path, key, lo, hi, x);
    out = { x, x, x };
    given = true;
    return;
  }
  if (!v.is_array() || v.size() != 3)
  {
    Fail(Join(path, key), "must be a number or an array of 3 numbers");
  }
  for (int i = 0; i < 3; ++i)
  {
    if (!v[i].is_number() || !(v[i].get<double>() >= lo && v[i].get<double>() <= hi))
    {
      Fail(Join(path, key) + "[" + std::to_string(i) + "]",
        "must be a number in [" + Bound(lo) + ", " + Bound(hi) + "], got " + v[i].dump());
    }
    out[i] = v[i].get<double>();
  }
  given = true;
}

void Vector(
  const json& j, const std::string& path, const std::string& key, double lo, double hi, Vec3& out)
{
  bool given = false;
  Vector(j, path, key, lo, hi, out, given);
}

void Boolean(const json& j, const std::string& path, const std::string& key, bool& out)
{
  if (!j.contains(key))
  {
    return;
  }
  if (!j[key].is_boolean())
  {
    Fail(Join(path, key), "must be true or false");
  }
  out = j[key].get<bool>();
}

void ParseVolume(const json& j, Scene& scene)
{
  Keys(j, "volume", { "path", "phantom", "dimensions", "spacing" });
  if (j.contains("path") && j.contains("phantom"))
  {
    Fail("volume", "give either 'path' or 'phantom', not both");
  }
  PathText(j, "volume", "path", scene.VolumePath);
  Text(j, "volume", "phantom",
    { "sphere", "skin-and-bone", "trilinear", "plane", "corner", "trabecular" }, scene.Phantom);
  if (j.contains("dimensions"))
  {
    const json& d = j["dimensions"];
    if (!d.is_array() || d.size() != 3)
    {
      Fail("volume.dimensions", "must be an array of 3 integers");
    }
    for (int i = 0; i < 3; ++i)
    {
      scene.PhantomDimensions[i] =
        IntegerIn(d[i], "volume.dimensions[" + std::to_string(i) + "]", 2, 2048);
    }
  }
  Vector(j, "volume", "spacing", 1e-9, 1e9, scene.PhantomSpacing);
}

void ParseSurfaces(const json& j, Scene& scene)
{
  if (!j.is_array() || j.empty() || j.size() > 4)
  {
    Fail("isosurfaces", "must be an array of 1 to 4 surfaces");
  }
  scene.Surfaces.clear();
  for (size_t i = 0; i < j.size(); ++i)
  {
    const std::string path = "isosurfaces[" + std::to_string(i) + "]";
    Keys(j[i], path,
      { "value", "kd", "ks", "kt", "s", "q", "ior", "f0", "opacity", "s_gradient_scale" });
    if (!j[i].contains("value"))
    {
      Fail(path + ".value", "is required");
    }
    SurfaceSpec s;
    Number(j[i], path, "value", -std::numeric_limits<double>::max(),
      std::numeric_limits<double>::max(), s.Value);
    Vector(j[i], path, "kd", 0.0, 1e3, s.Kd);
    Vector(j[i], path, "ks", 0.0, 1e3, s.Ks);
    Vector(j[i], path, "kt", 0.0, 1e3, s.Kt);
    Number(j[i], path, "s", 0.0, kInf, s.S);
    Number(j[i], path, "q", 0.0, kInf, s.Q);
    Number(j[i], path, "ior", 1e-3, 1e3, s.Ior);
    Number(j[i], path, "f0", 0.0, 1.0, s.F0);
    Number(j[i], path, "opacity", 0.0, 1.0, s.Opacity);
    Number(j[i], path, "s_gradient_scale", 0.0, 1e12, s.SGradientScale);
    scene.Surfaces.push_back(s);
  }
  scene.SurfacesGiven = true;
}

// attenuation.emission: epsilon(s) as [scalar, r, g, b] points, radiance per unit length >= 0.
void ParseEmission(const json& e, Scene& scene)
{
  if (!e.is_array() || e.empty())
  {
    Fail("attenuation.emission", "must be a non-empty array of [scalar, r, g, b] points");
  }
  for (size_t i = 0; i < e.size(); ++i)
  {
    const std::string path = "attenuation.emission[" + std::to_string(i) + "]";
    const json& p = e[i];
    if (!p.is_array() || p.size() != 4 ||
      !std::all_of(p.begin(), p.end(), [](const json& x) { return x.is_number(); }))
    {
      Fail(path, "must be a [scalar, r, g, b] point of numbers");
    }
    std::array<double, 4> point;
    for (int c = 0; c < 4; ++c)
    {
      point[c] = p[c].get<double>();
    }
    if (!std::isfinite(point[0]))
    {
      Fail(path, "the scalar must be finite");
    }
    for (int c = 1; c < 4; ++c)
    {
      if (!(point[c] >= 0.0 && point[c] <= 1e15))
      {
        Fail(path, "r, g and b must be in [0, 1e15] (emitted radiance per unit length)");
      }
    }
    scene.EmissionPoints.push_back(point);
  }
}

void ParseAttenuation(const json& j, Scene& scene)
{
  Keys(j, "attenuation", { "tau", "opacity", "unit_distance", "emission" });
  if (j.contains("tau") && j.contains("opacity"))
  {
    Fail("attenuation", "give either 'tau' or 'opacity', not both");
  }
  Number(j, "attenuation", "tau", 1e-300, 1.0, scene.Tau);
  if (!(scene.Tau > 0.0))
  {
    Fail("attenuation.tau", "must be in (0, 1]");
  }
  Number(j, "attenuation", "unit_distance", 1e-12, 1e12, scene.UnitDistance);
  if (j.contains("opacity"))
  {
    const json& o = j["opacity"];
    if (!o.is_array() || o.empty())
    {
      Fail("attenuation.opacity", "must be a non-empty array of [scalar, opacity] points");
    }
    for (size_t i = 0; i < o.size(); ++i)
    {
      const std::string path = "attenuation.opacity[" + std::to_string(i) + "]";
      if (!o[i].is_array() || o[i].size() != 2 || !o[i][0].is_number() || !o[i][1].is_number())
      {
        Fail(path, "must be a [scalar, opacity] pair of numbers");
      }
      const double a = o[i][1].get<double>();
      if (!(a >= 0.0 && a <= 1.0))
      {
        Fail(path, "opacity must be in [0, 1]");
      }
      scene.OpacityPoints.emplace_back(o[i][0].get<double>(), a);
    }
    scene.AttenuationFromOpacity = true;
  }
  if (j.contains("emission"))
  {
    ParseEmission(j["emission"], scene);
  }
}

void ParseEnvironment(const json& j, Scene& scene)
{
  if (j.is_string())
  {
    const std::string s = j.get<std::string>();
    if (s != "sky" && s != "studio")
    {
      Fail("environment",
        "a string environment must be \"sky\" or \"studio\"; use {\"path\": ...} for files");
    }
    scene.EnvironmentKind = s;
    return;
  }
  Keys(j, "environment", { "path", "cube", "sky", "studio", "color", "rotation", "intensity" });
  int sources = j.contains("path") + j.contains("cube") + j.contains("sky") + j.contains("studio") +
    j.contains("color");
  if (sources > 1)
  {
    Fail("environment", "give one of 'path', 'cube', 'sky', 'studio' or 'color'");
  }
  if (j.contains("path"))
  {
    PathText(j, "environment", "path", scene.EnvironmentPath);
    scene.EnvironmentKind = "file";
  }
  if (j.contains("cube"))
  {
    PathText(j, "environment", "cube", scene.EnvironmentPath);
    scene.EnvironmentKind = "file";
  }
  for (const char* kind : { "sky", "studio" })
  {
    if (j.contains(kind))
    {
      bool on = true;
      Boolean(j, "environment", kind, on);
      if (!on)
      {
        Fail(std::string("environment.") + kind, "must be true when given");
      }
      scene.EnvironmentKind = kind;
    }
  }
  if (j.contains("color"))
  {
    Vector(j, "environment", "color", 0.0, 1e30, scene.EnvironmentColor);
    scene.EnvironmentKind = "color";
  }
  Number(j, "environment", "rotation", -1e6, 1e6, scene.EnvironmentRotation);
  Number(j, "environment", "intensity", 0.0, 1e30, scene.EnvironmentIntensity);
}

void ParseCamera(const json& j, Scene& scene)
{
  Keys(j, "camera", { "position", "focal_point", "view_up", "view_angle", "parallel_scale" });
  const double big = 1e30;
  Vector(j, "camera", "position", -big, big, scene.Position, scene.HasPosition);
  Vector(j, "camera", "focal_point", -big, big, scene.FocalPoint, scene.HasFocalPoint);
  Vector(j, "camera", "view_up", -big, big, scene.ViewUp);
  Number(j, "camera", "view_angle", 1e-6, 179.0, scene.ViewAngle);
  Number(j, "camera", "parallel_scale", 1e-12, big, scene.ParallelScale);
  if (j.contains("view_angle") && j.contains("parallel_scale"))
  {
    Fail("camera", "give either 'view_angle' (perspective) or 'parallel_scale' (parallel)");
  }
  if (scene.ViewUp[0] == 0 && scene.ViewUp[1] == 0 && scene.ViewUp[2] == 0)
  {
    Fail("camera.view_up", "must not be zero");
  }
}

void ParseAnimation(const json& j, Scene& scene)
{
  Keys(j, "animation", { "frames", "orbit", "keyframes" });
  if (j.contains("orbit") == j.contains("keyframes"))
  {
    Fail("animation", "give either 'orbit' (degrees about the focal point) or 'keyframes'");
  }
  Integer(j, "animation", "frames", 1, 1000000, scene.Frames);
  if (j.contains("orbit"))
  {
    Number(j, "animation", "orbit", -1e6, 1e6, scene.OrbitDegrees);
    if (!j.contains("frames"))
    {
      Fail("animation.frames", "an orbit needs its number of frames");
    }
    return;
  }
  const json& keys = j["keyframes"];
  if (!keys.is_array() || keys.size() < 2)
  {
    Fail("animation.keyframes", "must be an array of at least 2 keyframes");
  }
  const double big = 1e30;
  for (size_t i = 0; i < keys.size(); ++i)
  {
    const std::string path = "animation.keyframes[" + std::to_string(i) + "]";
    Keys(keys[i], path, { "frame", "position", "focal_point", "view_up" });
    CameraKey key;
    key.ViewUp = scene.ViewUp;
    if (!keys[i].contains("frame") || !keys[i].contains("position") ||
      !keys[i].contains("focal_point"))
    {
      Fail(path, "needs 'frame', 'position' and 'focal_point'");
    }
    Integer(keys[i], path, "frame", 0, 999999, key.Frame);
    Vector(keys[i], path, "position", -big, big, key.Position);
    Vector(keys[i], path, "focal_point", -big, big, key.FocalPoint);
    Vector(keys[i], path, "view_up", -big, big, key.ViewUp);
    if (key.Position == key.FocalPoint)
    {
      Fail(path, "position and focal_point must differ (the camera needs a view direction)");
    }
    if (i > 0 && key.Frame <= scene.Keyframes.back().Frame)
    {
      Fail(path + ".frame", "keyframes must be in increasing frame order");
    }
    scene.Keyframes.push_back(key);
  }
  const int last = scene.Keyframes.back().Frame + 1;
  if (j.contains("frames") && scene.Frames < last)
  {
    Fail("animation.frames",
      "is less than the last keyframe's frame + 1 (" + std::to_string(last) + ")");
  }
  scene.Frames = std::max(scene.Frames, last);
}

void ParsePasses(const json& j, Scene& scene)
{
  Keys(j, "passes", { "beauty", "ao", "sss", "translucency", "composite" });
  if (j.contains("translucency"))
  {
    if (!j["translucency"].is_boolean())
    {
      Fail("passes.translucency", "must be true or false");
    }
    scene.Translucency = j["translucency"].get<bool>();
  }
  if (j.contains("beauty"))
  {
    Keys(j["beauty"], "passes.beauty", { "diffuse", "specular" });
    Integer(j["beauty"], "passes.beauty", "diffuse", 0, 65536, scene.Diffuse);
    Integer(j["beauty"], "passes.beauty", "specular", 0, 65536, scene.Specular);
  }
  if (j.contains("ao"))
  {
    Keys(j["ao"], "passes.ao", { "rays", "steps", "step" });
    Integer(j["ao"], "passes.ao", "rays", 0, 65536, scene.AORays);
    Integer(j["ao"], "passes.ao", "steps", 1, 4096, scene.AOSteps);
    Number(j["ao"], "passes.ao", "step", 1e-3, 1e3, scene.AOStep);
  }
  if (j.contains("sss"))
  {
    Keys(j["sss"], "passes.sss", { "mode", "primary", "secondary", "layers" });
    Text(j["sss"], "passes.sss", "mode", { "accurate", "fast" }, scene.SSSMode);
    Integer(j["sss"], "passes.sss", "primary", 0, 65536, scene.SSSPrimary);
    Integer(j["sss"], "passes.sss", "secondary", 1, 65536, scene.SSSSecondary);
    Integer(j["sss"], "passes.sss", "layers", 0, 4, scene.SSSLayers);
  }
  if (j.contains("composite"))
  {
    Keys(j["composite"], "passes.composite", { "weight", "background" });
    Text(j["composite"], "passes.composite", "weight", { "fresnel", "opacity" },
      scene.CompositeWeight);
    Boolean(j["composite"], "passes.composite", "background", scene.Background);
  }
}

void ParseSampling(const json& j, Scene& scene)
{
  Keys(j, "sampling",
    { "estimator", "strategy", "sequence", "adaptive", "lobe_sampler", "environment_compensation",
      "firefly_clamp", "directions", "lobe_threshold", "step_factor", "bisection", "seed",
      "iterations" });
  Text(j, "sampling", "estimator", { "paper", "unbiased" }, scene.Estimator);
  Text(j, "sampling", "strategy", { "paper", "bsdf", "environment", "mis" }, scene.Strategy);
  Text(j, "sampling", "sequence", { "random", "sobol" }, scene.Sequence);
  Boolean(j, "sampling", "adaptive", scene.Adaptive);
  Text(j, "sampling", "lobe_sampler", { "focus", "phong" }, scene.LobeSampler);
  Boolean(j, "sampling", "environment_compensation", scene.EnvironmentCompensation);
  Number(j, "sampling", "firefly_clamp", 0.0, 1e30, scene.FireflyClamp);
  Text(j, "sampling", "directions", { "hashed", "table" }, scene.Directions);
  Number(j, "sampling", "lobe_threshold", 0.0, 1.0, scene.LobeThreshold);
  Number(j, "sampling", "step_factor", 1e-3, 4.0, scene.StepFactor);
  Integer(j, "sampling", "bisection", 0, 32, scene.Bisection);
  int seed = 0;
  Integer(j, "sampling", "seed", 0, std::numeric_limits<int>::max(), seed);
  scene.Seed = static_cast<unsigned>(seed);
  Integer(j, "sampling", "iterations", 1, 1 << 24, scene.Iterations);
  scene.IterationsGiven = scene.IterationsGiven || j.contains("iterations");
}
} // namespace

bool ParseScene(const json& document, Scene& scene, std::string& error)
{
  try
  {
    Keys(document, "",
      { "volume", "isosurfaces", "attenuation", "environment", "camera", "image", "passes",
        "sampling", "preset", "animation" });
    if (document.contains("volume"))
    {
      ParseVolume(document["volume"], scene);
    }
    if (document.contains("isosurfaces"))
    {
      ParseSurfaces(document["isosurfaces"], scene);
    }
    if (document.contains("attenuation"))
    {
      ParseAttenuation(document["attenuation"], scene);
    }
    if (document.contains("environment"))
    {
      ParseEnvironment(document["environment"], scene);
    }
    if (document.contains("camera"))
    {
      ParseCamera(document["camera"], scene);
    }
    if (document.contains("animation"))
    {
      ParseAnimation(document["animation"], scene);
    }
    if (document.contains("image"))
    {
      Keys(document["image"], "image", { "width", "height" });
      Integer(document["image"], "image", "width", 1, 16384, scene.Width);
      Integer(document["image"], "image", "height", 1, 16384, scene.Height);
    }
    if (document.contains("passes"))
    {
      ParsePasses(document["passes"], scene);
    }
    if (document.contains("sampling"))
    {
      ParseSampling(document["sampling"], scene);
    }
    Text(document, "", "preset", { "preview", "final" }, scene.Preset);
  }
  catch (const SceneError& e)
  {
    error = e.what();
    return false;
  }
  catch (const nlohmann::json::exception& e)
  {
    error = std::string("scene: ") + e.what();
    return false;
  }
  return true;
}

Scene BuiltInScene()
{
  Scene scene;
  scene.Phantom = "trabecular";
  scene.PhantomDimensions = { 128, 128, 128 };
  SurfaceSpec skin;
  skin.Value = 500.0;
  skin.Kd = { 0.9, 0.55, 0.45 };
  skin.Ks = { 0.15, 0.15, 0.15 };
  skin.Kt = { 0.95, 0.85, 0.8 };
  skin.S = 24.0;
  skin.Q = 2.0;
  skin.Opacity = 0.3;
  SurfaceSpec bone;
  bone.Value = 1500.0;
  bone.Kd = { 0.95, 0.9, 0.8 };
  bone.Ks = { 0.35, 0.35, 0.35 };
  bone.S = 40.0;
  scene.Surfaces = { skin, bone };
  scene.SurfacesGiven = true;
  scene.Tau = 0.998;
  scene.EnvironmentKind = "studio";
  scene.HasPosition = scene.HasFocalPoint = true;
  scene.Position = { -150.0, -200.0, 80.0 };
  scene.FocalPoint = { 0.0, 0.0, 0.0 };
  scene.ViewAngle = 30.0;
  scene.Width = scene.Height = 256;
  // The skin's opacity shows the bone below it; the composite's noise is mostly SSS, so the
  // samples go there: one bounce per lobe sample is the cheapest error (measured: error^2 x time
  // 0.030 against 0.044 for the preview's 4 x 4 and 32 AO rays).
  scene.CompositeWeight = "opacity";
  scene.AORays = 4;
  scene.SSSPrimary = 12;
  scene.SSSSecondary = 1;
  return scene;
}

namespace
{
glm::dvec3 Glm(const Vec3& v)
{
  return { v[0], v[1], v[2] };
}

Vec3 Array(const glm::dvec3& v)
{
  return { v.x, v.y, v.z };
}

// Uniform Catmull-Rom between p1 and p2 at t in [0, 1]:
// 0.5 (2 p1 + (p2 - p0) t + (2 p0 - 5 p1 + 4 p2 - p3) t^2 + (3 p1 - p0 - 3 p2 + p3) t^3).
glm::dvec3 CatmullRom(
  const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2, const glm::dvec3& p3, double t)
{
  return 0.5 *
    (2.0 * p1 + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t +
      (3.0 * p1 - p0 - 3.0 * p2 + p3) * t * t * t);
}
} // namespace

void AnimationCamera(const Scene& scene, int frame, const Vec3& position, const Vec3& focalPoint,
  const Vec3& viewUp, Vec3& outPosition, Vec3& outFocalPoint, Vec3& outViewUp)
{
  if (scene.Keyframes.empty())
  {
    // An orbit of the still camera about its focal point, around its view up (vtkCamera's
    // Azimuth, in steps of OrbitDegrees / Frames).
    const double degrees = scene.OrbitDegrees * frame / std::max(scene.Frames, 1);
    const glm::dquat turn = glm::angleAxis(glm::radians(degrees), glm::normalize(Glm(viewUp)));
    outPosition = Array(Glm(focalPoint) + turn * (Glm(position) - Glm(focalPoint)));
    outFocalPoint = focalPoint;
    outViewUp = viewUp;
    return;
  }
  const auto& keys = scene.Keyframes;
  size_t i = 0;
  while (i + 2 < keys.size() && frame >= keys[i + 1].Frame)
  {
    ++i;
  }
  const CameraKey& a = keys[i];
  const CameraKey& b = keys[i + 1];
  const double t = std::clamp(
    static_cast<double>(frame - a.Frame) / static_cast<double>(b.Frame - a.Frame), 0.0, 1.0);
  const CameraKey& before = keys[i > 0 ? i - 1 : i];
  const CameraKey& after = keys[std::min(i + 2, keys.size() - 1)];
  outPosition = Array(
    CatmullRom(Glm(before.Position), Glm(a.Position), Glm(b.Position), Glm(after.Position), t));
  outFocalPoint = Array(CatmullRom(
    Glm(before.FocalPoint), Glm(a.FocalPoint), Glm(b.FocalPoint), Glm(after.FocalPoint), t));
  outViewUp = Array(glm::normalize(glm::mix(Glm(a.ViewUp), Glm(b.ViewUp), t)));
}

bool ParseFrameRange(const std::string& text, int frames, int& first, int& end)
{
  const size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
  {
    return false;
  }
  auto number = [](const std::string& part, int fallback, int& out)
  {
    if (part.empty())
    {
      out = fallback;
      return true;
    }
    char* stop = nullptr;
    const long v = std::strtol(part.c_str(), &stop, 10);
    out = static_cast<int>(v);
    return *stop == '\0' && v >= 0 && v <= 1000000;
  };
  return number(text.substr(0, colon), 0, first) && number(text.substr(colon + 1), frames, end) &&
    first < end && end <= frames;
}

std::string FramePath(const std::string& path, int frame)
{
  char digits[16];
  std::snprintf(digits, sizeof(digits), ".%04d", frame);
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return path + digits;
  }
  return path.substr(0, dot) + digits + path.substr(dot);
}

void FinishSampling(Scene& scene)
{
  if (scene.Strategy.empty())
  {
    scene.Strategy = scene.Estimator == "paper" ? "paper" : "mis";
  }
}

bool ParseSize(const std::string& text, int& width, int& height)
{
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos)
  {
    return false;
  }
  try
  {
    size_t used = 0;
    const int w = std::stoi(text.substr(0, x), &used);
    if (used != x)
    {
      return false;
    }
    const std::string rest = text.substr(x + 1);
    const int h = std::stoi(rest, &used);
    if (used != rest.size() || w < 1 || h < 1 || w > 16384 || h > 16384)
    {
      return false;
    }
    width = w;
    height = h;
    return true;
  }
  catch (const std::exception&)
  {
    return false;
  }
}

} // namespace mcvcli
