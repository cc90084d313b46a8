// mcvolume-view -- a VTK pipeline with the GPU mapper, as an application would build it:
// reader -> vtkMCVolumeMapper -> vtkVolume -> renderer -> render window, refining progressively
// while the window is idle (each render adds one iteration; moving the camera restarts).
//
//   mcvolume-view [VOLUME.mhd ISO [ISO ...]]        (a window; needs a display)
//   mcvolume-view --offscreen N OUT.png [VOLUME ISO...]  (N iterations, the window's image to PNG)
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkCallbackCommand.h"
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
#include "vtkRenderWindowInteractor.h"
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
  vtkSmartPointer<vtkImageData> volume;
  std::vector<double> isovalues;
  if (argc > first)
  {
    vtkNew<vtkMCVolumeScanReader> reader;
    reader->SetFileName(argv[first]);
    if (!reader->Read())
    {
      std::cerr << "mcvolume-view: error: " << reader->GetErrorMessage() << "\n";
      return 2;
    }
    volume = reader->GetOutput();
    for (int i = first + 1; i < argc; ++i)
    {
      isovalues.push_back(std::atof(argv[i]));
    }
    if (isovalues.empty())
    {
      std::cerr << "mcvolume-view: error: give at least one isovalue after the volume\n";
      return 2;
    }
  }
  else
  {
    vtkNew<vtkMCVolumePhantomSource> phantom;
    phantom->Update();
    volume = phantom->GetOutput();
    isovalues = { 500.0, 1500.0 };
  }

  vtkNew<vtkMCVolumeMapper> mapper; // vtkOpenGLMCVolumeMapper through VTK's object factory
  mapper->SetInputData(volume);
  for (size_t k = 0; k < isovalues.size(); ++k)
  {
    vtkNew<vtkMCVolumeIsosurface> surface;
    surface->SetValue(isovalues[k]);
    if (k == 0 && isovalues.size() > 1)
    {
      surface->SetDiffuse(0.85, 0.62, 0.52);
      surface->SetTransmission(0.9, 0.6, 0.5);
      surface->SetTransmissionExponent(3.0);
    }
    mapper->GetScene()->AddIsosurface(surface);
  }
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(actor);
  vtkNew<vtkRenderWindow> window;
  window->SetSize(512, 512);
  window->AddRenderer(renderer);
  double b[6];
  volume->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double size = std::max({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] + 0.8 * size, c[1] - 2.2 * size, c[2] + 0.6 * size);
  camera->SetViewUp(0, 0, 1);

  if (offscreenIterations > 0)
  {
    window->SetOffScreenRendering(1);
    for (int i = 0; i < offscreenIterations; ++i)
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
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  interactor->Initialize();
  vtkNew<vtkCallbackCommand> refine;
  refine->SetClientData(window.GetPointer());
  refine->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    static_cast<vtkRenderWindow*>(client)->Render();
  });
  interactor->AddObserver(vtkCommand::TimerEvent, refine);
  interactor->CreateRepeatingTimer(30);
  interactor->Start();
  return 0;
}
