#include "mcvSceneCheck.h"

#include "vtkCamera.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"

#include <cmath>
#include <sstream>

namespace mcv
{
bool CheckScene(const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, vtkMCVolumeEnvironment* environment, const double* range,
  std::string& why)
{
  if (surfaces.empty() || surfaces.size() > static_cast<size_t>(kMaxSurfaces))
  {
    why = "The model needs 1 to " + std::to_string(kMaxSurfaces) + " isosurfaces; " +
      std::to_string(surfaces.size()) + " were given.";
    return false;
  }
  for (size_t k = 0; k < surfaces.size(); ++k)
  {
    std::string reason;
    if (!surfaces[k]->Validate(reason))
    {
      why = "Isosurface " + std::to_string(k) + ": " + reason;
      return false;
    }
    const double c = surfaces[k]->GetValue();
    if (range && (c < range[0] || c > range[1]))
    {
      std::ostringstream s;
      s << "Isosurface " << k << ": isovalue " << c << " is outside the data range [" << range[0]
        << ", " << range[1] << "].";
      why = s.str();
      return false;
    }
  }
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
  frame.Forward = glm::normalize(glm::dvec3(focal[0], focal[1], focal[2]) - frame.Eye);
  const glm::dvec3 right = glm::cross(frame.Forward, glm::dvec3(up[0], up[1], up[2]));
  if (!(glm::length(right) > 1e-12))
  {
    why = "Camera: the view-up vector is parallel to the view direction.";
    return false;
  }
  frame.Right = glm::normalize(right);
  frame.Up = glm::cross(frame.Right, frame.Forward);
  frame.HalfHeight = frame.Parallel ? camera->GetParallelScale()
                                    : std::tan(0.5 * camera->GetViewAngle() * 3.14159265358979323846 / 180.0);
  return true;
}

PassPlan PlanPasses(const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, const std::string& firstHit, bool firstHitOnly)
{
  bool anyKd = false, anyKs = false, anyKt = false;
  for (const auto& s : surfaces)
  {
    for (int c = 0; c < 3; ++c)
    {
      anyKd |= s->GetDiffuse()[c] > 0.0;
      anyKs |= s->GetSpecular()[c] > 0.0;
    }
    anyKt |= s->IsTransmissive();
  }
  PassPlan plan;
  auto decide = [&](const std::string& pass, bool wanted, bool needed, const std::string& off,
                  const std::string& noNeed, const std::string& on) {
    const bool runs = !firstHitOnly && wanted && needed;
    plan.Steps.push_back({ pass, runs,
      firstHitOnly ? "first-hit only render" : (!wanted ? off : (!needed ? noNeed : on)) });
    return runs;
  };
  plan.Steps.push_back({ "first-hit", true, firstHit });
  plan.Diffuse = decide("beauty.diffuse", settings->GetDiffuseSamples() > 0, anyKd,
    "0 diffuse samples", "kd = 0 on every surface",
    std::to_string(settings->GetDiffuseSamples()) + " samples per iteration");
  plan.Specular = decide("beauty.specular", settings->GetSpecularSamples() > 0, anyKs,
    "0 specular samples", "ks = 0 on every surface",
    std::to_string(settings->GetSpecularSamples()) + " samples per iteration");
  std::ostringstream ao;
  ao << settings->GetAmbientOcclusionRays() << " rays, radius " << settings->GetAmbientOcclusionSteps()
     << " x " << settings->GetAmbientOcclusionStepSize() << " voxels";
  plan.AO = decide("ao", settings->GetAmbientOcclusionRays() > 0, true, "0 AO rays", "", ao.str());
  const bool fast = settings->GetSubsurfaceMode() == vtkMCVolumeRenderSettings::SUBSURFACE_FAST;
  plan.SSS = decide("sss", settings->GetSubsurfacePrimarySamples() > 0, anyKt,
    "0 subsurface samples", "kt = 0 on every surface",
    std::string(fast ? "fast" : "accurate") + ", " +
      std::to_string(settings->GetSubsurfacePrimarySamples()) + " x " +
      std::to_string(settings->GetSubsurfaceSecondarySamples()) + " samples per iteration");
  plan.Steps.push_back({ "composite", true,
    settings->GetCompositeWeight() == vtkMCVolumeRenderSettings::WEIGHT_OPACITY
      ? "w = opacity of transmissive first surfaces, 1 on opaque ones"
      : "w = Fresnel of transmissive first surfaces, 1 on opaque ones" });
  return plan;
}

std::string PassPlan::Text() const
{
  std::ostringstream text;
  for (const Step& s : this->Steps)
  {
    text << s.Pass << ": " << (s.Runs ? "runs" : "left out") << " (" << s.Reason << ")\n";
  }
  return text.str();
}

std::string PassPlan::JSON() const
{
  std::ostringstream json;
  json << "[";
  for (size_t i = 0; i < this->Steps.size(); ++i)
  {
    json << (i ? ", " : "") << "{\"pass\": \"" << this->Steps[i].Pass
         << "\", \"runs\": " << (this->Steps[i].Runs ? "true" : "false") << ", \"reason\": \""
         << this->Steps[i].Reason << "\"}";
  }
  json << "]";
  return json.str();
}
} // namespace mcv
