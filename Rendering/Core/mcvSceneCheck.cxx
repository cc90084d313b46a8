#include "mcvSceneCheck.h"

#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"

#include <sstream>

namespace mcv
{
bool CheckScene(const std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>>& surfaces,
  vtkMCVolumeRenderSettings* settings, const double* range, std::string& why)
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
  return true;
}
} // namespace mcv
