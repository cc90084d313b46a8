#include "vtkMCVolumeMapper.h"

#include "mcvPropertyScene.h"
#include "mcvRendererEnvironment.h"
#include "mcvSceneSnapshot.h"
#include "mcvVolumeGrid.h"

#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <sstream>

vtkObjectFactoryNewMacro(vtkMCVolumeMapper);

vtkMCVolumeMapper::vtkMCVolumeMapper()
  : Scene(vtkSmartPointer<vtkMCVolumeScene>::New())
  , Layers(vtkSmartPointer<vtkImageData>::New())
  , Statistics(vtkSmartPointer<vtkMCVolumeRenderStatistics>::New())
  , RendererLight(std::make_unique<mcv::RendererEnvironment>())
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

void vtkMCVolumeMapper::SetController(vtkMultiProcessController* controller)
{
  if (this->Controller != controller)
  {
    this->Controller = controller;
    this->Modified();
  }
}

vtkMultiProcessController* vtkMCVolumeMapper::GetController()
{
  return this->Controller;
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

vtkMCVolumeRenderStatistics* vtkMCVolumeMapper::GetStatistics()
{
  return this->Statistics;
}

vtkMCVolumeScene* vtkMCVolumeMapper::RenderScene(vtkVolume* volume, vtkRenderer* renderer)
{
  vtkMCVolumeScene* scene = this->Scene;
  vtkVolumeProperty* property = volume ? volume->GetProperty() : nullptr;
  if (this->Scene && this->Scene->GetNumberOfIsosurfaces() == 0 && property)
  {
    // Derived again only when the scene or the property changed, so a progressive render keeps
    // its resources (the extinction table, the snapshot's inputs) from frame to frame.
    const vtkMTimeType changed = std::max(this->Scene->GetMTime(), property->GetMTime());
    if (!this->PropertyScene || changed > this->PropertySceneTime)
    {
      this->PropertyScene = vtkSmartPointer<vtkMCVolumeScene>::New();
      this->PropertySceneTime = changed;
      if (mcv::SceneForProperty(this->Scene, property, this->PropertyScene) != this->PropertyScene)
      {
        this->PropertyScene->RemoveAllIsosurfaces();
      }
    }
    scene = this->PropertyScene->GetNumberOfIsosurfaces() > 0 ? this->PropertyScene.Get()
                                                              : this->Scene.Get();
  }
  return this->LitByRenderer(scene, renderer);
}

// `scene` under the renderer's image-based lighting (Documentation/VTKMapper.md, "Light"): where
// the scene keeps its default environment and the renderer lights its PBR actors with an
// environment texture, the volume takes the same light. A texture it cannot read is named once
// in a warning, and the scene's own sky lights the volume.
vtkMCVolumeScene* vtkMCVolumeMapper::LitByRenderer(vtkMCVolumeScene* scene, vtkRenderer* renderer)
{
  if (!scene || !renderer || !this->Scene->HasDefaultEnvironment())
  {
    return scene;
  }
  std::string why;
  vtkMCVolumeEnvironment* light = this->RendererLight->Update(renderer, why);
  if (!why.empty() && why != this->RendererLightFailure)
  {
    vtkWarningMacro(<< "Image-based lighting: " << why << "; the volume is lit by the sky.");
  }
  this->RendererLightFailure = why;
  if (!light)
  {
    return scene;
  }
  if (!this->LitScene || this->LitScene->GetMTime() < scene->GetMTime() ||
    this->LitScene->GetEnvironment() != light || this->LitSceneSource != scene)
  {
    this->LitScene = vtkSmartPointer<vtkMCVolumeScene>::New();
    for (int k = 0; k < scene->GetNumberOfIsosurfaces(); ++k)
    {
      this->LitScene->AddIsosurface(scene->GetIsosurface(k));
    }
    this->LitScene->SetSettings(scene->GetSettings());
    this->LitScene->SetCamera(scene->GetCamera());
    this->LitScene->SetImageSize(scene->GetImageSize());
    this->LitScene->SetEnvironment(light);
    this->LitSceneSource = scene;
  }
  return this->LitScene;
}

std::string vtkMCVolumeMapper::FirstHitDescription(vtkMCVolumeScene* scene)
{
  vtkMCVolumeRenderSettings* settings = scene->GetSettings();
  std::ostringstream text;
  text << scene->GetNumberOfIsosurfaces() << " surface(s), march step " << settings->GetStepFactor()
       << " voxel, " << settings->GetBisectionSteps() << " bisections";
  return text.str();
}

std::string vtkMCVolumeMapper::ExplainPlan()
{
  std::string why;
  mcv::VolumeGrid grid;
  mcv::SceneSnapshot snapshot;
  if (!mcv::CheckScene(this->Scene, nullptr, why) ||
    !grid.Check(vtkImageData::SafeDownCast(this->GetInput()), nullptr, why) ||
    !mcv::MakeSnapshot(this->Scene, grid.Range, grid.MinSpacing,
      this->FirstHitDescription(this->Scene), false, snapshot, why))
  {
    vtkErrorMacro(<< why);
    return std::string();
  }
  return snapshot.Plan.Text();
}

void vtkMCVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->Scene.GetPointer() << "\n";
  os << indent << "Lit by the renderer's image-based lighting: " << (this->LitScene ? "yes" : "no")
     << "\n";
  os << indent << "DisplayLayer: " << this->DisplayLayer << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "FilteredMarching: " << this->FilteredMarching << "\n";
  os << indent << "ExactCrossings: " << this->ExactCrossings << "\n";
  os << indent << "FetchCounting: " << this->FetchCounting << "\n";
  os << indent << "SamePixelSamples: " << this->SamePixelSamples << "\n";
  os << indent << "InteractiveFrames: " << this->InteractiveFrames << "\n";
  os << indent << "LastFrameInteractive: " << this->LastFrameInteractive << "\n";
  os << indent << "LastFrameScale: " << this->LastFrameScale << "\n";
  os << indent << "LastFrameTime: " << this->LastFrameTime << "\n";
  os << indent << "Controller: " << this->Controller.GetPointer() << "\n";
  os << indent << "Statistics:\n";
  this->Statistics->PrintSelf(os, indent.GetNextIndent());
}
