#include "vtkMCVolumeScene.h"

#include "vtkCamera.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMCVolumeScene);

vtkMCVolumeScene::vtkMCVolumeScene()
  : Settings(vtkSmartPointer<vtkMCVolumeRenderSettings>::New())
  , Environment(vtkSmartPointer<vtkMCVolumeEnvironment>::New())
  , Camera(vtkSmartPointer<vtkCamera>::New())
{
  this->DefaultEnvironment = this->Environment;
  this->DefaultEnvironmentTime = this->Environment->GetMTime();
}

bool vtkMCVolumeScene::HasDefaultEnvironment()
{
  return this->Environment == this->DefaultEnvironment &&
    this->Environment->GetMTime() == this->DefaultEnvironmentTime;
}

vtkMCVolumeScene::~vtkMCVolumeScene() = default;

void vtkMCVolumeScene::AddIsosurface(vtkMCVolumeIsosurface* surface)
{
  if (surface)
  {
    this->Isosurfaces.emplace_back(surface);
    this->Modified();
  }
}

void vtkMCVolumeScene::RemoveAllIsosurfaces()
{
  this->Isosurfaces.clear();
  this->Modified();
}

int vtkMCVolumeScene::GetNumberOfIsosurfaces()
{
  return static_cast<int>(this->Isosurfaces.size());
}

vtkMCVolumeIsosurface* vtkMCVolumeScene::GetIsosurface(int k)
{
  return k >= 0 && k < this->GetNumberOfIsosurfaces() ? this->Isosurfaces[k].GetPointer() : nullptr;
}

void vtkMCVolumeScene::SetSettings(vtkMCVolumeRenderSettings* settings)
{
  if (this->Settings != settings)
  {
    this->Settings = settings;
    this->Modified();
  }
}

vtkMCVolumeRenderSettings* vtkMCVolumeScene::GetSettings()
{
  return this->Settings;
}

void vtkMCVolumeScene::SetEnvironment(vtkMCVolumeEnvironment* environment)
{
  if (this->Environment != environment)
  {
    this->Environment = environment;
    this->Modified();
  }
}

vtkMCVolumeEnvironment* vtkMCVolumeScene::GetEnvironment()
{
  return this->Environment;
}

void vtkMCVolumeScene::SetCamera(vtkCamera* camera)
{
  if (this->Camera != camera)
  {
    this->Camera = camera;
    this->Modified();
  }
}

vtkCamera* vtkMCVolumeScene::GetCamera()
{
  return this->Camera;
}

void vtkMCVolumeScene::FrameBounds(const double bounds[6])
{
  if (!this->Camera)
  {
    this->Camera = vtkSmartPointer<vtkCamera>::New();
  }
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  const double radius =
    0.6 * std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
  // From the front-right, slightly above, with 5 % of margin around that sphere.
  const double direction[3] = { 0.34, -0.9, 0.27 };
  const double norm = std::sqrt(
    direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  const double halfAngle = 0.5 * this->Camera->GetViewAngle() * 3.14159265358979323846 / 180.0;
  const double distance = 1.05 * radius / std::sin(halfAngle);
  this->Camera->SetFocalPoint(center[0], center[1], center[2]);
  this->Camera->SetPosition(center[0] + distance * direction[0] / norm,
    center[1] + distance * direction[1] / norm, center[2] + distance * direction[2] / norm);
  this->Camera->SetViewUp(0.0, 0.0, 1.0);
  this->Modified();
}

vtkMTimeType vtkMCVolumeScene::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  for (vtkObject* o :
    std::initializer_list<vtkObject*>{ this->Settings, this->Environment, this->Camera })
  {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  }
  for (auto& s : this->Isosurfaces)
  {
    t = std::max(t, s->GetMTime());
  }
  return t;
}

void vtkMCVolumeScene::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Isosurfaces: " << this->Isosurfaces.size() << "\n";
  os << indent << "Settings: " << this->Settings.GetPointer() << "\n";
  os << indent << "Environment: " << this->Environment.GetPointer() << "\n";
  os << indent << "Camera: " << this->Camera.GetPointer() << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
}
