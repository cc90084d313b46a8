#include "vtkMCVolumeMapper.h"

#include "mcvLayerStatistics.h"

#include "vtkImageData.h"
#include "vtkMCVolumeScene.h"
#include "vtkObjectFactory.h"

#include <algorithm>

vtkObjectFactoryNewMacro(vtkMCVolumeMapper);

vtkMCVolumeMapper::vtkMCVolumeMapper()
  : Scene(vtkSmartPointer<vtkMCVolumeScene>::New())
  , Layers(vtkSmartPointer<vtkImageData>::New())
{
}

vtkMCVolumeMapper::~vtkMCVolumeMapper() = default;

void vtkMCVolumeMapper::SetScene(vtkMCVolumeScene* scene)
{
  if (this->Scene != scene)
  {
    this->Scene = scene;
    this->Modified();
  }
}

vtkMCVolumeScene* vtkMCVolumeMapper::GetScene()
{
  return this->Scene;
}

vtkImageData* vtkMCVolumeMapper::GetLayers()
{
  return this->Layers;
}

vtkMTimeType vtkMCVolumeMapper::GetMTime()
{
  const vtkMTimeType t = this->Superclass::GetMTime();
  return this->Scene ? std::max(t, this->Scene->GetMTime()) : t;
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
  os << indent << "Scene: " << this->Scene.GetPointer() << "\n";
  os << indent << "DisplayLayer: " << this->DisplayLayer << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "IterationsRendered: " << this->IterationsRendered << "\n";
}
