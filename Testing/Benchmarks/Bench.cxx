// mcvolume-bench -- speed of both renderers on a real scan, printed with ratios against a peer
// measured in the same run (never asserted: machines are noisy).
//
//   1. First-hit pass of CThead (skin 700, bone 1700) at 512 x 512: Embree's brick grid against
//      plain marching through every cell with the same exact intersector.
//   2. The paper's preview and final presets (Table 1) on CThead under grace.hdr at 512 x 512:
//      seconds per pass (each the median of --repeat iterations), samples per second, and the
//      composite's estimated RMS error.
//   3. With a display: the GPU mapper's first hit + composite against vtkGPUVolumeRayCastMapper
//      (isosurface, shaded) on the same context, at VTK's default sample distance and at our step,
//      from the scene's camera and an oblique one, with the filtered and the exact march and
//      without skipping; the same presets pass by pass (GPU SSS against the reference's); each
//      marching pass's texture fetches per hit pixel (the counting variant) and its fraction of
//      the fetch-rate limit measured in the same run (a shader that only fetches).
//
//      Interactive frames (Documentation/VTKMapper.md): a drag at vtkRenderWindowInteractor's
//      15 frames/s, the camera turned a degree a frame, against a full preview iteration of the
//      same view and window (the peer), and the time from letting go to 5 % of the object's mean.
//
//   4. --scaling FILE.csv instead: how each pass's time grows with the volume, the image, the
//      iterations and the surfaces, on both renderers (mcvScaling.h; scripts/performance.sh
//      plots it into Documentation/performance).
//
// Usage: mcvolume-bench [DATA_DIR] [--size N] [--repeat N] [--final] [--json FILE]
//                       [--scaling FILE.csv]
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

#include "mcvFetchLimit.h"
#include "mcvScaling.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <array>
#include <map>
#include <cstring>
#include <fstream>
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
  std::printf("%s, one iteration (median of the runs), %.0f hit pixels\n", title, hits);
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

using Json = nlohmann::json;

// Seconds per pass (and "total") of one iteration, each the median of `repeat` renders, after
// one more that compiles the GPU's shader variants where `warmUp`; empty where a render fails.
using PassTimes = std::map<std::string, double>;
PassTimes MedianPassTimes(
  int repeat, bool warmUp, const std::function<bool()>& render, vtkMCVolumeRenderStatistics* stats)
{
  const char* passes[] = { "first-hit", "beauty", "ao", "sss", "composite" };
  std::map<std::string, std::vector<double>> runs;
  for (int r = warmUp ? -1 : 0; r < repeat; ++r)
  {
    if (!render())
    {
      return {};
    }
    if (r < 0)
    {
      continue;
    }
    for (const char* pass : passes)
    {
      runs[pass].push_back(stats->GetPassTime(pass));
    }
    runs["total"].push_back(stats->GetRenderTime());
  }
  PassTimes median;
  for (const auto& [pass, seconds] : runs)
  {
    median[pass] = Median(seconds);
  }
  return median;
}

// The same for the GPU mapper.
PassTimes TimeGPUPasses(
  vtkRenderer* renderer, vtkMCVolumeMapper* ours, vtkVolume* ourActor, int repeat)
{
  return MedianPassTimes(
    repeat, true, [&] { return ours->RenderLayers(renderer, ourActor, 1); }, ours->GetStatistics());
}

// The peer a VTK user would pick: vtkGPUVolumeRayCastMapper in isosurface blend mode with shading
// on the scene's two isovalues.
vtkSmartPointer<vtkVolume> MakePeer(vtkImageData* data, vtkMCVolumeScene* scene)
{
  vtkNew<vtkGPUVolumeRayCastMapper> peer;
  peer->SetInputData(data);
  peer->SetBlendModeToIsoSurface();
  vtkNew<vtkVolumeProperty> property;
  property->ShadeOn();
  for (int k = 0; k < scene->GetNumberOfIsosurfaces(); ++k)
  {
    property->GetIsoSurfaceValues()->SetValue(k, scene->GetIsosurface(k)->GetValue());
  }
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0.8, 0.6, 0.5);
  color->AddRGBPoint(3272, 0.9, 0.9, 0.8);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 1.0);
  opacity->AddPoint(3272, 1.0);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  auto actor = vtkSmartPointer<vtkVolume>::New();
  actor->SetMapper(peer);
  actor->SetProperty(property);
  return actor;
}

