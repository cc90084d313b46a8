// mcvolume-bench -- speed of both renderers on a real scan, printed with ratios against a peer
// measured in the same run (never asserted: machines are noisy).
//
//   1. First-hit pass of CThead (skin 700, bone 1700) at 512 x 512: Embree's brick grid against
//      plain marching through every cell with the same exact intersector.
//   2. The paper's preview and final presets (Table 1) on CThead under grace.hdr at 512 x 512:
//      seconds per pass, samples per second, and the composite's estimated RMS error.
//   3. With a display: the GPU mapper's first hit against vtkGPUVolumeRayCastMapper (isosurface,
//      shaded) on the same context, with and without empty-space skipping, and the same presets
//      pass by pass.
//
// Usage: mcvolume-bench [DATA_DIR] [--size N] [--repeat N] [--final]
#include "mcvLayerTable.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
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
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkMCVolumeMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTrivialProducer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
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

// Seconds of one window->Render(), median of `repeat`, after a warm-up render.
double TimeRenders(vtkRenderWindow* window, int repeat, const std::function<void()>& beforeEach)
{
  window->Render();
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r)
  {
    beforeEach();
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    glFinish();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return Median(t);
}

// One preset's passes: seconds and samples per second, for either renderer.
void PrintPasses(const char* title, vtkMCVolumeRenderSettings* s, double hits,
  const std::function<double(const char*)>& passTime, double total, double rms)
{
  std::printf("%s, one iteration, %.0f hit pixels\n", title, hits);
  struct Row
  {
    const char* Pass;
    double PerPixel;
  };
  const Row rows[] = { { mcv::PassName(mcv::Pass::FirstHit), 1 },
    { mcv::PassName(mcv::Pass::Beauty),
      static_cast<double>(s->GetDiffuseSamples() + s->GetSpecularSamples()) },
    { mcv::PassName(mcv::Pass::AmbientOcclusion),
      static_cast<double>(s->GetAmbientOcclusionRays()) },
    { mcv::PassName(mcv::Pass::Subsurface),
      static_cast<double>(s->GetSubsurfacePrimarySamples() * s->GetSubsurfaceSecondarySamples()) },
    { mcv::PassName(mcv::Pass::Composite), 0 } };
  for (const Row& row : rows)
  {
    const double t = passTime(row.Pass);
    if (row.PerPixel > 0 && t > 0)
    {
      std::printf(
        "  %-10s %8.3f s  %8.2f M samples/s\n", row.Pass, t, hits * row.PerPixel / t / 1e6);
    }
    else
    {
      std::printf("  %-10s %8.3f s\n", row.Pass, t);
    }
  }
  std::printf("  %-10s %8.3f s   composite RMS error ~ %.4f (estimated from the variance)\n\n",
    "total", total, rms);
}

