// mcvScene.h -- the command-line renderer's scene description (JSON, every key documented in the
// README) and its validation. Unknown keys and out-of-range values are errors naming the key.
#ifndef mcvScene_h
#define mcvScene_h

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace mcvcli
{
using Vec3 = std::array<double, 3>;

struct SurfaceSpec
{
  double Value = 0.0;
  Vec3 Kd{ 0.8, 0.8, 0.8 };
  Vec3 Ks{ 0.2, 0.2, 0.2 };
  Vec3 Kt{ 0.0, 0.0, 0.0 };
  double S = 32.0, Q = 8.0, Ior = 1.0, F0 = 0.04, Opacity = 1.0, SGradientScale = 0.0;
};

// One camera keyframe of an animation: where the camera is at a frame.
struct CameraKey
{
  int Frame = 0;
  Vec3 Position{ 0, 0, 0 }, FocalPoint{ 0, 0, 0 }, ViewUp{ 0, 0, 1 };
};

struct Scene
{
  // volume
  std::string VolumePath; // a file, or empty for a phantom
  std::string Phantom = "skin-and-bone";
  std::array<int, 3> PhantomDimensions{ 96, 96, 96 };
  Vec3 PhantomSpacing{ 1.0, 1.0, 1.0 };
  // surfaces (empty: defaults for the volume)
  std::vector<SurfaceSpec> Surfaces;
  bool SurfacesGiven = false;
  // attenuation
  bool AttenuationFromOpacity = false;
  double Tau = 0.99;
  double UnitDistance = 1.0;
  std::vector<std::pair<double, double>> OpacityPoints;
  // emission epsilon(s): [scalar, r, g, b] points (empty: none)
  std::vector<std::array<double, 4>> EmissionPoints;
  // environment: "sky", "color", "file" (equirectangular or cube folder)
  std::string EnvironmentKind = "sky";
  std::string EnvironmentPath;
  Vec3 EnvironmentColor{ 1.0, 1.0, 1.0 };
  double EnvironmentRotation = 0.0;
  double EnvironmentIntensity = 1.0;
  // camera (unset parts are framed automatically)
  bool HasPosition = false, HasFocalPoint = false;
  Vec3 Position{ 0, 0, 0 }, FocalPoint{ 0, 0, 0 }, ViewUp{ 0, 0, 1 };
  double ViewAngle = 30.0;
  double ParallelScale = 0.0; // > 0: parallel projection
  // image
  int Width = 512, Height = 512;
  // passes: -1 keeps the preset's count
  int Diffuse = -1, Specular = -1, AORays = -1, AOSteps = -1, SSSPrimary = -1, SSSSecondary = -1;
  double AOStep = 2.0;
  std::string SSSMode = "accurate";
  int SSSLayers = 0; // 0: one per transmissive surface
  std::string CompositeWeight = "fresnel";
  bool Background = true;
  bool Translucency = false;
  // sampling
  std::string Estimator = "unbiased";
  // "" until given: then "paper" for the paper estimator, else "mis" (FinishSampling).
  std::string Strategy;
  std::string Sequence = "sobol", LobeSampler = "phong";
  bool Adaptive = true, EnvironmentCompensation = true;
  double FireflyClamp = 0.0;
  std::string Directions = "hashed";
  double LobeThreshold = 0.1, StepFactor = 0.5;
  int Bisection = 6;
  unsigned Seed = 0;
  // animation: Frames > 0 renders a sequence, an orbit of OrbitDegrees about the focal point
  // (around the view up) or a path through Keyframes (sorted by frame)
  int Frames = 0;
  double OrbitDegrees = 0.0;
  std::vector<CameraKey> Keyframes;
  int Iterations = 1;
  bool IterationsGiven = false; // sampling.iterations set: the scene's own stopping rule
  std::string Preset = "preview";
};

// Fills `scene` from a JSON document; false with a message naming the offending key.
bool ParseScene(const nlohmann::json& document, Scene& scene, std::string& error);

// The main job's scene, rendered when neither a scene file nor an input is given: translucent
// skin over trabecular bone (the "trabecular" phantom, cut away on the camera's side) in the
// studio environment, so that one picture shows SSS, the highlights, AO and the light probe.
Scene BuiltInScene();

// The camera of frame f of the scene's animation, given the still camera: the orbit's rotation
// of it, or the keyframes' path -- Catmull-Rom through positions and focal points (a smooth
// fly-through that passes every key), the view up interpolated linearly and normalised.
void AnimationCamera(const Scene& scene, int frame, const Vec3& position, const Vec3& focalPoint,
  const Vec3& viewUp, Vec3& outPosition, Vec3& outFocalPoint, Vec3& outViewUp);

// "A:B" (frames A to B - 1), "A:" or ":B" within [0, frames); false when malformed or empty.
bool ParseFrameRange(const std::string& text, int frames, int& first, int& end);

// The path of frame f: NAME.0007.EXT (four digits, what Nuke and Blender read as a sequence).
std::string FramePath(const std::string& path, int frame);

// The sampling strategy once every source is read: the one given, or the default for the
// estimator ("paper" keeps the paper's samplers, which have no pdf to weigh by).
void FinishSampling(Scene& scene);

// Parses "WxH".
bool ParseSize(const std::string& text, int& width, int& height);

} // namespace mcvcli

#endif
