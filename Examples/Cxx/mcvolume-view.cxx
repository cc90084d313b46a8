// mcvolume-view -- a VTK pipeline with the GPU mapper, as an application would build it:
// reader -> vtkMCVolumeMapper -> vtkVolume -> renderer -> render window, refining progressively
// while the window is idle (each render adds one iteration; moving the camera restarts).
//
//   mcvolume-view [VOLUME.mhd ISO [ISO ...]]        (a window; needs a display)
//   mcvolume-view --offscreen N OUT.png [VOLUME ISO...]  (N iterations, the window's image to PNG)
#include "mcvInteract.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
// The scan named on the command line and its isovalues, or the built-in phantom with skin 500
// and bone 1500; null after a message when the arguments are wrong.
vtkSmartPointer<vtkImageData> LoadVolume(
  int argc, char** argv, int first, std::vector<double>& isovalues)
{
  if (argc <= first)
  {
    vtkNew<vtkMCVolumePhantomSource> phantom;
    phantom->Update();
    isovalues = { 500.0, 1500.0 };
    return phantom->GetOutput();
  }
  vtkNew<vtkMCVolumeScanReader> reader;
  reader->SetFileName(argv[first]);
  if (!reader->Read())
  {
    std::cerr << "mcvolume-view: error: " << reader->GetErrorMessage() << "\n";
    return nullptr;
  }
  for (int i = first + 1; i < argc; ++i)
  {
    isovalues.push_back(std::atof(argv[i]));
  }
  if (isovalues.empty())
  {
    std::cerr << "mcvolume-view: error: give at least one isovalue after the volume\n";
    return nullptr;
  }
  return reader->GetOutput();
}

// The library's presets (a translucent skin over bone when there are several surfaces) and its
// framing of the volume, the command line's.
void BuildScene(
  vtkMCVolumeMapper* mapper, vtkImageData* volume, const std::vector<double>& isovalues)
{
  for (size_t k = 0; k < isovalues.size(); ++k)
  {
    vtkNew<vtkMCVolumeIsosurface> surface;
    surface->ApplyPreset(vtkMCVolumeIsosurface::DefaultPreset(
      static_cast<int>(k), static_cast<int>(isovalues.size())));
    surface->SetValue(isovalues[k]);
    mapper->GetScene()->AddIsosurface(surface);
  }
  double bounds[6];
  volume->GetBounds(bounds);
  mapper->GetScene()->FrameBounds(bounds);
  // The viewer shows the scan in its light, as the command line does; a VTK application keeps
  // its renderer's background by default.
  mapper->GetScene()->GetSettings()->ShowBackgroundOn();
}

int RenderOffscreen(
  vtkRenderWindow* window, vtkMCVolumeMapper* mapper, int iterations, const std::string& png)
{
  window->SetOffScreenRendering(1);
  for (int i = 0; i < iterations; ++i)
  {
    window->Render();
  }
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::cout << mapper->GetStatistics()->GetIterations() << " iterations; wrote " << png << "\n";
  return writer->GetErrorCode() == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
  int offscreenIterations = 0;
  std::string png;
  int first = 1;
  if (argc > 3 && !std::strcmp(argv[1], "--offscreen"))
  {
    offscreenIterations = std::max(1, std::atoi(argv[2]));
    png = argv[3];
    first = 4;
  }
  std::vector<double> isovalues;
  vtkSmartPointer<vtkImageData> volume = LoadVolume(argc, argv, first, isovalues);
  if (!volume)
  {
    return 2;
  }
  vtkNew<vtkMCVolumeMapper> mapper; // vtkOpenGLMCVolumeMapper through VTK's object factory
  mapper->SetInputData(volume);
  BuildScene(mapper, volume, isovalues);
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(actor);
  renderer->SetActiveCamera(mapper->GetScene()->GetCamera());
  vtkNew<vtkRenderWindow> window;
  window->SetSize(512, 512);
  window->AddRenderer(renderer);
  if (offscreenIterations > 0)
  {
    return RenderOffscreen(window, mapper, offscreenIterations, png);
  }
  mcvcli::Interact(window);
  return 0;
}
