#include "mcvPropertyScene.h"

#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScene.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>

namespace mcv
{
namespace
{
constexpr int kMaxPropertySurfaces = 4;

void Colour(vtkVolumeProperty* property, double value, double rgb[3])
{
  if (property->GetColorChannels(0) == 3)
  {
    property->GetRGBTransferFunction(0)->GetColor(value, rgb);
    return;
  }
  rgb[0] = rgb[1] = rgb[2] = property->GetGrayTransferFunction(0)->GetValue(value);
}
} // namespace

vtkMCVolumeScene* SceneForProperty(
  vtkMCVolumeScene* scene, vtkVolumeProperty* property, vtkMCVolumeScene* derived)
{
  vtkContourValues* values = property ? property->GetIsoSurfaceValues() : nullptr;
  if (!scene || scene->GetNumberOfIsosurfaces() > 0 || !values ||
    values->GetNumberOfContours() == 0 || !derived)
  {
    return scene;
  }
  derived->RemoveAllIsosurfaces();
  derived->SetCamera(scene->GetCamera());
  derived->SetEnvironment(scene->GetEnvironment());
  derived->SetImageSize(scene->GetImageSize());
  vtkNew<vtkMCVolumeRenderSettings> settings;
  settings->DeepCopy(scene->GetSettings());
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  const double ks = std::max(0.0, property->GetSpecular(0));
  const double exponent = std::max(0.0, property->GetSpecularPower(0));
  const int count = std::min(values->GetNumberOfContours(), kMaxPropertySurfaces);
  for (int k = 0; k < count; ++k)
  {
    const double c = values->GetValue(k);
    vtkNew<vtkMCVolumeIsosurface> surface;
    surface->SetValue(c);
    double kd[3];
    Colour(property, c, kd);
    surface->SetDiffuse(kd);
    surface->SetSpecular(ks, ks, ks);
    surface->SetSpecularExponent(exponent);
    const double alpha = std::clamp(opacity->GetValue(c), 0.0, 1.0);
    surface->SetOpacity(alpha);
    surface->SetTransmission(1.0 - alpha, 1.0 - alpha, 1.0 - alpha);
    surface->SetTransmissionExponent(exponent);
    derived->AddIsosurface(surface);
  }
  settings->SetScalarOpacity(opacity);
  settings->SetAttenuationUnitDistance(property->GetScalarOpacityUnitDistance(0));
  settings->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  settings->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  derived->SetSettings(settings);
  return derived;
}
} // namespace mcv
