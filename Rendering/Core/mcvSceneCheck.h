// mcvSceneCheck.h -- what both renderers decide before any work: the scene checks (DESIGN 1.1-1.2:
// 1 to 4 valid isosurfaces with isovalues inside the data range, valid settings) and the plan of
// passes (DESIGN 1.9). Internal; not wrapped.
#ifndef mcvSceneCheck_h
#define mcvSceneCheck_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkSmartPointer.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkCamera;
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
MCVOLUMERENDERINGCORE_EXPORT bool MakeCameraFrame(vtkCamera* camera, CameraFrame& frame, std::string& why);
} // namespace mcv

#endif
