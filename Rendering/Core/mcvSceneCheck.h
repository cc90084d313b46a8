// mcvSceneCheck.h -- the scene checks both renderers make before any work (DESIGN 1.1-1.2): 1 to
// 4 valid isosurfaces with isovalues inside the data range, valid settings. Internal; not wrapped.
#ifndef mcvSceneCheck_h
#define mcvSceneCheck_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkMCVolumeIsosurface;
class vtkMCVolumeRenderSettings;

namespace mcv
{
constexpr int kMaxSurfaces = 4;

// False with the reason in `why`, naming the surface or setting. `range` may be null to skip the
// isovalue check (before the volume is known).
MCVOLUMERENDERINGCORE_EXPORT bool CheckScene(
  const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, const double* range, std::string& why);
} // namespace mcv

#endif
