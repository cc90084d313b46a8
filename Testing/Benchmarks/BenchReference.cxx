// mcvolume-bench -- speed of the CPU reference on a real scan, printed with ratios against a
// peer measured in the same run (never asserted: machines are noisy).
//
//   1. First-hit pass of CThead (skin 700, bone 1700) at 512 x 512: Embree's brick grid against
//      plain marching through every cell with the same exact intersector.
//   2. The paper's preview and final presets (Table 1) on CThead under grace.hdr at 512 x 512:
//      seconds per pass, samples per second, and the composite's estimated RMS error.
//
// Usage: mcvolume-bench [DATA_DIR] [--size N] [--repeat N] [--final]
#include "vtkCamera.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkNew.h"
#include "vtkTrivialProducer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace
{
double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
} // namespace

int main(int argc, char** argv)
{
  std::string data = MCV_DATA_DIR;
  int size = 512, repeat = 3;
  bool final = false;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc)
    {
      size = std::atoi(argv[++i]);
    }
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
    {
      repeat = std::max(1, std::atoi(argv[++i]));
    }
    else if (!std::strcmp(argv[i], "--final"))
    {
      final = true;
    }
    else
    {
      data = argv[i];
    }
  }
  vtkNew<vtkMCVolumeScanReader> reader;
  reader->SetFileName((data + "/volumes/CThead.mhd").c_str());
  if (!reader->Read())
  {
    std::fprintf(stderr, "mcvolume-bench: %s\n", reader->GetErrorMessage());
    return 1;
  }
  vtkNew<vtkTrivialProducer> volume;
  volume->SetOutput(reader->GetOutput());
  double b[6];
  reader->GetOutput()->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  vtkNew<vtkCamera> camera;
  camera->SetFocalPoint(c);
  // CThead's slice 0 is the top of the head: anatomical up is -z.
  camera->SetPosition(c[0] + 170, c[1] - 510, c[2] - 80);
  camera->SetViewUp(0, 0, -1);
  camera->SetViewAngle(33);
  vtkNew<vtkMCVolumeReferenceRenderer> renderer;
  renderer->SetInputConnection(volume->GetOutputPort());
  renderer->SetCamera(camera);
  renderer->SetImageSize(size, size);
  vtkNew<vtkMCVolumeIsosurface> skin, bone;
  skin->SetValue(700);
  skin->SetDiffuse(0.85, 0.62, 0.52);
  skin->SetSpecular(0.06, 0.06, 0.06);
  skin->SetTransmission(0.9, 0.6, 0.5);
  skin->SetSpecularExponent(12);
  skin->SetTransmissionExponent(3);
  bone->SetValue(1700);
  bone->SetDiffuse(0.9, 0.88, 0.8);
  bone->SetSpecular(0.25, 0.25, 0.25);
  bone->SetSpecularExponent(48);
  renderer->AddIsosurface(skin);
  renderer->AddIsosurface(bone);
  vtkNew<vtkMCVolumeEnvironmentReader> env;
  env->SetFileName((data + "/envmaps/grace.hdr").c_str());
  if (!env->Load(renderer->GetEnvironment()))
  {
    std::fprintf(stderr, "mcvolume-bench: %s\n", env->GetErrorMessage());
    return 1;
  }
  std::printf("CThead 256x256x113 (skin 700, bone 1700), %dx%d pixels, %u hardware threads\n\n",
    size, size, std::thread::hardware_concurrency());

  // 1. First hit: Embree brick grid vs plain marching of the same exact intersector.
  renderer->FirstHitOnlyOn();
  double times[2];
  for (int embree = 1; embree >= 0; --embree)
  {
    renderer->SetUseEmbree(embree);
    std::vector<double> t;
    for (int r = 0; r < repeat; ++r)
    {
      renderer->Modified();
      renderer->Update();
      t.push_back(renderer->GetPassTime("first-hit"));
    }
    times[embree] = Median(t);
  }
  std::printf("first-hit pass (median of %d)\n", repeat);
  std::printf("  %-44s %8.3f s  %7.2f Mrays/s\n", "plain marching, exact cell roots (peer)", times[0],
    size * size / times[0] / 1e6);
  std::printf("  %-44s %8.3f s  %7.2f Mrays/s\n", "Embree brick grid, exact cell roots", times[1],
    size * size / times[1] / 1e6);
  std::printf("  speed-up of the brick grid: %.2fx (%ld of %ld bricks active)\n\n", times[0] / times[1],
    renderer->GetActiveBrickCount(), renderer->GetBrickCount());

  // 2. The paper's presets, whole renders.
  renderer->FirstHitOnlyOff();
  renderer->SetUseEmbree(true);
  std::vector<int> presets = { vtkMCVolumeRenderSettings::PRESET_PREVIEW };
  if (final)
  {
    presets.push_back(vtkMCVolumeRenderSettings::PRESET_FINAL);
  }
  for (int preset : presets)
  {
    vtkMCVolumeRenderSettings* s = renderer->GetSettings();
    s->ApplyPreset(preset);
    renderer->Modified();
    renderer->Update();
    vtkImageData* out = renderer->GetOutput();
    const double hits = static_cast<double>(renderer->GetHitPixelCount());
    std::printf("%s preset (paper Table 1), one iteration, %.0f hit pixels\n",
      preset == vtkMCVolumeRenderSettings::PRESET_FINAL ? "final" : "preview", hits);
    struct Row
    {
      const char* Pass;
      const char* Samples;
      double PerPixel;
    };
    const Row rows[] = { { "first-hit", nullptr, 1 },
      { "beauty", "beauty.diffuse.samples",
        static_cast<double>(s->GetDiffuseSamples() + s->GetSpecularSamples()) },
      { "ao", "ao.samples", static_cast<double>(s->GetAmbientOcclusionRays()) },
      { "sss", "sss.samples",
        static_cast<double>(s->GetSubsurfacePrimarySamples() * s->GetSubsurfaceSecondarySamples()) },
      { "composite", nullptr, 0 } };
    for (const Row& row : rows)
    {
      const double t = renderer->GetPassTime(row.Pass);
      if (row.PerPixel > 0 && t > 0)
      {
        std::printf("  %-10s %8.3f s  %8.2f M samples/s\n", row.Pass, t, hits * row.PerPixel / t / 1e6);
      }
      else
      {
        std::printf("  %-10s %8.3f s\n", row.Pass, t);
      }
    }
    std::printf("  %-10s %8.3f s   composite RMS error ~ %.4f (estimated from the variance)\n\n",
      "total", renderer->GetRenderTime(), renderer->GetEstimatedRMSError("composite"));
    (void)out;
  }
  return 0;
}
