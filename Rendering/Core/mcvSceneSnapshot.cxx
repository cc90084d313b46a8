#include "mcvSceneSnapshot.h"

#include "vtkCamera.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScene.h"
#include "mcvResourceLimits.h"
#include "mcvShading.h"

#include <algorithm>
#include <limits>

#include <cmath>
#include <sstream>

namespace mcv
{
bool CheckScene(vtkMCVolumeScene* scene, const double* range, std::string& why)
{
  if (!scene)
  {
    why = "No scene.";
    return false;
  }
  const int count = scene->GetNumberOfIsosurfaces();
  if (count < 1 || count > kMaxSurfaces)
  {
    why = "The model needs 1 to " + std::to_string(kMaxSurfaces) + " isosurfaces; " +
      std::to_string(count) + " were given.";
    return false;
  }
  for (int k = 0; k < count; ++k)
  {
    std::string reason;
    if (!scene->GetIsosurface(k)->Validate(reason))
    {
      why = "Isosurface " + std::to_string(k) + ": " + reason;
      return false;
    }
    const double c = scene->GetIsosurface(k)->GetValue();
    if (range && (c < range[0] || c > range[1]))
    {
      std::ostringstream s;
      s << "Isosurface " << k << ": isovalue " << c << " is outside the data range [" << range[0]
        << ", " << range[1] << "].";
      why = s.str();
      return false;
    }
  }
  vtkMCVolumeRenderSettings* settings = scene->GetSettings();
  vtkMCVolumeEnvironment* environment = scene->GetEnvironment();
  std::string reason;
  if (!settings || !settings->Validate(reason))
  {
    why = "Render settings: " + (settings ? reason : std::string("none"));
    return false;
  }
  if (!environment)
  {
    why = "Environment: none (SetEnvironment(nullptr)); keep the default sky or give one.";
    return false;
  }
  if (!environment->Validate(reason))
  {
    why = "Environment: " + reason + ".";
    return false;
  }
  const double peak = environment->GetMaximumRadiance() * environment->GetIntensity();
  if (!(peak <= kMaxRadiance))
  {
    std::ostringstream text;
    text << "Environment: its brightest radiance is " << peak << " (the map's peak "
         << environment->GetMaximumRadiance() << " times intensity " << environment->GetIntensity()
         << "), above " << kMaxRadiance
         << ", where a sample's square overflows the float variance; scale the map down.";
    why = text.str();
    return false;
  }
  return true;
}
bool MakeCameraFrame(vtkCamera* camera, CameraFrame& frame, std::string& why)
{
  if (!camera)
  {
    why = "No camera.";
    return false;
  }
  frame.Parallel = camera->GetParallelProjection() != 0;
  if (frame.Parallel ? !(camera->GetParallelScale() > 0.0)
                     : !(camera->GetViewAngle() > 0.0 && camera->GetViewAngle() < 180.0))
  {
    why = "Camera: the view angle must be in (0, 180) degrees and the parallel scale > 0.";
    return false;
  }
  double pos[3], focal[3], up[3];
  camera->GetPosition(pos);
  camera->GetFocalPoint(focal);
  camera->GetViewUp(up);
  frame.Eye = glm::dvec3(pos[0], pos[1], pos[2]);
  const glm::dvec3 view = glm::dvec3(focal[0], focal[1], focal[2]) - frame.Eye;
  if (!(glm::length(view) > 0.0) || !std::isfinite(glm::length(view)))
  {
    why = "Camera: the position and the focal point coincide or are not finite, so there is no "
          "view direction.";
    return false;
  }
  frame.Forward = glm::normalize(view);
  const glm::dvec3 right = glm::cross(frame.Forward, glm::dvec3(up[0], up[1], up[2]));
  if (!(glm::length(right) > 1e-12))
  {
    why = "Camera: the view-up vector is parallel to the view direction.";
    return false;
  }
  frame.Right = glm::normalize(right);
  frame.Up = glm::cross(frame.Right, frame.Forward);
  frame.HalfHeight = frame.Parallel
    ? camera->GetParallelScale()
    : std::tan(0.5 * camera->GetViewAngle() * 3.14159265358979323846 / 180.0);
  return true;
}

namespace
{
// The plan from the materials and sample counts (DESIGN 1.9).
PassPlan PlanPasses(vtkMCVolumeScene* scene, const std::string& firstHit, bool firstHitOnly)
{
  vtkMCVolumeRenderSettings* settings = scene->GetSettings();
  bool anyKd = false, anyKs = false, anyKt = false;
  int transmissive = 0;
  for (int k = 0; k < scene->GetNumberOfIsosurfaces(); ++k)
  {
    vtkMCVolumeIsosurface* s = scene->GetIsosurface(k);
    for (int c = 0; c < 3; ++c)
    {
      anyKd |= s->GetDiffuse()[c] > 0.0;
      anyKs |= s->GetSpecular()[c] > 0.0;
    }
    anyKt |= s->IsTransmissive();
    transmissive += s->IsTransmissive();
  }
  PassPlan plan;
  auto record = [&plan](Step step, bool runs, const std::string& reason)
  {
    plan.Decisions.push_back({ step, runs, reason });
    plan.Runs.Runs[static_cast<int>(step)] = runs;
  };
  auto decide = [&](Step step, bool wanted, bool needed, const std::string& off,
                  const std::string& noNeed, const std::string& on)
  {
    record(step, !firstHitOnly && wanted && needed,
      firstHitOnly ? "first-hit only render" : (!wanted ? off : (!needed ? noNeed : on)));
  };
  record(Step::FirstHit, true, firstHit);
  decide(Step::BeautyDiffuse, settings->GetDiffuseSamples() > 0, anyKd, "0 diffuse samples",
    "kd = 0 on every surface",
    std::to_string(settings->GetDiffuseSamples()) + " samples per iteration");
  decide(Step::BeautySpecular, settings->GetSpecularSamples() > 0, anyKs, "0 specular samples",
    "ks = 0 on every surface",
    std::to_string(settings->GetSpecularSamples()) + " samples per iteration");
  std::ostringstream ao;
  ao << settings->GetAmbientOcclusionRays() << " rays, radius "
     << settings->GetAmbientOcclusionSteps() << " x " << settings->GetAmbientOcclusionStepSize()
     << " voxels";
  decide(Step::AmbientOcclusion, settings->GetAmbientOcclusionRays() > 0, true, "0 AO rays", "",
    ao.str());
  const bool fast = settings->GetSubsurfaceMode() == vtkMCVolumeRenderSettings::SUBSURFACE_FAST;
  decide(Step::Subsurface, settings->GetSubsurfacePrimarySamples() > 0, anyKt,
    "0 subsurface samples", "kt = 0 on every surface",
    std::string(fast ? "fast" : "accurate") + ", " +
      std::to_string(settings->GetSubsurfacePrimarySamples()) + " x " +
      std::to_string(settings->GetSubsurfaceSecondarySamples()) + " samples per iteration");
  // Layered SSS: a layer below each further transmissive crossing, one per transmissive surface.
  const int layers = settings->GetSubsurfaceLayers() > 0 ? settings->GetSubsurfaceLayers() : 4;
  for (int j = 1; j < kMaxSubsurfaceLayers; ++j)
  {
    decide(SubsurfaceStep(j), plan.Runs[Step::Subsurface] && j < layers, j < transmissive,
      !plan.Runs[Step::Subsurface] ? "no sss" : "sss.layers = " + std::to_string(layers),
      "only " + std::to_string(transmissive) + " transmissive surface(s)",
      "below the eye path's transmissive crossing " + std::to_string(j + 1) + " of a layer per " +
        "transmissive surface (" + std::to_string(transmissive) + ")");
  }
  decide(Step::Translucency, settings->GetTranslucency(), anyKt, "off (passes.translucency)",
    "kt = 0 on every surface", "eye rays continue through every transmissive surface");
  decide(Step::Emission, settings->HasEmission(), true, "no emission transfer function (or 0)", "",
    "epsilon(s) integrated along the eye path");
  record(Step::Composite, true,
    settings->GetCompositeWeight() == vtkMCVolumeRenderSettings::WEIGHT_OPACITY
      ? "w = opacity of transmissive first surfaces, 1 on opaque ones"
      : "w = Fresnel of transmissive first surfaces, 1 on opaque ones");
  return plan;
}

// Exponents beyond float range become the largest float: a mirror lobe in the shared model.
float MaterialExponent(double e)
{
  return e > std::numeric_limits<float>::max() ? std::numeric_limits<float>::max()
                                               : static_cast<float>(e);
}

glm::vec3 Colour(const double* c)
{
  return glm::vec3(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
}

Material MakeMaterial(vtkMCVolumeIsosurface* s)
{
  Material m;
  m.Kd = Colour(s->GetDiffuse());
  m.Ks = Colour(s->GetSpecular());
  m.Kt = Colour(s->GetTransmission());
  m.S = MaterialExponent(s->GetSpecularExponent());
  m.Q = MaterialExponent(s->GetTransmissionExponent());
  m.Ior = static_cast<float>(s->GetIndexOfRefraction());
  m.F0 = static_cast<float>(s->GetFresnelF0());
  m.Opacity = static_cast<float>(s->GetOpacity());
  m.GradientScale = static_cast<float>(s->GetSpecularExponentGradientScale());
  m.Transmissive = s->IsTransmissive();
  return m;
}
} // namespace

bool CheckImageMemory(vtkMCVolumeRenderSettings* settings, int width, int height, std::string& why)
{
  return WithinMemoryLimit(kRenderBytesPerPixel * width * height, settings->GetMemoryLimit(),
    "an image of " + std::to_string(width) + "x" + std::to_string(height) + " pixels",
    "raise it with vtkMCVolumeRenderSettings::SetMemoryLimit, or --memory-limit on the command "
    "line",
    why);
}

ExtinctionTable TabulateExtinction(vtkMCVolumeRenderSettings* settings, const double range[2])
{
  ExtinctionTable table;
  table.Sigma.resize(kExtinctionTableSize);
  const double width = range[1] - range[0];
  for (int i = 0; i < kExtinctionTableSize; ++i)
  {
    table.Sigma[i] = settings->Extinction(range[0] + width * i / (kExtinctionTableSize - 1.0));
  }
  table.Minimum = range[0];
  table.Scale = width > 0.0 ? (kExtinctionTableSize - 1) / width : 0.0;
  return table;
}

EmissionTable TabulateEmission(vtkMCVolumeRenderSettings* settings, const double range[2])
{
  EmissionTable table;
  table.Rgb.resize(static_cast<size_t>(3) * kExtinctionTableSize);
  const double width = range[1] - range[0];
  for (size_t i = 0; i < kExtinctionTableSize; ++i)
  {
    settings->EmissionAt(range[0] + width * i / (kExtinctionTableSize - 1.0), &table.Rgb[3 * i]);
  }
  table.Minimum = range[0];
  table.Scale = width > 0.0 ? (kExtinctionTableSize - 1) / width : 0.0;
  return table;
}

namespace
{
// The sampling options, and whether the environment's distribution is needed: by the
// environment and MIS strategies where some pass gathers environment light.
void SetSampling(vtkMCVolumeScene* scene, SceneSnapshot& out)
{
  vtkMCVolumeRenderSettings* s = scene->GetSettings();
  out.Strategy = s->GetSamplingStrategy();
  if (out.Strategy == MCV_STRATEGY_MIS &&
    scene->GetEnvironment()->GetMode() == vtkMCVolumeEnvironment::CONSTANT)
  {
    out.Strategy = MCV_STRATEGY_BSDF;
  }
  out.LobeSampler = s->GetLobeSampler();
  out.Sequence = s->GetSamplingSequence();
  out.Adaptive = s->GetAdaptiveSampling();
  out.CompensatedEnvironment = out.Strategy == MCV_STRATEGY_MIS && s->GetEnvironmentCompensation();
  out.FireflyClamp = static_cast<float>(s->GetFireflyClamp());
  const StepSet& runs = out.Plan.Runs;
  out.SamplesEnvironment =
    (out.Strategy == MCV_STRATEGY_ENVIRONMENT || out.Strategy == MCV_STRATEGY_MIS) &&
    (runs[Step::BeautyDiffuse] || runs[Step::BeautySpecular] || runs[Step::Subsurface]);
  // The plan says how the passes that gather light sample it, and why MIS was dropped.
  const std::string light = std::string("; light by ") +
    vtkMCVolumeRenderSettings::StrategyName(out.Strategy) +
    (out.Strategy != s->GetSamplingStrategy()
        ? ": a constant environment has nothing to importance-sample"
        : "");
  for (PassPlan::Decision& d : out.Plan.Decisions)
  {
    const bool gathers = d.Which == Step::BeautyDiffuse || d.Which == Step::BeautySpecular ||
      d.Which == Step::Subsurface;
    d.Reason += d.Runs && gathers ? light : "";
  }
}
} // namespace

bool MakeSnapshot(vtkMCVolumeScene* scene, const double range[2], double minSpacing,
  const std::string& firstHit, bool firstHitOnly, SceneSnapshot& snapshot, std::string& why)
{
  if (!CheckScene(scene, range, why))
  {
    return false;
  }
  SceneSnapshot& out = snapshot;
  out = SceneSnapshot();
  out.SurfaceCount = scene->GetNumberOfIsosurfaces();
  for (int k = 0; k < out.SurfaceCount; ++k)
  {
    out.Isovalues[k] = scene->GetIsosurface(k)->GetValue();
    out.Materials[k] = MakeMaterial(scene->GetIsosurface(k));
  }
  out.Plan = PlanPasses(scene, firstHit, firstHitOnly);
  vtkMCVolumeRenderSettings* s = scene->GetSettings();
  out.Estimator = s->GetEstimator() == vtkMCVolumeRenderSettings::PAPER ? MCV_ESTIMATOR_PAPER
                                                                        : MCV_ESTIMATOR_UNBIASED;
  out.LobeThreshold = static_cast<float>(s->GetLobeThreshold());
  out.Seed = s->GetSeed();
  out.DirectionTable = s->GetRandomDirections() == vtkMCVolumeRenderSettings::DIRECTIONS_TABLE;
  SetSampling(scene, out);
  out.DiffuseSamples = s->GetDiffuseSamples();
  out.SpecularSamples = s->GetSpecularSamples();
  out.AORays = s->GetAmbientOcclusionRays();
  out.SubsurfacePrimary = s->GetSubsurfacePrimarySamples();
  out.SubsurfaceSecondary = s->GetSubsurfaceSecondarySamples();
  out.AOStep = s->GetAmbientOcclusionStepSize() * minSpacing;
  out.AORadius = s->GetAmbientOcclusionSteps() * out.AOStep;
  out.FastSubsurface = s->GetSubsurfaceMode() == vtkMCVolumeRenderSettings::SUBSURFACE_FAST;
  out.OpacityWeight = s->GetCompositeWeight() == vtkMCVolumeRenderSettings::WEIGHT_OPACITY;
  out.ShowBackground = s->GetShowBackground();
  out.MinSpacing = minSpacing;
  // Relative to the data's range, or to its magnitude where the range is degenerate (a constant
  // volume, whose interpolation rounds to gradients of 1e-16 rather than exactly 0).
  const double scale =
    std::max(range[1] - range[0], std::max(std::abs(range[0]), std::abs(range[1])) * 1e-6);
  out.MinGradient = kMinGradientRelative * scale / minSpacing;
  out.RayOffset = kRayOffsetVoxels * minSpacing;
  auto samples = [&out](Layer layer, int perIteration)
  { out.SamplesPerIteration[static_cast<int>(layer)] = perIteration; };
  samples(Layer::BeautyDiffuse, out.DiffuseSamples);
  samples(Layer::BeautySpecular, out.SpecularSamples);
  samples(Layer::AmbientOcclusion, out.AORays);
  for (int j = 0; j < kMaxSubsurfaceLayers; ++j)
  {
    samples(SubsurfaceLayer(j), out.SubsurfacePrimary);
  }
  return true;
}

void ReduceToInteractivePlan(SceneSnapshot& snapshot)
{
  SceneSnapshot& s = snapshot;
  for (PassPlan::Decision& d : s.Plan.Decisions)
  {
    // SSS stays where it runs: without the light beneath it a translucent surface shows only
    // its Fresnel share of beauty, nearly black.
    bool keep = d.Which == Step::FirstHit || d.Which == Step::Composite ||
      d.Which == Step::BeautyDiffuse || d.Which == Step::BeautySpecular ||
      d.Which == Step::Subsurface;
    keep = keep && d.Runs;
    if (d.Runs != keep)
    {
      d.Runs = false;
      d.Reason = "left out of the interactive frame";
    }
    else if (d.Runs && d.Which != Step::FirstHit && d.Which != Step::Composite)
    {
      d.Reason = "1 sample (interactive frame)";
    }
    s.Plan.Runs.Runs[static_cast<int>(d.Which)] = d.Runs;
  }
  s.DiffuseSamples = std::min(s.DiffuseSamples, 1);
  s.SpecularSamples = std::min(s.SpecularSamples, 1);
  s.SubsurfacePrimary = std::min(s.SubsurfacePrimary, 1);
  s.SubsurfaceSecondary = std::min(s.SubsurfaceSecondary, 1);
  s.Adaptive = false;
  s.SamplesPerIteration.fill(0);
  s.SamplesPerIteration[static_cast<int>(Layer::BeautyDiffuse)] = s.DiffuseSamples;
  s.SamplesPerIteration[static_cast<int>(Layer::BeautySpecular)] = s.SpecularSamples;
  s.SamplesPerIteration[static_cast<int>(Layer::Subsurface)] = s.SubsurfacePrimary;
}

Layer IterationsCountedBy(const SceneSnapshot& snapshot)
{
  const StepSet& runs = snapshot.Plan.Runs;
  for (const Layer layer :
    { Layer::BeautyDiffuse, Layer::BeautySpecular, Layer::AmbientOcclusion, Layer::Subsurface })
  {
    if (runs[Info(layer).WrittenBy])
    {
      return layer;
    }
  }
  return Layer::Count;
}

std::string PassPlan::Text() const
{
  std::ostringstream text;
  for (const Decision& s : this->Decisions)
  {
    text << StepName(s.Which) << ": " << (s.Runs ? "runs" : "left out") << " (" << s.Reason
         << ")\n";
  }
  return text.str();
}

std::string PassPlan::JSON() const
{
  std::ostringstream json;
  json << "[";
  for (size_t i = 0; i < this->Decisions.size(); ++i)
  {
    const Decision& d = this->Decisions[i];
    json << (i ? ", " : "") << "{\"pass\": \"" << StepName(d.Which)
         << "\", \"runs\": " << (d.Runs ? "true" : "false") << ", \"reason\": \"" << d.Reason
         << "\"}";
  }
  json << "]";
  return json.str();
}
} // namespace mcv