// 3. On the same OpenGL context and data: our first-hit pass (every Monte-Carlo pass off, so a
// frame is the first hit and the composite) against VTK's vtkGPUVolumeRayCastMapper in
// isosurface blend mode with shading, the peer a VTK user would pick; then our preview preset.
void BenchGPU(
  vtkMCVolumeReferenceRenderer* scene, const std::vector<int>& presets, int size, int repeat)
{
  vtkImageData* data = vtkImageData::SafeDownCast(scene->GetInputDataObject(0, 0));
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(size, size);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer->SetActiveCamera(scene->GetScene()->GetCamera());

  vtkNew<vtkGPUVolumeRayCastMapper> peer;
  peer->SetInputData(data);
  peer->SetBlendModeToIsoSurface();
  vtkNew<vtkVolumeProperty> property;
  property->ShadeOn();
  property->GetIsoSurfaceValues()->SetValue(0, scene->GetScene()->GetIsosurface(0)->GetValue());
  property->GetIsoSurfaceValues()->SetValue(1, scene->GetScene()->GetIsosurface(1)->GetValue());
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0.8, 0.6, 0.5);
  color->AddRGBPoint(3272, 0.9, 0.9, 0.8);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 1.0);
  opacity->AddPoint(3272, 1.0);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  vtkNew<vtkVolume> peerActor;
  peerActor->SetMapper(peer);
  peerActor->SetProperty(property);
  renderer->AddVolume(peerActor);
  const double peerTime = TimeRenders(window, repeat, [] {});
  renderer->RemoveVolume(peerActor);

  // The reference's scene itself, handed to the GPU backend; first every Monte-Carlo pass off.
  vtkNew<vtkMCVolumeMapper> ours;
  ours->SetInputData(data);
  ours->SetScene(scene->GetScene());
  vtkMCVolumeRenderSettings* s = ours->GetScene()->GetSettings();
  s->SetDiffuseSamples(0);
  s->SetSpecularSamples(0);
  s->SetAmbientOcclusionRays(0);
  s->SetSubsurfacePrimarySamples(0);
  vtkNew<vtkVolume> ourActor;
  ourActor->SetMapper(ours);
  renderer->AddVolume(ourActor);
  // Each frame starts over (a modified mapper), so that every frame runs the first-hit pass.
  const double ourTime = TimeRenders(window, repeat, [&] { ours->Modified(); });
  ours->EmptySpaceSkippingOff();
  const double marchTime = TimeRenders(window, repeat, [&] { ours->Modified(); });
  ours->EmptySpaceSkippingOn();
  std::printf("GPU first hit, %dx%d (median of %d frames, %s)\n", size, size, repeat,
    reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  std::printf(
    "  %-58s %8.3f s\n", "vtkGPUVolumeRayCastMapper, isosurface blend, shaded (peer)", peerTime);
  std::printf("  %-58s %8.3f s  (%.2fx the peer's time)\n",
    "vtkMCVolumeMapper first hit + composite", ourTime, ourTime / peerTime);
  std::printf("  %-58s %8.3f s  (skipping saves %.2fx)\n\n",
    "  the same without empty-space skipping", marchTime, marchTime / ourTime);

  for (int preset : presets)
  {
    s->ApplyPreset(preset);
    // The first render of a preset compiles its shader variants; time the second.
    if (!ours->RenderLayers(renderer, ourActor, 1) || !ours->RenderLayers(renderer, ourActor, 1))
    {
      std::printf("GPU preset: RenderLayers failed\n");
      return;
    }
    const double hits = static_cast<double>(ours->GetStatistics()->GetHitPixelCount());
    PrintPasses(
      preset == vtkMCVolumeRenderSettings::PRESET_FINAL ? "GPU final preset (paper Table 1)"
                                                        : "GPU preview preset (paper Table 1)",
      s, hits, [&](const char* pass) { return ours->GetStatistics()->GetPassTime(pass); },
      ours->GetStatistics()->GetRenderTime(),
      ours->GetStatistics()->GetEstimatedRMSError(mcv::Name(mcv::Layer::Composite)));
  }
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
  renderer->GetScene()->SetCamera(camera);
  renderer->GetScene()->SetImageSize(size, size);
  // The library's presets (the skin's F0 0.03 and opacity 0.6 do not enter these passes' cost).
  vtkNew<vtkMCVolumeIsosurface> skin, bone;
  skin->ApplyPreset(vtkMCVolumeIsosurface::PRESET_SKIN);
  skin->SetValue(700);
  bone->ApplyPreset(vtkMCVolumeIsosurface::PRESET_BONE);
  bone->SetValue(1700);
  renderer->GetScene()->AddIsosurface(skin);
  renderer->GetScene()->AddIsosurface(bone);
  vtkNew<vtkMCVolumeEnvironmentReader> env;
  env->SetFileName((data + "/envmaps/grace.hdr").c_str());
  if (!env->Load(renderer->GetScene()->GetEnvironment()))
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
      t.push_back(renderer->GetStatistics()->GetPassTime(mcv::PassName(mcv::Pass::FirstHit)));
    }
    times[embree] = Median(t);
  }
  std::printf("first-hit pass (median of %d)\n", repeat);
  std::printf("  %-44s %8.3f s  %7.2f Mrays/s\n", "plain marching, exact cell roots (peer)",
    times[0], size * size / times[0] / 1e6);
  std::printf("  %-44s %8.3f s  %7.2f Mrays/s\n", "Embree brick grid, exact cell roots", times[1],
    size * size / times[1] / 1e6);
  std::printf("  speed-up of the brick grid: %.2fx (%ld of %ld bricks active)\n\n",
    times[0] / times[1], renderer->GetActiveBrickCount(), renderer->GetBrickCount());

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
    vtkMCVolumeRenderSettings* s = renderer->GetScene()->GetSettings();
    s->ApplyPreset(preset);
    renderer->Modified();
    renderer->Update();
    PrintPasses(
      preset == vtkMCVolumeRenderSettings::PRESET_FINAL
        ? "reference final preset (paper Table 1)"
        : "reference preview preset (paper Table 1)",
      s, static_cast<double>(renderer->GetStatistics()->GetHitPixelCount()),
      [&](const char* pass) { return renderer->GetStatistics()->GetPassTime(pass); },
      renderer->GetStatistics()->GetRenderTime(),
      renderer->GetStatistics()->GetEstimatedRMSError(mcv::Name(mcv::Layer::Composite)));
  }
  if (std::getenv("DISPLAY"))
  {
    BenchGPU(renderer, presets, size, repeat);
  }
  else
  {
    std::printf("GPU: skipped (no DISPLAY; run under xvfb-run -a or on a display)\n");
  }
  return 0;
}
