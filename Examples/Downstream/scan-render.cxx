// scan-render -- what a VTK application does with MCVolume: a scan (here the skin-and-bone
// phantom) through the CPU reference to an EXR of every layer and, where an OpenGL context can be
// made, the same scene on the GPU mapper, its hits checked against the reference's.
//
//   scan-render [--seed N] [--intensity X] OUT.exr
#include "vtkCamera.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScene.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  unsigned seed = 1;
  double intensity = 1.0;
  std::string output;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
    {
      seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    }
    else if (!std::strcmp(argv[i], "--intensity") && i + 1 < argc)
    {
      intensity = std::strtod(argv[++i], nullptr);
    }
    else
    {
      output = argv[i];
    }
  }
  if (output.empty())
  {
    std::cerr << "usage: scan-render [--seed N] [--intensity X] OUT.exr\n";
    return 2;
  }
  vtkNew<vtkMCVolumePhantomSource> scan;
  scan->SetDimensions(48, 48, 48);

  // One scene, shared by both renderers: skin over bone under the built-in sky.
  vtkNew<vtkMCVolumeScene> scene;
  vtkNew<vtkMCVolumeIsosurface> skin, bone;
  skin->ApplyPreset(vtkMCVolumeIsosurface::PRESET_SKIN);
  skin->SetValue(500.0);
  bone->ApplyPreset(vtkMCVolumeIsosurface::PRESET_BONE);
  bone->SetValue(1500.0);
  scene->AddIsosurface(skin);
  scene->AddIsosurface(bone);
  scene->GetEnvironment()->SetIntensity(intensity);
  scene->GetSettings()->SetSeed(seed);
  scene->GetSettings()->SetIterations(4);
  scene->SetImageSize(64, 64);
  vtkCamera* camera = scene->GetCamera();
  camera->SetPosition(40, -110, 30);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30);

  vtkNew<vtkMCVolumeReferenceRenderer> reference;
  reference->SetInputConnection(scan->GetOutputPort());
  reference->SetScene(scene);
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetInputConnection(reference->GetOutputPort());
  writer->SetFileName(output.c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    std::cerr << "scan-render: cannot write " << output << "\n";
    return 1;
  }
  std::cout << "wrote " << output << "\n";

  if (!std::getenv("DISPLAY"))
  {
    std::cout << "no display: the GPU check is skipped\n";
    return 0;
  }
  // The GPU mapper in a VTK pipeline, the same scene, checked against the reference.
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(64, 64);
  vtkNew<vtkRenderer> renderer;
  renderer->SetActiveCamera(camera);
  window->AddRenderer(renderer);
  window->Render(); // makes the OpenGL context
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputConnection(scan->GetOutputPort());
  mapper->SetScene(scene);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  renderer->AddVolume(volume);
  if (!mapper->RenderLayers(renderer, volume, 4))
  {
    std::cerr << "scan-render: the GPU mapper failed\n";
    return 1;
  }
  // The two backends find the same surfaces: hit positions within 0.01 voxel (p99), and the
  // same surface hit in all but the silhouette's pixels.
  vtkNew<vtkMCVolumeLayerComparison> comparison;
  comparison->SetTestData(mapper->GetLayers());
  comparison->SetBaselineData(reference->GetOutput());
  comparison->SetVoxelSize(1.0);
  const bool compared = comparison->CompareHits();
  const double p99 = comparison->GetPositionErrorQuantile(0.99);
  const vtkIdType pixels = comparison->GetNumberOfComparedPixels();
  const vtkIdType mismatched = comparison->GetNumberOfMismatchedPixels();
  std::cout << "GPU against the reference: " << pixels << " pixels, hit position p99 " << p99
            << " voxel, " << mismatched << " on another surface\n";
  return compared && pixels > 500 && p99 < 0.01 && mismatched * 50 < pixels ? 0 : 1;
}
