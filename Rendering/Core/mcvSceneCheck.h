// mcvSceneCheck.h -- what both renderers decide before any work: the scene checks (DESIGN 1.1-1.2:
// 1 to 4 valid isosurfaces with isovalues inside the data range, valid settings) and the plan of
// passes (DESIGN 1.9). Internal; not wrapped.
#ifndef mcvSceneCheck_h
#define mcvSceneCheck_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkMCVolumeEnvironment;
class vtkMCVolumeIsosurface;
class vtkMCVolumeRenderSettings;

namespace mcv
{
constexpr int kMaxSurfaces = 4;

// False with the reason in `why`, naming the surface, setting or missing environment. `range` may
// be null to skip the isovalue check (before the volume is known).
MCVOLUMERENDERINGCORE_EXPORT bool CheckScene(
  const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, vtkMCVolumeEnvironment* environment, const double* range,
  std::string& why);
// The plan: which passes run and why each one runs or is left out (DESIGN 1.9).
struct PassPlan
{
  struct Step
  {
    std::string Pass;
    bool Runs;
    std::string Reason;
  };
  std::vector<Step> Steps;
  bool Diffuse = false, Specular = false, AO = false, SSS = false;
  std::string Text() const; // "<pass>: runs (reason)" or "<pass>: left out (reason)" lines
  std::string JSON() const; // [{"pass", "runs", "reason"}, ...]
};

// Plans from the materials and sample counts; `firstHit` describes the renderer's first-hit
// method, and `firstHitOnly` leaves every Monte-Carlo pass out.
MCVOLUMERENDERINGCORE_EXPORT PassPlan PlanPasses(
  const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, const std::string& firstHit, bool firstHitOnly);
} // namespace mcv

#endif
