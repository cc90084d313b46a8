#include "vtkMCVolumeRepresentation.h"

#include "vtkCommand.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"

#include "mcvSceneSnapshot.h"

#include <algorithm>
#include <chrono>

vtkStandardNewMacro(vtkMCVolumeRepresentation);

namespace
{
// The idle timer's period: the event loop runs between two renders, so the application stays
// responsive while the view refines.
constexpr unsigned long IdleIntervalMilliseconds = 20;
// Seconds after an interactive frame before the idle timer refines: longer than the gap between
// two frames of a drag.
constexpr double kInteractionPause = 0.5;

// Sets `field` to `value`; true when that changed it.
template<typename T>
bool Change(T& field, const T& value)
{
  if (field == value)
  {
    return false;
  }
  field = value;
  return true;
}

static_assert(vtkMCVolumeRepresentation::MaximumIsosurfaces == mcv::kMaxSurfaces,
  "the representation offers the surfaces the model renders");

bool IsSurfaceIndex(int k)
{
  return k >= 0 && k < vtkMCVolumeRepresentation::MaximumIsosurfaces;
}
}

vtkMCVolumeRepresentation::vtkMCVolumeRepresentation()
{
  this->Mapper->SetScene(this->Scene);
  this->VolumeMapper = this->Mapper.GetPointer();
  // The first render builds the default isosurface and environment.
  this->SurfacesChanged();
  this->EnvironmentChanged();
}

vtkMCVolumeRepresentation::~vtkMCVolumeRepresentation()
{
  this->WatchInteractor(nullptr);
  this->SetLayersFileName(nullptr);
}

int vtkMCVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
  {
    return 0;
  }
  // The interactor is looked up at each render: ParaView may give the view one after the
  // representation joined it.
  if (request == vtkPVView::REQUEST_RENDER())
  {
    auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
    this->WatchInteractor(view ? view->GetInteractor() : nullptr);
  }
  return 1;
}

bool vtkMCVolumeRepresentation::RemoveFromView(vtkView* view)
{
  this->WatchInteractor(nullptr);
  return this->Superclass::RemoveFromView(view);
}

void vtkMCVolumeRepresentation::WatchInteractor(vtkRenderWindowInteractor* interactor)
{
  if (interactor == this->Interactor)
  {
    return;
  }
  if (this->Interactor)
  {
    this->Interactor->DestroyTimer(this->RefineTimer);
    this->Interactor->RemoveObserver(this->RefineObserver);
  }
  this->Interactor = interactor;
  if (interactor)
  {
    this->RefineObserver = interactor->AddObserver(
      vtkCommand::TimerEvent, this, &vtkMCVolumeRepresentation::RefineWhenIdle);
    this->RefineTimer = interactor->CreateRepeatingTimer(IdleIntervalMilliseconds);
  }
}

// A still render once the view is idle: not within kInteractionPause of an interactive frame
// (the timer fires between the frames of a drag, and a still render there would draw a full
// iteration in the middle of it). ParaView renders still itself when the drag ends.
void vtkMCVolumeRepresentation::RefineWhenIdle(vtkObject*, unsigned long, void* timerId)
{
  auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
  if (!timerId || *static_cast<int*>(timerId) != this->RefineTimer || !view ||
    !this->GetVisibility() || !this->Mapper->GetInput() ||
    this->GetIterations() >= this->RefineIterations)
  {
    return;
  }
  const double now =
    std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (this->Mapper->GetLastFrameInteractive() &&
    now - this->Mapper->GetLastFrameEnd() < kInteractionPause)
  {
    return;
  }
  view->StillRender();
}

vtkMCVolumeMapper* vtkMCVolumeRepresentation::GetMCVolumeMapper()
{
  return this->Mapper;
}

void vtkMCVolumeRepresentation::SurfacesChanged()
{
  this->SurfacesTime.Modified();
  this->Modified();
}

void vtkMCVolumeRepresentation::EnvironmentChanged()
{
  this->EnvironmentTime.Modified();
  this->Modified();
}

int vtkMCVolumeRepresentation::GetIterations()
{
  return this->Mapper->GetStatistics()->GetIterations();
}

int vtkMCVolumeRepresentation::GetLastFrameInteractive()
{
  return this->Mapper->GetLastFrameInteractive() ? 1 : 0;
}

double vtkMCVolumeRepresentation::GetLastFrameTime()
{
  return this->Mapper->GetLastFrameTime();
}

