// mcvSceneSnapshot.h -- what both renderers decide before any work, computed once: the scene
// checks (DESIGN 1.1-1.2: 1 to 4 valid isosurfaces with isovalues inside the data range, valid
// settings, an environment), the plan of passes (DESIGN 1.9), the camera frame, and one flat
// snapshot of the scene (materials in one float encoding, isovalues, sample counts, offsets) that
// both backends consume. Internal; not wrapped.
#ifndef mcvSceneSnapshot_h
#define mcvSceneSnapshot_h

#include "MCVolumeRenderingCoreModule.h"
#include "mcvLayerTable.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

class vtkCamera;
class vtkMCVolumeRenderSettings;
class vtkMCVolumeScene;

namespace mcv
{
constexpr int kMaxSurfaces = 4;
// Secondary rays start this far (in units of the smallest spacing) beyond the point they leave,
// so that the crossing they start on is not found again (the GPU adds its bisection's error).
constexpr double kRayOffsetVoxels = 1e-3;
// A gradient below this fraction of the data range per voxel (of a millionth of the data's
// magnitude where the range is smaller) is numerically flat: eq 8 flags it.
constexpr double kMinGradientRelative = 1e-9;
// The brightest environment radiance (map peak times intensity) a render accepts: samples and
// their squares (the running variances, float on the GPU and in the layers) stay finite below it.
constexpr double kMaxRadiance = 1e15;

// False with "<name> is not a number" in `why` where one of the named values is NaN: VTK's
// clamping setters let it through (every comparison with it is false), so each class's Validate
// lists the values it clamps.
inline bool CheckNotNaN(
  std::initializer_list<std::pair<const char*, double>> values, std::string& why)
{
  for (const auto& [name, value] : values)
  {
    if (std::isnan(value))
    {
      why = std::string(name) + " is not a number";
      return false;
    }
  }
  return true;
}

// False with the reason in `why`, naming the surface, setting or missing environment. `range` may
// be null to skip the isovalue check (before the volume is known).
MCVOLUMERENDERINGCORE_EXPORT bool CheckScene(
  vtkMCVolumeScene* scene, const double* range, std::string& why);

// The plan: which steps run and why each one runs or is left out (DESIGN 1.9).
struct PassPlan
{
  struct Decision
  {
    Step Which;
    bool Runs;
    std::string Reason;
  };
  std::vector<Decision> Decisions;
  StepSet Runs;             // the steps that run; every layer they write is in the output
  std::string Text() const; // "<pass>: runs (reason)" or "<pass>: left out (reason)" lines
  std::string JSON() const; // [{"pass", "runs", "reason"}, ...]
};

// The camera as both renderers cast their pixel-centre rays: an orthonormal frame, the half
// height of the image plane at unit distance (tan(angle / 2)) or the parallel scale.
struct CameraFrame
{
  glm::dvec3 Eye{ 0.0 }, Forward{ 0.0, 0.0, -1.0 }, Right{ 1.0, 0.0, 0.0 }, Up{ 0.0, 1.0, 0.0 };
  double HalfHeight = 1.0;
  bool Parallel = false;
};

// False with the reason when the camera cannot make rays: a view-up along the view direction,
// a view angle outside (0, 180) degrees, or a parallel scale <= 0.
MCVOLUMERENDERINGCORE_EXPORT bool MakeCameraFrame(
  vtkCamera* camera, CameraFrame& frame, std::string& why);

// One surface's material in the one encoding both renderers use: float, exponents beyond float
// range clamped to the largest float (a mirror lobe in the shared model, on either side).
struct Material
{
  glm::vec3 Kd{ 0.0f }, Ks{ 0.0f }, Kt{ 0.0f };
  float S = 0.0f, Q = 0.0f, Ior = 1.0f, F0 = 0.0f, Opacity = 1.0f, GradientScale = 0.0f;
  bool Transmissive = false;
};

// Everything a backend reads of the scene, for one render.
struct SceneSnapshot
{
  int SurfaceCount = 0;
  std::array<double, kMaxSurfaces> Isovalues{};
  std::array<Material, kMaxSurfaces> Materials{};
  PassPlan Plan;
  int Estimator = 1;          // MCV_ESTIMATOR_PAPER or MCV_ESTIMATOR_UNBIASED
  float LobeThreshold = 0.1f; // T of eq 4
  unsigned Seed = 0;
  bool DirectionTable = false; // the paper's pre-computed directions
  // Sampling (issue 9): MCV_STRATEGY_*, MCV_LOBE_SAMPLER_*, MCV_SEQUENCE_*; under a constant
  // environment MIS is the bsdf strategy (the light is flat: its distribution adds nothing).
  int Strategy = 3, LobeSampler = 1, Sequence = 1;
  bool Adaptive = true;
  bool CompensatedEnvironment = true; // pbrt-v4's MIS compensation (MIS only)
  float FireflyClamp = 0.0f;          // 0: off
  // Whether any pass draws environment samples (so the distribution is built and uploaded).
  bool SamplesEnvironment = false;
  int DiffuseSamples = 0, SpecularSamples = 0, AORays = 0, SubsurfacePrimary = 0,
      SubsurfaceSecondary = 1;
  double AOStep = 0.0, AORadius = 0.0; // world units
  bool FastSubsurface = false, OpacityWeight = false, ShowBackground = true;
  double MinSpacing = 1.0;
  double MinGradient = 0.0; // |g| at or below which the normal is flagged (eq 8)
  double RayOffset = 0.0;   // of secondary rays, world units (exact crossings)
  // Samples each iteration adds to a layer's count (MakeLayerImage), indexed by Layer.
  std::array<int, kLayerCount> SamplesPerIteration{};
};

// The plan of an interactive frame (Documentation/VTKMapper.md, "Interactive frames"): the
// first hit, one diffuse and one specular sample of beauty and, where SSS runs, one sample of its
// first layer; ambient occlusion, the deeper subsurface layers, the eye path and adaptive
// sampling are left out, each with that reason.
MCVOLUMERENDERINGCORE_EXPORT void ReduceToInteractivePlan(SceneSnapshot& snapshot);

// The layer whose per-pixel sample count, over its samples per iteration, is the `iterations`
// layer: the first of beauty.diffuse, beauty.specular and ao that runs (each samples every hit
// pixel), else sss; Layer::Count when no Monte-Carlo step runs.
MCVOLUMERENDERINGCORE_EXPORT Layer IterationsCountedBy(const SceneSnapshot& snapshot);

// sigma(s) of the scalar-opacity transfer function (DESIGN 1.4) tabulated over the data range,
// read by both renderers with linear interpolation: the table makes the lookups thread-safe and
// cheap, and gives the GPU (a float texture) and the reference the same sigma(s).
constexpr int kExtinctionTableSize = 4096;
struct ExtinctionTable
{
  std::vector<double> Sigma;
  double Minimum = 0.0; // the data value of entry 0
  double Scale = 0.0;   // entries per data unit
};
MCVOLUMERENDERINGCORE_EXPORT ExtinctionTable TabulateExtinction(
  vtkMCVolumeRenderSettings* settings, const double range[2]);

// epsilon(s) of the emission transfer function (vtkMCVolumeRenderSettings::SetEmission), RGB per
// entry, tabulated and read as the extinction table is.
struct EmissionTable
{
  std::vector<double> Rgb; // 3 per entry
  double Minimum = 0.0;
  double Scale = 0.0;
};
MCVOLUMERENDERINGCORE_EXPORT EmissionTable TabulateEmission(
  vtkMCVolumeRenderSettings* settings, const double range[2]);

// Bytes a render of width x height pixels keeps per pixel, at most: the reference's hits, running
// moments and layers (and the EXR writer's planes); the GPU's float targets are about half.
constexpr double kRenderBytesPerPixel = 800.0;
// False with the image's size and the limit when width x height pixels exceed the settings'
// memory limit.
MCVOLUMERENDERINGCORE_EXPORT bool CheckImageMemory(
  vtkMCVolumeRenderSettings* settings, int width, int height, std::string& why);

// Checks the scene against the volume (data range, smallest spacing) and fills `snapshot`; the
// plan's first-hit line is `firstHit`, and `firstHitOnly` leaves every Monte-Carlo step out.
// False with the reason when the scene cannot be rendered.
MCVOLUMERENDERINGCORE_EXPORT bool MakeSnapshot(vtkMCVolumeScene* scene, const double range[2],
  double minSpacing, const std::string& firstHit, bool firstHitOnly, SceneSnapshot& snapshot,
  std::string& why);
} // namespace mcv

#endif
