#include "mcvScaling.h"

#include "vtkImageData.h"
#include "vtkImageReslice.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTrivialProducer.h"
#include "vtkVolume.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace mcvbench
{
namespace
{
const char* const kPasses[] = { "first-hit", "beauty", "ao", "sss", "composite" };

// The scan resampled (trilinear) to nx x ny x nz voxels over the same box.
vtkSmartPointer<vtkImageData> Resampled(vtkImageData* scan, int nx, int ny, int nz)
{
  double b[6];
  scan->GetBounds(b);
  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputData(scan);
  reslice->SetInterpolationModeToLinear();
  reslice->SetOutputOrigin(b[0], b[2], b[4]);
  reslice->SetOutputSpacing(
    (b[1] - b[0]) / (nx - 1), (b[3] - b[2]) / (ny - 1), (b[5] - b[4]) / (nz - 1));
  reslice->SetOutputExtent(0, nx - 1, 0, ny - 1, 0, nz - 1);
  reslice->Update();
  return reslice->GetOutput();
}

struct Study
{
  vtkMCVolumeReferenceRenderer* Reference;
  vtkImageData* Scan;
  bool GPU;
  std::ofstream Csv;
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Viewport;

  void Row(const std::string& series, double value, const char* renderer,
    vtkMCVolumeRenderStatistics* stats)
  {
    for (const char* pass : kPasses)
    {
      this->Csv << series << "," << value << "," << renderer << "," << pass << ","
                << stats->GetPassTime(pass) << "\n";
    }
    this->Csv << series << "," << value << "," << renderer << ",total," << stats->GetRenderTime()
              << "\n";
    std::printf(
      "  %-10s %9g %-9s %8.3f s\n", series.c_str(), value, renderer, stats->GetRenderTime());
    std::fflush(stdout);
  }

  // One configuration on both renderers: the reference's Update and the GPU's RenderLayers of
  // the scene's iterations (a warm-up render first compiles the GPU's variants).
  bool Measure(const std::string& series, double value, vtkImageData* volume)
  {
    vtkNew<vtkTrivialProducer> producer;
    producer->SetOutput(volume);
    this->Reference->SetInputConnection(producer->GetOutputPort());
    this->Reference->Modified();
    this->Reference->Update();
    this->Row(series, value, "reference", this->Reference->GetStatistics());
    if (!this->GPU)
    {
      return true;
    }
    vtkMCVolumeScene* scene = this->Reference->GetScene();
    const int* size = scene->GetImageSize();
    this->Window->SetSize(size[0], size[1]);
    this->Window->Render(); // the context, at this size
    vtkNew<vtkMCVolumeMapper> mapper;
    mapper->SetInputData(volume);
    mapper->SetScene(scene);
    vtkNew<vtkVolume> actor;
    actor->SetMapper(mapper);
    const int iterations = scene->GetSettings()->GetIterations();
    if (!mapper->RenderLayers(this->Viewport, actor, 1) ||
      !mapper->RenderLayers(this->Viewport, actor, iterations))
    {
      std::fprintf(
        stderr, "mcvolume-bench: the GPU render of %s %g failed\n", series.c_str(), value);
      return false;
    }
    this->Row(series, value, "gpu", mapper->GetStatistics());
    mapper->ReleaseGraphicsResources(this->Window);
    return true;
  }
};
} // namespace

bool RunScaling(vtkMCVolumeReferenceRenderer* reference, const std::string& csvPath, bool gpu)
{
  vtkImageData* scan = vtkImageData::SafeDownCast(reference->GetInputDataObject(0, 0));
  vtkSmartPointer<vtkImageData> base = scan;
  Study study{ reference, scan, gpu, std::ofstream(csvPath), {}, {} };
  if (!study.Csv)
  {
    std::fprintf(stderr, "mcvolume-bench: cannot write %s\n", csvPath.c_str());
    return false;
  }
  study.Csv << "series,value,renderer,pass,seconds\n";
  study.Window->SetOffScreenRendering(1);
  study.Window->AddRenderer(study.Viewport);
  vtkMCVolumeScene* scene = reference->GetScene();
  study.Viewport->SetActiveCamera(scene->GetCamera());
  vtkMCVolumeRenderSettings* s = scene->GetSettings();
  s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  s->SetIterations(1);
  scene->SetImageSize(256, 256);
  std::printf("cost study: one preview iteration at 256 x 256 unless the series varies it\n");
  bool ok = true;
  // Voxels per axis at the same physical size (cube counts; the wide slab as 1024 x 1024 x 8).
  for (int n : { 64, 128, 256, 512 })
  {
    ok = ok && study.Measure("voxels", double(n) * n * n, Resampled(scan, n, n, n));
  }
  // The wide slab: few voxels, but a fine in-plane spacing, which sets the march's step.
  ok = ok && study.Measure("slab", 1024.0 * 1024 * 8, Resampled(scan, 1024, 1024, 8));
  for (int pixels : { 128, 256, 512, 1024 })
  {
    scene->SetImageSize(pixels, pixels);
    ok = ok && study.Measure("pixels", double(pixels) * pixels, base);
  }
  scene->SetImageSize(256, 256);
  for (int iterations : { 1, 2, 4, 8 })
  {
    s->SetIterations(iterations);
    ok = ok && study.Measure("iterations", iterations, base);
  }
  s->SetIterations(1);
  // Surfaces added one by one: the scene's (skin, bone), then one between and one beyond them.
  std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>> surfaces;
  for (int k = 0; k < scene->GetNumberOfIsosurfaces(); ++k)
  {
    surfaces.emplace_back(scene->GetIsosurface(k));
  }
  for (double value : { 1200.0, 2300.0 })
  {
    auto surface = vtkSmartPointer<vtkMCVolumeIsosurface>::New();
    surface->ApplyPreset(vtkMCVolumeIsosurface::PRESET_BONE);
    surface->SetValue(value);
    surfaces.push_back(surface);
  }
  for (int count = 1; count <= 4 && ok; ++count)
  {
    scene->RemoveAllIsosurfaces();
    for (int k = 0; k < count; ++k)
    {
      scene->AddIsosurface(surfaces[k]);
    }
    ok = study.Measure("surfaces", count, base);
  }
  return ok;
}
} // namespace mcvbench