void vtkMCVolumeRepresentation::SetNumberOfIsovalues(int count)
{
  if (Change(this->NumberOfIsovalues, std::clamp(count, 1, MaximumIsosurfaces)))
  {
    this->SurfacesChanged();
  }
}

void vtkMCVolumeRepresentation::SetIsovalue(int k, double value)
{
  if (IsSurfaceIndex(k) && Change(this->Surfaces[k].Value, value))
  {
    this->SurfacesChanged();
  }
}

void vtkMCVolumeRepresentation::SetMaterialPreset(int k, int preset)
{
  if (IsSurfaceIndex(k) && Change(this->Surfaces[k].Preset, preset))
  {
    this->SurfacesChanged();
  }
}

void vtkMCVolumeRepresentation::SetMaterialColor(int k, double r, double g, double b)
{
  if (IsSurfaceIndex(k) && Change(this->Surfaces[k].Color, { { r, g, b } }))
  {
    this->SurfacesChanged();
  }
}

void vtkMCVolumeRepresentation::SetEnvironmentSource(int source)
{
  if (Change(this->EnvironmentSourceValue,
        std::clamp(source, int(ENVIRONMENT_SKY), int(ENVIRONMENT_FILE))))
  {
    this->EnvironmentChanged();
  }
}

void vtkMCVolumeRepresentation::SetEnvironmentFileName(const char* fileName)
{
  if (Change(this->EnvironmentFile, std::string(fileName ? fileName : "")))
  {
    this->EnvironmentChanged();
  }
}

void vtkMCVolumeRepresentation::SetEnvironmentColor(double r, double g, double b)
{
  if (Change(this->EnvironmentColorValue, { { r, g, b } }))
  {
    this->EnvironmentChanged();
  }
}

void vtkMCVolumeRepresentation::SetEnvironmentRotation(double degrees)
{
  this->Scene->GetEnvironment()->SetRotation(degrees);
}

void vtkMCVolumeRepresentation::SetEnvironmentIntensity(double intensity)
{
  this->Scene->GetEnvironment()->SetIntensity(intensity);
}

void vtkMCVolumeRepresentation::SetPreset(int preset)
{
  if (Change(this->PresetValue, preset))
  {
    this->Modified();
  }
}

void vtkMCVolumeRepresentation::SetAmbientOcclusion(bool on)
{
  if (Change(this->AmbientOcclusionOn, on))
  {
    this->Modified();
  }
}

void vtkMCVolumeRepresentation::SetSubsurfaceScattering(int mode)
{
  if (Change(this->SubsurfaceScatteringMode, std::clamp(mode, 0, 2)))
  {
    this->Modified();
  }
}

void vtkMCVolumeRepresentation::SetSamplingStrategy(int strategy)
{
  this->Scene->GetSettings()->SetSamplingStrategy(strategy);
}

void vtkMCVolumeRepresentation::SetSamplingSequence(int sequence)
{
  this->Scene->GetSettings()->SetSamplingSequence(sequence);
}

void vtkMCVolumeRepresentation::SetAdaptiveSampling(bool on)
{
  this->Scene->GetSettings()->SetAdaptiveSampling(on);
}

void vtkMCVolumeRepresentation::SetShowEnvironment(bool on)
{
  this->Scene->GetSettings()->SetShowBackground(on);
}

void vtkMCVolumeRepresentation::SetDisplayLayer(int layer)
{
  this->Mapper->SetDisplayLayer(layer);
}

void vtkMCVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  this->UpdateScene();
}

// The scene from the properties. Only what changed since the last render is set, and the
// objects' setters modify them only on a change, so a render with no change keeps refining.
void vtkMCVolumeRepresentation::UpdateScene()
{
  if (this->SceneTime > this->GetMTime())
  {
    return;
  }
  const vtkMTimeType last = this->SceneTime.GetMTime();
  this->SceneTime.Modified();
  vtkMCVolumeRenderSettings* settings = this->Scene->GetSettings();
  settings->ApplyPreset(this->PresetValue);
  if (!this->AmbientOcclusionOn)
  {
    settings->SetAmbientOcclusionRays(0);
  }
  if (this->SubsurfaceScatteringMode == 0)
  {
    settings->SetSubsurfacePrimarySamples(0);
  }
  else
  {
    settings->SetSubsurfaceMode(this->SubsurfaceScatteringMode == 2
        ? vtkMCVolumeRenderSettings::SUBSURFACE_FAST
        : vtkMCVolumeRenderSettings::SUBSURFACE_ACCURATE);
  }

  if (this->SurfacesTime > last)
  {
    this->UpdateSurfaces();
  }
  if (this->EnvironmentTime > last)
  {
    this->UpdateEnvironment();
  }
}