// 3a. From each camera, on the same context and data: the peer at VTK's default sample distance
// and at our step, and our first hit + composite (every Monte-Carlo pass off) with the filtered
// march, the exact march and without skipping.
void BenchFirstHit(vtkRenderWindow* window, vtkRenderer* renderer, vtkMCVolumeMapper* ours,
  vtkVolume* ourActor, vtkVolume* peerActor, double step, int repeat, Json& out)
{
  auto* peer = vtkGPUVolumeRayCastMapper::SafeDownCast(peerActor->GetMapper());
  vtkCamera* sceneCamera = renderer->GetActiveCamera();
  vtkNew<vtkCamera> oblique;
  oblique->DeepCopy(sceneCamera);
  oblique->Azimuth(30);
  oblique->Elevation(20);
  oblique->OrthogonalizeViewUp();
  std::printf("GPU first hit, %dx%d (median of %d frames, %s)\n", window->GetSize()[0],
    window->GetSize()[1], repeat, reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  for (vtkCamera* camera : { sceneCamera, oblique.GetPointer() })
  {
    const bool isOblique = camera == oblique.GetPointer();
    renderer->SetActiveCamera(camera);
    renderer->AddVolume(peerActor);
    peer->AutoAdjustSampleDistancesOn();
    const double peerDefault = TimeRenders(window, repeat, [] {});
    peer->AutoAdjustSampleDistancesOff();
    peer->SetSampleDistance(static_cast<float>(step));
    const double peerEqual = TimeRenders(window, repeat, [] {});
    renderer->RemoveVolume(peerActor);
    renderer->AddVolume(ourActor);
    // Each frame starts over (a modified mapper), so that every frame runs the first-hit pass.
    auto timeOurs = [&](bool filtered, bool skipping, bool exactCrossings)
    {
      ours->SetFilteredMarching(filtered);
      ours->SetEmptySpaceSkipping(skipping);
      ours->SetExactCrossings(exactCrossings);
      return TimeRenders(window, repeat, [&] { ours->Modified(); });
    };
    const double filtered = timeOurs(true, true, false);
    const double exact = timeOurs(false, true, false);
    const double marching = timeOurs(true, false, false);
    const double crossings = timeOurs(true, true, true);
    ours->FilteredMarchingOn();
    ours->EmptySpaceSkippingOn();
    ours->ExactCrossingsOff();
    renderer->RemoveVolume(ourActor);
    std::printf("  %s camera\n", isOblique ? "oblique (azimuth 30, elevation 20)" : "scene's");
    std::printf("    %-62s %8.3f s\n",
      "vtkGPUVolumeRayCastMapper, isosurface, shaded, default step", peerDefault);
    std::printf("    %-62s %8.3f s\n", "vtkGPUVolumeRayCastMapper at our step (peer)", peerEqual);
    std::printf("    %-62s %8.3f s  (%.1fx faster than the peer; %.1fx at its default)\n",
      "vtkMCVolumeMapper first hit + composite, filtered march", filtered, peerEqual / filtered,
      peerDefault / filtered);
    std::printf("    %-62s %8.3f s\n", "  the same with the exact march", exact);
    std::printf("    %-62s %8.3f s  (skipping saves %.1fx)\n", "  the same without skipping",
      marching, marching / filtered);
    std::printf("    %-62s %8.3f s  (%.2fx the time; %.1fx faster than the peer)\n",
      "  the same with exact crossings", crossings, crossings / filtered, peerEqual / crossings);
    const std::string suffix = isOblique ? "_oblique" : "";
    out["first_hit_vs_peer" + suffix] = filtered / peerEqual;
    out["first_hit_vs_peer_default_step" + suffix] = filtered / peerDefault;
    out["seconds"]["first_hit" + suffix] = { { "peer_default_step", peerDefault },
      { "peer_equal_step", peerEqual }, { "filtered", filtered }, { "exact", exact },
      { "no_skipping", marching }, { "exact_crossings", crossings } };
  }
  renderer->SetActiveCamera(sceneCamera);
  std::printf("\n");
}

// Each rate's median over the rounds of BenchFetches.
mcvbench::FetchRates MedianRates(const std::vector<mcvbench::FetchRates>& limits)
{
  auto medianOf = [&](double mcvbench::FetchRates::*rate)
  {
    std::vector<double> values;
    values.reserve(limits.size());
    for (const mcvbench::FetchRates& limit : limits)
    {
      values.push_back(limit.*rate);
    }
    return Median(values);
  };
  mcvbench::FetchRates limit;
  limit.Texel = medianOf(&mcvbench::FetchRates::Texel);
  limit.Filtered = medianOf(&mcvbench::FetchRates::Filtered);
  limit.IncoherentTexel = medianOf(&mcvbench::FetchRates::IncoherentTexel);
  limit.IncoherentFiltered = medianOf(&mcvbench::FetchRates::IncoherentFiltered);
  limit.UntakenBranchCost = medianOf(&mcvbench::FetchRates::UntakenBranchCost);
  return limit;
}

// 3c. Each marching pass's fetches (the counting variant, one iteration of the preset) against
// the fetch-rate limit of a shader that only fetches, measured on the same context. Each of
// `repeat` rounds measures the limit and then times one iteration, so that both see the machine
// at the same speed (a shared machine's drifts by tens of percent over a run); a pass's fraction
// is the median of the rounds', printed with their range. Each round also times the iteration
// with every pixel drawing the same random numbers (SamePixelSamples): neighbouring pixels'
// secondary rays then run side by side, the best any ordering of rays into coherent bundles could
// do, so its fraction bounds what such a renderer could reach with these shaders.
void BenchFetches(vtkRenderWindow* window, vtkRenderer* renderer, vtkMCVolumeMapper* ours,
  vtkVolume* ourActor, vtkImageData* data, int repeat, Json& out)
{
  vtkMCVolumeRenderStatistics* stats = ours->GetStatistics();
  std::vector<mcvbench::FetchRates> limits;
  std::vector<PassTimes> rounds[2];
  limits.reserve(repeat);
  // One iteration, after one that compiles its variant where `warmUp`.
  auto iteration = [&](bool same, bool warmUp)
  {
    ours->SetSamePixelSamples(same);
    PassTimes times = MedianPassTimes(
      1, warmUp, [&] { return ours->RenderLayers(renderer, ourActor, 1); }, stats);
    ours->SamePixelSamplesOff();
    return times;
  };
  for (int r = 0; r < repeat; ++r)
  {
    limits.push_back(mcvbench::MeasureFetchRates(window, data, repeat));
    rounds[0].push_back(iteration(false, false));
    rounds[1].push_back(iteration(true, r == 0));
  }
  // The fetches per pass of one counted iteration, for each variant.
  std::map<std::string, std::array<double, 4>> counts[2];
  bool ok = true;
  for (int same = 0; same < 2; ++same)
  {
    ours->FetchCountingOn();
    ours->SetSamePixelSamples(same != 0);
    ok = ours->RenderLayers(renderer, ourActor, 1) && ok;
    ours->FetchCountingOff();
    ours->SamePixelSamplesOff();
    for (const char* pass : { "first-hit", "ao", "sss" })
    {
      counts[same][pass] = { stats->GetPassFetches(pass, "texel"),
        stats->GetPassFetches(pass, "filtered"), stats->GetPassFetches(pass, "map"),
        stats->GetPassFetches(pass, "environment") };
    }
  }
  const mcvbench::FetchRates limit = MedianRates(limits);
  auto allTimed = [](const std::vector<PassTimes>& times) {
    return std::none_of(times.begin(), times.end(), [](const PassTimes& t) { return t.empty(); });
  };
  const bool timed = allTimed(rounds[0]) && allTimed(rounds[1]);
  if (!ok || !timed || limit.Texel <= 0.0 || limit.Filtered <= 0.0)
  {
    std::printf("GPU fetch counts: not available on this context\n\n");
    return;
  }
  const double hits = std::max<double>(1.0, static_cast<double>(stats->GetHitPixelCount()));
  std::printf("GPU fetches (counting variant) against the fetch-rate limit of a shader that only "
              "fetches (medians of %d rounds, each the limit and then one iteration):\n"
              "  limit %.0f M texel, %.0f M filtered fetches/s along coherent rays; "
              "%.0f M, %.0f M along incoherent ones\n",
    repeat, limit.Texel / 1e6, limit.Filtered / 1e6, limit.IncoherentTexel / 1e6,
    limit.IncoherentFiltered / 1e6);
  std::printf("  a branch no fragment takes, holding eight texel fetches, makes each coherent "
              "filtered step %.2fx as long (1.00 where the context jumps over it; more where it "
              "runs every branch under a mask, and a pass's rarely needed work costs every step)\n",
    limit.UntakenBranchCost);
  out["fetch_rates"] = { { "texel", limit.Texel }, { "filtered", limit.Filtered },
    { "incoherent_texel", limit.IncoherentTexel },
    { "incoherent_filtered", limit.IncoherentFiltered } };
  out["untaken_branch_cost"] = limit.UntakenBranchCost;
  // The time a pass's fetches take at the limit of round r, over the time it took there: against
  // the coherent limit (the target's measure) or the incoherent one (what scattered rays reach).
  auto fractions = [&](int same, const char* pass, bool coherent)
  {
    const std::array<double, 4>& n = counts[same].at(pass);
    std::vector<double> rates;
    for (int r = 0; r < repeat; ++r)
    {
      const double seconds = rounds[same][r].at(pass);
      const mcvbench::FetchRates& at = limits[r];
      if (seconds > 0.0 && at.Texel > 0.0 && at.Filtered > 0.0)
      {
        const double texelRate = coherent ? at.Texel : at.IncoherentTexel;
        const double filteredRate = coherent ? at.Filtered : at.IncoherentFiltered;
        rates.push_back(((n[0] + n[2] + n[3]) / texelRate + n[1] / filteredRate) / seconds);
      }
    }
    return rates;
  };
  for (const char* pass : { "first-hit", "ao", "sss" })
  {
    const std::vector<double> coherent = fractions(0, pass, true);
    if (coherent.empty())
    {
      continue;
    }
    const std::array<double, 4>& n = counts[0].at(pass);
    const auto [low, high] = std::minmax_element(coherent.begin(), coherent.end());
    const double incoherent = Median(fractions(0, pass, false));
    std::printf("  %-10s per hit pixel: %5.0f texel + %5.0f filtered + %4.0f map + %4.0f "
                "environment fetches; %5.1f %% of the limit (rounds %.1f-%.1f %%; %5.1f %% of the "
                "incoherent one)\n",
      pass, n[0] / hits, n[1] / hits, n[2] / hits, n[3] / hits, 100.0 * Median(coherent),
      100.0 * *low, 100.0 * *high, 100.0 * incoherent);
    out["fetch_limit_fraction"][pass] = Median(coherent);
    out["fetch_limit_fraction_rounds"][pass] = coherent;
    out["fetch_limit_fraction_incoherent"][pass] = incoherent;
    out["fetches_per_hit_pixel"][pass] = { { "texel", n[0] / hits }, { "filtered", n[1] / hits },
      { "map", n[2] / hits }, { "environment", n[3] / hits } };
  }
  std::printf("  every pixel drawing the same random numbers (neighbouring rays side by side: the "
              "bound on ordering rays into coherent bundles; a wrong image):\n");
  for (const char* pass : { "ao", "sss" })
  {
    const std::vector<double> same = fractions(1, pass, true);
    if (same.empty())
    {
      continue;
    }
    const auto [low, high] = std::minmax_element(same.begin(), same.end());
    std::vector<double> speedups;
    for (int r = 0; r < repeat; ++r)
    {
      if (rounds[1][r].at(pass) > 0.0)
      {
        speedups.push_back(rounds[0][r].at(pass) / rounds[1][r].at(pass));
      }
    }
    std::printf("  %-10s %5.1f %% of the limit (rounds %.1f-%.1f %%), %.2fx as fast as its own "
                "samples\n",
      pass, 100.0 * Median(same), 100.0 * *low, 100.0 * *high, Median(speedups));
    out["fetch_limit_fraction_same_samples"][pass] = Median(same);
    out["same_samples_speedup"][pass] = Median(speedups);
  }
  std::printf("\n");
}

// 3d. What exact crossings cost (vtkMCVolumeMapper::ExactCrossings, the setting that brings every
// layer's bias within 0.2 %): the preview preset's passes with it, against the same run's
// passes without it.
void BenchExactCrossings(vtkRenderer* renderer, vtkMCVolumeMapper* ours, vtkVolume* ourActor,
  vtkMCVolumeRenderSettings* s, int repeat, const PassTimes& stepped, Json& out)
{
  vtkMCVolumeRenderStatistics* stats = ours->GetStatistics();
  ours->ExactCrossingsOn();
  const PassTimes exact = TimeGPUPasses(renderer, ours, ourActor, repeat);
  ours->ExactCrossingsOff();
  if (exact.empty())
  {
    std::printf("GPU exact crossings: RenderLayers failed\n\n");
    return;
  }
  const double hits = static_cast<double>(stats->GetHitPixelCount());
  PrintPasses(
    "GPU preview preset with exact crossings", s, hits,
    [&](const char* pass) { return exact.at(pass); }, exact.at("total"),
    stats->GetEstimatedRMSError(mcv::Name(mcv::Layer::Composite)));
  std::printf("  exact crossings against the paper's march:");
  for (const char* pass : { "first-hit", "beauty", "ao", "sss" })
  {
    const double ratio = exact.at(pass) / stepped.at(pass);
    std::printf(" %s %.2fx", pass, ratio);
    out["exact_crossings_vs_stepped"][pass] = ratio;
  }
  std::printf("\n");
  // Where the time goes: the marching passes' fetches per hit pixel with exact crossings.
  ours->ExactCrossingsOn();
  ours->FetchCountingOn();
  const bool counted = ours->RenderLayers(renderer, ourActor, 1);
  ours->FetchCountingOff();
  ours->ExactCrossingsOff();
  for (const char* pass : { "first-hit", "ao", "sss" })
  {
    if (!counted)
    {
      break;
    }
    const double texel = stats->GetPassFetches(pass, "texel") / hits;
    const double filtered = stats->GetPassFetches(pass, "filtered") / hits;
    const double map = stats->GetPassFetches(pass, "map") / hits;
    std::printf("  %-10s per hit pixel: %5.0f texel + %5.0f filtered + %4.0f map fetches\n", pass,
      texel, filtered, map);
    out["exact_crossings_fetches_per_hit_pixel"][pass] = { { "texel", texel },
      { "filtered", filtered }, { "map", map } };
  }
  std::printf("\n");
}

// 3. The GPU mapper on the reference's scene: first hit against the peer, the presets pass by
// pass (SSS against the reference's), and the fetch counts.
// Interactive frames against full iterations, both in the window at the still rate's and the
// dragging rate's allocated time, the camera turned a degree before each frame; the first frames
// of each kind compile their programs (and the interactive ones settle their size), so the
// medians are of those after.
void BenchInteractive(vtkRenderWindow* window, vtkRenderer* renderer, vtkMCVolumeMapper* ours,
  vtkVolume* actor, int repeat, Json& out)
{
  constexpr double kStill = 1e-4, kDragging = 15.0;
  constexpr int kSettle = 6;
  vtkCamera* camera = renderer->GetActiveCamera();
  auto frames = [&](
                  double rate, int count, std::vector<double>& seconds, std::vector<double>& scales)
  {
    window->SetDesiredUpdateRate(rate);
    for (int i = 0; i < count; ++i)
    {
      camera->Azimuth(1.0);
      const auto start = std::chrono::steady_clock::now();
      window->Render();
      glFinish();
      if (i >= (rate == kStill ? 1 : kSettle))
      {
        seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        scales.push_back(ours->GetLastFrameInteractive() ? ours->GetLastFrameScale() : 1.0);
      }
    }
  };
  std::vector<double> full, interactive, unused, scales;
  frames(kStill, 1 + repeat, full, unused);
  frames(kDragging, kSettle + 4 * repeat, interactive, scales);
  const double frame = Median(interactive), iteration = Median(full);
  // Letting go: the still plan to 5 % of the object's mean (RenderLayers, as the stopping rule
  // measures it), bounded by two minutes.
  vtkMCVolumeRenderSettings* s = ours->GetScene()->GetSettings();
  const double target = s->GetTargetRelativeError(), budget = s->GetTimeBudget();
  s->SetTargetRelativeError(0.05);
  s->SetTimeBudget(120.0);
  window->SetDesiredUpdateRate(kStill);
  const auto start = std::chrono::steady_clock::now();
  const bool rendered = ours->RenderLayers(renderer, actor, 0);
  const double settle =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s->SetTargetRelativeError(target);
  s->SetTimeBudget(budget);
  std::printf("GPU interactive frame at %d frames/s: %.3f s (%.1f frames/s, scale %.2f) against "
              "%.3f s per full preview iteration: %.1fx faster; let go, %.1f s to 5 %% of the "
              "object's mean (%d iterations)\n\n",
    static_cast<int>(kDragging), frame, 1.0 / frame, Median(scales), iteration, iteration / frame,
    settle, rendered ? ours->GetStatistics()->GetIterations() : -1);
  out["interactive_frame_vs_iteration"] = iteration / frame;
  out["seconds"]["interactive"] = { { "frame", frame }, { "full_iteration", iteration },
    { "to_5_percent", settle } };
  out["interactive_scale"] = Median(scales);
}

void BenchGPU(vtkMCVolumeReferenceRenderer* scene, const std::vector<int>& presets, int size,
  int repeat, double referenceSSS, Json& out)
{
  vtkImageData* data = vtkImageData::SafeDownCast(scene->GetInputDataObject(0, 0));
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(size, size);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer->SetActiveCamera(scene->GetScene()->GetCamera());
  window->Render();
  out["device"] = reinterpret_cast<const char*>(glGetString(GL_RENDERER));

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
  double spacing[3];
  data->GetSpacing(spacing);
  const double step = s->GetStepFactor() * std::min({ spacing[0], spacing[1], spacing[2] });
  BenchFirstHit(
    window, renderer, ours, ourActor, MakePeer(data, scene->GetScene()), step, repeat, out);

  renderer->AddVolume(ourActor);
  for (int preset : presets)
  {
    s->ApplyPreset(preset);
    const PassTimes seconds = TimeGPUPasses(renderer, ours, ourActor, repeat);
    if (seconds.empty())
    {
      std::printf("GPU preset: RenderLayers failed\n");
      return;
    }
    const bool final = preset == vtkMCVolumeRenderSettings::PRESET_FINAL;
    const double hits = static_cast<double>(ours->GetStatistics()->GetHitPixelCount());
    PrintPasses(
      final ? "GPU final preset (paper Table 1)" : "GPU preview preset (paper Table 1)", s, hits,
      [&](const char* pass) { return seconds.at(pass); }, seconds.at("total"),
      ours->GetStatistics()->GetEstimatedRMSError(mcv::Name(mcv::Layer::Composite)));
    if (!final)
    {
      const double gpuSSS = seconds.at("sss");
      std::printf("GPU accurate SSS %.3f s against the reference's %.3f s: %.2fx its time\n\n",
        gpuSSS, referenceSSS, gpuSSS / referenceSSS);
      out["sss_gpu_vs_reference"] = gpuSSS / referenceSSS;
      out["seconds"]["sss"] = { { "gpu", gpuSSS }, { "reference", referenceSSS } };
      BenchFetches(window, renderer, ours, ourActor, data, repeat, out);
      BenchExactCrossings(renderer, ours, ourActor, s, repeat, seconds, out);
      BenchInteractive(window, renderer, ours, ourActor, repeat, out);
    }
  }
}
} // namespace

