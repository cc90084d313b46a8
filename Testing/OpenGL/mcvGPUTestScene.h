// mcvGPUTestScene.h -- renders a scene with the GPU mapper offline in an offscreen window, with
// the same camera, surfaces and settings a reference render gets, for layer-by-layer comparisons.
#ifndef mcvGPUTestScene_h
#define mcvGPUTestScene_h

#include "mcvTestScene.h"
#include "mcvTestWindow.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMCVolumeMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRendererCollection.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

#include <functional>

namespace mcvtest
{
// The process's window without renderers, at the given size.
inline vtkRenderWindow* SharedWindow(int width, int height)
{
  vtkRenderWindow* window = ProcessWindow(width, height);
  window->GetRenderers()->RemoveAllItems();
  return window;
}

// The GPU mapper's layers for the reference renderer `ref`'s scene (input, camera, surfaces,
// settings, environment and volume matrix shared), rendered in a window of the reference's image
// size.
inline vtkSmartPointer<vtkImageData> RenderOnGPU(vtkMCVolumeReferenceRenderer* ref, int iterations,
  unsigned seed, std::string& error, vtkMCVolumeMapper** mapperOut = nullptr,
  const std::function<void(vtkMCVolumeMapper*)>& configure = {})
{
  int* size = ref->GetScene()->GetImageSize();
  vtkRenderWindow* window = SharedWindow(size[0], size[1]);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer->SetActiveCamera(ref->GetScene()->GetCamera());
  window->Render();
  auto mapper = vtkSmartPointer<vtkMCVolumeMapper>::New();
  ref->GetInputAlgorithm(0, 0)->Update();
  mapper->SetInputData(vtkImageData::SafeDownCast(ref->GetInputDataObject(0, 0)));
  for (int k = 0; k < ref->GetScene()->GetNumberOfIsosurfaces(); ++k)
  {
    mapper->GetScene()->AddIsosurface(ref->GetScene()->GetIsosurface(k));
  }
  vtkNew<vtkMCVolumeRenderSettings> settings;
  settings->DeepCopy(ref->GetScene()->GetSettings());
  settings->SetSeed(seed);
  mapper->GetScene()->SetSettings(settings);
  mapper->GetScene()->SetEnvironment(ref->GetScene()->GetEnvironment());
  if (configure)
  {
    configure(mapper);
  }
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  // The reference's volume matrix is the vtkVolume's user matrix.
  volume->SetUserMatrix(ref->GetVolumeMatrix());
  if (!mapper->RenderLayers(renderer, volume, iterations))
  {
    error = "RenderLayers failed";
    return nullptr;
  }
  if (mapperOut)
  {
    *mapperOut = mapper;
    mapper->Register(nullptr);
  }
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(mapper->GetLayers());
  return copy;
}
} // namespace mcvtest

#endif