void vtkMCVolumeRepresentation::UpdateSurfaces()
{
  const int count = this->NumberOfIsovalues;
  this->Scene->RemoveAllIsosurfaces();
  for (int k = 0; k < count; ++k)
  {
    const Surface& wanted = this->Surfaces[k];
    vtkNew<vtkMCVolumeIsosurface> surface;
    surface->ApplyPreset(
      wanted.Preset < 0 ? vtkMCVolumeIsosurface::DefaultPreset(k, count) : wanted.Preset);
    surface->SetValue(wanted.Value);
    if (wanted.Color[0] >= 0.0)
    {
      surface->SetDiffuse(wanted.Color.data());
    }
    this->Scene->AddIsosurface(surface);
  }
}

void vtkMCVolumeRepresentation::UpdateEnvironment()
{
  vtkMCVolumeEnvironment* environment = this->Scene->GetEnvironment();
  const std::array<double, 3>& color = this->EnvironmentColorValue;
  if (this->EnvironmentSourceValue == ENVIRONMENT_CONSTANT)
  {
    environment->SetConstantColor(color[0], color[1], color[2]);
    this->LoadedEnvironmentFile.clear();
    return;
  }
  if (this->EnvironmentSourceValue == ENVIRONMENT_FILE &&
    this->EnvironmentFile == this->LoadedEnvironmentFile)
  {
    return;
  }
  this->LoadedEnvironmentFile.clear();
  if (this->EnvironmentSourceValue == ENVIRONMENT_FILE)
  {
    vtkNew<vtkMCVolumeEnvironmentReader> reader;
    reader->SetFileName(this->EnvironmentFile.c_str());
    if (reader->Load(environment))
    {
      this->LoadedEnvironmentFile = this->EnvironmentFile;
      return;
    }
    vtkErrorMacro("cannot use the environment file '" << this->EnvironmentFile
                                                      << "': " << reader->GetErrorMessage()
                                                      << "; the sky lights the scene instead");
  }
  if (environment->GetMode() != vtkMCVolumeEnvironment::SKY)
  {
    environment->SetModeToSky();
  }
}

bool vtkMCVolumeRepresentation::ExportLayers()
{
  auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
  if (!this->LayersFileName || !*this->LayersFileName)
  {
    vtkErrorMacro("ExportLayers: set LayersFileName (an .exr) first");
    return false;
  }
  if (!view || !this->Mapper->GetInput())
  {
    vtkErrorMacro("ExportLayers: show the representation in a render view and render it first");
    return false;
  }
  this->UpdateScene();
  if (!this->Mapper->RenderLayers(view->GetRenderer(), this->Actor, this->ExportIterations))
  {
    return false; // the mapper said why
  }
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetInputData(this->Mapper->GetLayers());
  writer->SetFileName(this->LayersFileName);
  writer->AddHeaderString("source", "ParaView MCVolume plugin");
  return writer->Write() == 1;
}

void vtkMCVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfIsovalues: " << this->NumberOfIsovalues << "\n";
  for (int k = 0; k < this->NumberOfIsovalues; ++k)
  {
    os << indent << "Isovalue " << k << ": " << this->Surfaces[k].Value << " (preset "
       << this->Surfaces[k].Preset << ")\n";
  }
  os << indent << "EnvironmentSource: " << this->EnvironmentSourceValue << "\n";
  os << indent << "EnvironmentFileName: " << this->EnvironmentFile << "\n";
  os << indent << "Preset: " << this->PresetValue << "\n";
  os << indent << "AmbientOcclusion: " << this->AmbientOcclusionOn << "\n";
  os << indent << "SubsurfaceScattering: " << this->SubsurfaceScatteringMode << "\n";
  os << indent << "LayersFileName: " << (this->LayersFileName ? this->LayersFileName : "(none)")
     << "\n";
  os << indent << "RefineIterations: " << this->RefineIterations << "\n";
  os << indent << "ExportIterations: " << this->ExportIterations << "\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