int main(int argc, char** argv)
{
  std::string data = MCV_DATA_DIR;
  int size = 512, repeat = 3;
  bool final = false;
  std::string jsonPath, scalingPath;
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
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
    {
      jsonPath = argv[++i];
    }
    else if (!std::strcmp(argv[i], "--scaling") && i + 1 < argc)
    {
      scalingPath = argv[++i];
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
  if (!scalingPath.empty())
  {
    renderer->Update(); // the scan as the renderer's input
    return mcvbench::RunScaling(renderer, scalingPath, std::getenv("DISPLAY") != nullptr) ? 0 : 1;
  }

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
  Json json;
  json["image"] = { size, size };
  json["seconds"]["reference_first_hit"] = { { "plain", times[0] }, { "embree", times[1] } };

  // 2. The paper's presets, whole renders.
  renderer->FirstHitOnlyOff();
  renderer->SetUseEmbree(true);
  std::vector<int> presets = { vtkMCVolumeRenderSettings::PRESET_PREVIEW };
  if (final)
  {
    presets.push_back(vtkMCVolumeRenderSettings::PRESET_FINAL);
  }
  double referenceSSS = 0.0;
  for (int preset : presets)
  {
    vtkMCVolumeRenderSettings* s = renderer->GetScene()->GetSettings();
    s->ApplyPreset(preset);
    const PassTimes seconds = MedianPassTimes(
      repeat, false,
      [&]
      {
        renderer->Modified();
        renderer->Update();
        return true;
      },
      renderer->GetStatistics());
    PrintPasses(
      preset == vtkMCVolumeRenderSettings::PRESET_FINAL
        ? "reference final preset (paper Table 1)"
        : "reference preview preset (paper Table 1)",
      s, static_cast<double>(renderer->GetStatistics()->GetHitPixelCount()),
      [&](const char* pass) { return seconds.at(pass); }, seconds.at("total"),
      renderer->GetStatistics()->GetEstimatedRMSError(mcv::Name(mcv::Layer::Composite)));
    if (preset == vtkMCVolumeRenderSettings::PRESET_PREVIEW)
    {
      referenceSSS = seconds.at("sss");
      json["seconds"]["reference_preview"] = seconds.at("total");
    }
  }
  if (std::getenv("DISPLAY"))
  {
    BenchGPU(renderer, presets, size, repeat, referenceSSS, json);
  }
  else
  {
    std::printf("GPU: skipped (no DISPLAY; run under xvfb-run -a or on a display)\n");
  }
  if (!jsonPath.empty())
  {
    std::ofstream file(jsonPath);
    file << json.dump(2) << "\n";
    if (!file)
    {
      std::fprintf(stderr, "mcvolume-bench: cannot write %s\n", jsonPath.c_str());
      return 1;
    }
    std::printf("figures written to %s\n", jsonPath.c_str());
  }
  return 0;
}
