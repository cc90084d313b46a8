// scan-render -- what a VTK application does with MCVolume: a scan (here the skin-and-bone
// phantom) through the CPU reference to an EXR of every layer and, where an OpenGL context can be
// made, the same scene on the GPU mapper, its hits checked against the reference's.
//
//   scan-render [--seed N] [--intensity X] OUT.exr
#include "vtkCamera.h"
#include "vtkImageData.h"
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
#include "vtkSmartPointer.h"
#include "vtkVolume.h"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace
{
struct Options
{
  unsigned Seed = 1;
  double Intensity = 1.0;
  std::string Output;
};

bool ParseArguments(int argc, char** argv, Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
    {
      o.Seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    }
    else if (!std::strcmp(argv[i], "--intensity") && i + 1 < argc)
    {
      o.Intensity = std::strtod(argv[++i], nullptr);
    }
    else
    {
      o.Output = argv[i];
    }
  }
  return !o.Output.empty();
}

// One scene, shared by both renderers: skin over bone under the built-in sky.
vtkSmartPointer<vtkMCVolumeScene> MakeScene(const Options& o)
{
  auto scene = vtkSmartPointer<vtkMCVolumeScene>::New();
  vtkNew<vtkMCVolumeIsosurface> skin, bone;
  skin->ApplyPreset(vtkMCVolumeIsosurface::PRESET_SKIN);
  skin->SetValue(500.0);
  bone->ApplyPreset(vtkMCVolumeIsosurface::PRESET_BONE);
  bone->SetValue(1500.0);
  scene->AddIsosurface(skin);
  scene->AddIsosurface(bone);
  scene->GetEnvironment()->SetIntensity(o.Intensity);
  scene->GetSettings()->SetSeed(o.Seed);
  scene->GetSettings()->SetIterations(4);
  scene->SetImageSize(64, 64);
  vtkCamera* camera = scene->GetCamera();
  camera->SetPosition(40, -110, 30);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30);
  return scene;
}

// The GPU mapper in a VTK pipeline on the same scene; its hits must be the reference's: within
// 0.01 voxel (p99), the same surface in all but the silhouette's pixels.
bool CheckOnGPU(vtkAlgorithm* scan, vtkMCVolumeScene* scene, vtkImageData* reference)
{
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(scene->GetImageSize());
  vtkNew<vtkRenderer> renderer;
  renderer->SetActiveCamera(scene->GetCamera());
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
    return false;
  }
  vtkNew<vtkMCVolumeLayerComparison> comparison;
  comparison->SetTestData(mapper->GetLayers());
  comparison->SetBaselineData(reference);
  comparison->SetVoxelSize(1.0);
  const bool compared = comparison->CompareHits();
  const double p99 = comparison->GetPositionErrorQuantile(0.99);
  const vtkIdType pixels = comparison->GetNumberOfComparedPixels();
  const vtkIdType mismatched = comparison->GetNumberOfMismatchedPixels();
  std::cout << "GPU against the reference: " << pixels << " pixels, hit position p99 " << p99
            << " voxel, " << mismatched << " on another surface\n";
  return compared && pixels > 500 && p99 < 0.01 && mismatched * 50 < pixels;
}
} // namespace

int main(int argc, char** argv)
{
  Options o;
  if (!ParseArguments(argc, argv, o))
  {
    std::cerr << "usage: scan-render [--seed N] [--intensity X] OUT.exr\n";
    return 2;
  }
  vtkNew<vtkMCVolumePhantomSource> scan;
  scan->SetDimensions(48, 48, 48);
  auto scene = MakeScene(o);
  vtkNew<vtkMCVolumeReferenceRenderer> reference;
  reference->SetInputConnection(scan->GetOutputPort());
  reference->SetScene(scene);
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetInputConnection(reference->GetOutputPort());
  writer->SetFileName(o.Output.c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    std::cerr << "scan-render: cannot write " << o.Output << "\n";
    return 1;
  }
  std::cout << "wrote " << o.Output << "\n";
  vtkNew<vtkRenderWindow> probe;
  if (std::string(probe->GetClassName()) == "vtkXOpenGLRenderWindow" && !std::getenv("DISPLAY"))
  {
    std::cout << "no display for VTK's X render window: the GPU check is skipped\n";
    return 0;
  }
  return CheckOnGPU(scan, scene, reference->GetOutput()) ? 0 : 1;
}
