#include "vtkMCVolumeMapper.h"

#include "mcvLayerStatistics.h"

#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkObjectFactory.h"

#include <algorithm>

vtkObjectFactoryNewMacro(vtkMCVolumeMapper);

vtkMCVolumeMapper::vtkMCVolumeMapper()
  : Settings(vtkSmartPointer<vtkMCVolumeRenderSettings>::New())
  , Environment(vtkSmartPointer<vtkMCVolumeEnvironment>::New())
  , Layers(vtkSmartPointer<vtkImageData>::New())
{
}

vtkMCVolumeMapper::~vtkMCVolumeMapper() = default;

void vtkMCVolumeMapper::SetSettings(vtkMCVolumeRenderSettings* settings)
{
  if (this->Settings != settings)
  {
    this->Settings = settings;
    this->Modified();
  }
}
vtkMCVolumeRenderSettings* vtkMCVolumeMapper::GetSettings()
{
  return this->Settings;
}
void vtkMCVolumeMapper::SetEnvironment(vtkMCVolumeEnvironment* environment)
{
  if (this->Environment != environment)
  {
    this->Environment = environment;
    this->Modified();
  }
}
vtkMCVolumeEnvironment* vtkMCVolumeMapper::GetEnvironment()
{
  return this->Environment;
}
void vtkMCVolumeMapper::AddIsosurface(vtkMCVolumeIsosurface* surface)
{
  if (surface)
  {
    this->Isosurfaces.emplace_back(surface);
    this->Modified();
  }
}
void vtkMCVolumeMapper::RemoveAllIsosurfaces()
{
  this->Isosurfaces.clear();
  this->Modified();
}
int vtkMCVolumeMapper::GetNumberOfIsosurfaces()
{
  return static_cast<int>(this->Isosurfaces.size());
}
vtkMCVolumeIsosurface* vtkMCVolumeMapper::GetIsosurface(int k)
{
  return k >= 0 && k < this->GetNumberOfIsosurfaces() ? this->Isosurfaces[k].GetPointer() : nullptr;
}

vtkImageData* vtkMCVolumeMapper::GetLayers()
{
  return this->Layers;
}

vtkMTimeType vtkMCVolumeMapper::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Settings)
  {
    t = std::max(t, this->Settings->GetMTime());
  }
  if (this->Environment)
  {
    t = std::max(t, this->Environment->GetMTime());
  }
  for (auto& s : this->Isosurfaces)
  {
    t = std::max(t, s->GetMTime());
  }
  return t;
}

bool vtkMCVolumeMapper::RenderLayers(vtkRenderer*, vtkVolume*, int)
{
  vtkErrorMacro("No GPU implementation of vtkMCVolumeMapper: link MCVolume::RenderingOpenGL2 "
                "and initialise it (vtk_module_autoinit, or import mcvolume in Python).");
  return false;
}

void vtkMCVolumeMapper::Render(vtkRenderer*, vtkVolume*)
{
  vtkErrorMacro("No GPU implementation of vtkMCVolumeMapper: link MCVolume::RenderingOpenGL2 "
                "and initialise it (vtk_module_autoinit, or import mcvolume in Python).");
}

double vtkMCVolumeMapper::GetPassTime(const char* pass)
{
  auto it = this->PassTimes.find(pass ? pass : "");
  return it == this->PassTimes.end() ? 0.0 : it->second;
}

double vtkMCVolumeMapper::GetEstimatedRMSError(const char* layer)
{
  return mcv::EstimatedRMSError(this->Layers, layer);
}

void vtkMCVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Settings: " << this->Settings.GetPointer() << "\n";
  os << indent << "Environment: " << this->Environment.GetPointer() << "\n";
  os << indent << "Isosurfaces: " << this->Isosurfaces.size() << "\n";
  os << indent << "DisplayLayer: " << this->DisplayLayer << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "IterationsRendered: " << this->IterationsRendered << "\n";
}
