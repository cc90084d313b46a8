// The GPU mapper against the CPU reference, layer by layer (issue 3's validation): hit depth
// error in voxels against the exact roots, normal angle error, and every Monte-Carlo layer within
// the noise predicted by the two variances (vtkMCVolumeLayerComparison: per-pixel z-test and
// bias test), with independent seeds. Needs an OpenGL 3.2 context (xvfb-run); exits 125 without
// a display.
#include "mcvEmptySpace.h"
#include "mcvGPUTestMain.h"
#include "mcvGPUTestScene.h"
#include "mcvTestMaps.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkTrivialProducer.h"
#include "vtkVolumeProperty.h"
#include "vtkPiecewiseFunction.h"
#include "vtkMatrix4x4.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkContourValues.h"
#include "vtkColorTransferFunction.h"
#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkPointData.h"
#include "vtkMath.h"
#include "vtkShortArray.h"
#include "vtkSignedCharArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <vector>

using namespace mcvtest;

namespace
{
// A scan seen from the front and a little above (anatomical up is z * up), 35 degrees.
vtkSmartPointer<vtkCamera> ScanCamera(vtkImageData* scan, double up)
{
  double b[6];
  scan->GetBounds(b);
  const std::array<double, 3> c = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  return Camera({ c[0] + 170, c[1] - 500, c[2] + 90 * up }, c, { 0, 0, up }, 35.0);
}

// A scan of ../shared/data/volumes (MCV_DATA_DIR overrides the folder), read into `reader`.
bool ReadSharedScan(vtkMCVolumeScanReader* reader, const std::string& file)
{
  const char* env = std::getenv("MCV_DATA_DIR");
  reader->SetFileName(((env ? env : MCV_DATA_DIR) + std::string("/volumes/") + file).c_str());
  return reader->Read();
}

// The GPU's hits against the reference's where both hit the same surface (positions in voxels).
vtkSmartPointer<vtkMCVolumeLayerComparison> CompareHits(
  vtkImageData* gpu, vtkImageData* ref, double voxel)
{
  auto c = vtkSmartPointer<vtkMCVolumeLayerComparison>::New();
  c->SetTestData(gpu);
  c->SetBaselineData(ref);
  c->SetVoxelSize(voxel);
  EXPECT_TRUE(c->CompareHits());
  return c;
}
// Every layer of the GPU's render against the reference's (vtkMCVolumeLayerComparison): the
// Monte-Carlo ones by their noise, the deterministic ones by `tolerance` with up to `mismatch`
// of them beyond it. Prints the report under `name`.
void ExpectLayersAgree(vtkImageData* gpu, vtkImageData* ref, double tolerance, double mismatch,
  const std::string& name = "")
{
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(gpu);
  compare->SetBaselineData(ref);
  compare->SetAbsoluteTolerance(tolerance);
  compare->SetMismatchFraction(mismatch);
  const bool same = compare->Compare();
  std::cout << name << (name.empty() ? "" : ":\n") << compare->GetReport();
  EXPECT_TRUE(same) << name << "\n" << compare->GetReport();
}
} // namespace

TEST(GPUMapper, FirstHitAgainstExactRoots)
{
  // Step 0.5 voxel and 6 bisections bound the GPU's hit error by 0.5 / 2^7 = 0.004 voxel where
  // the step does not skip a crossing; float positions add ~1e-5.
  for (int phantom : { vtkMCVolumePhantomSource::SPHERE, vtkMCVolumePhantomSource::TRILINEAR,
         vtkMCVolumePhantomSource::SKIN_AND_BONE })
  {
    auto volume = Phantom(phantom, 41);
    auto camera = Camera({ 25.0, -70.0, 20.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 35.0);
    auto ref = Renderer(volume, camera, 48);
    ref->GetScene()->AddIsosurface(
      Surface(phantom == vtkMCVolumePhantomSource::TRILINEAR ? 3.0 : 500.0));
    if (phantom == vtkMCVolumePhantomSource::SKIN_AND_BONE)
    {
      ref->GetScene()->AddIsosurface(Surface(1500.0));
    }
    ref->Update();
    std::string error;
    auto gpu = RenderOnGPU(ref, 1, 0, error);
    ASSERT_TRUE(gpu) << error;
    auto e = CompareHits(gpu, ref->GetOutput(), 1.0);
    std::cout << vtkMCVolumePhantomSource::GetPhantomName(phantom) << ": depth error median "
              << e->GetPositionErrorQuantile(0.5) << " p99 " << e->GetPositionErrorQuantile(0.99)
              << " voxel; normal "
              << "median " << e->GetNormalErrorQuantile(0.5) << " p99 "
              << e->GetNormalErrorQuantile(0.99) << " deg; " << e->GetNumberOfMismatchedPixels()
              << " silhouette pixels of " << e->GetNumberOfComparedPixels() << "\n";
    ASSERT_GT(e->GetNumberOfComparedPixels(), 300);
    EXPECT_LT(e->GetPositionErrorQuantile(0.5), 0.004);
    EXPECT_LT(e->GetPositionErrorQuantile(0.99), 0.006);
    EXPECT_LT(e->GetNormalErrorQuantile(0.99), 0.5);
    EXPECT_LE(e->GetNumberOfMismatchedPixels(), e->GetNumberOfComparedPixels() / 100);
  }
}

// Every Monte-Carlo layer within the noise of the reference's, with independent seeds, under
// every sampling strategy and sequence (the GPU samples the environment from the reference's
// tables), the paper's table of directions that both renderers share, and adaptive sampling past
// its warm-up (each renderer selects from its own variances).
struct Sampling
{
  const char* Name;
  int Directions, Strategy, Sequence;
  bool Adaptive;
  int Iterations;
};

class GPUMapperSampling : public ::testing::TestWithParam<Sampling>
{
};

TEST_P(GPUMapperSampling, MonteCarloLayersWithinTheirNoise)
{
  const Sampling& sampling = GetParam();
  auto volume = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  auto camera = Camera({ 22.0, -62.0, 18.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0);
  auto ref = Renderer(volume, camera, 40);
  ref->GetScene()->AddIsosurface(Surface(500.0, 0.85, 0.08, 0.7, 12.0, 3.0));
  ref->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.25, 0.0, 48.0));
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  // AO with small steps so that the GPU's march resolves what the reference's exact test finds.
  s->SetAmbientOcclusionSteps(40);
  s->SetAmbientOcclusionStepSize(0.5);
  s->SetIterations(sampling.Iterations);
  s->SetSeed(1);
  s->SetRandomDirections(sampling.Directions);
  s->SetSamplingStrategy(sampling.Strategy);
  s->SetSamplingSequence(sampling.Sequence);
  s->SetAdaptiveSampling(sampling.Adaptive);
  ref->Update();
  std::string error;
  auto gpu = RenderOnGPU(ref, sampling.Iterations, 2, error);
  ASSERT_TRUE(gpu) << error;
  // Deterministic layers differ by the march's resolution: the depth tolerance is the bisection
  // bound relative to the scene's scale, normals and gradients by the hit error's effect.
  ExpectLayersAgree(gpu, ref->GetOutput(), 2e-3, 0.03, sampling.Name);
}

using S = vtkMCVolumeRenderSettings;
constexpr int kHashed = S::DIRECTIONS_HASHED;
INSTANTIATE_TEST_SUITE_P(Strategies, GPUMapperSampling,
  ::testing::Values(
    Sampling{ "paperRandom", kHashed, S::STRATEGY_PAPER, S::SEQUENCE_RANDOM, false, 3 },
    Sampling{ "paperSobol", kHashed, S::STRATEGY_PAPER, S::SEQUENCE_SOBOL, false, 3 },
    Sampling{ "bsdfRandom", kHashed, S::STRATEGY_BSDF, S::SEQUENCE_RANDOM, false, 3 },
    Sampling{ "bsdfSobol", kHashed, S::STRATEGY_BSDF, S::SEQUENCE_SOBOL, false, 3 },
    Sampling{ "environmentRandom", kHashed, S::STRATEGY_ENVIRONMENT, S::SEQUENCE_RANDOM, false, 3 },
    Sampling{ "environmentSobol", kHashed, S::STRATEGY_ENVIRONMENT, S::SEQUENCE_SOBOL, false, 3 },
    Sampling{ "misRandom", kHashed, S::STRATEGY_MIS, S::SEQUENCE_RANDOM, false, 3 },
    Sampling{ "misSobol", kHashed, S::STRATEGY_MIS, S::SEQUENCE_SOBOL, false, 3 },
    Sampling{ "misSobolAdaptive", kHashed, S::STRATEGY_MIS, S::SEQUENCE_SOBOL, true, 7 },
    Sampling{ "table", S::DIRECTIONS_TABLE, S::STRATEGY_PAPER, S::SEQUENCE_RANDOM, false, 3 }),
  [](const ::testing::TestParamInfo<Sampling>& info) { return std::string(info.param.Name); });

// Real scans from ../shared/data: hit depths against the exact roots and the beauty and AO layers
// within their noise, on CThead (skin 700, bone 1700) and engine (80, 190).
TEST(GPUMapper, RealScansAgainstTheReference)
{
  struct Scan
  {
    const char* File;
    double Iso[2];
    double Up;
  };
  for (const Scan& scan :
    { Scan{ "CThead.mhd", { 700.0, 1700.0 }, -1.0 }, Scan{ "engine.mhd", { 80.0, 190.0 }, 1.0 } })
  {
    vtkNew<vtkMCVolumeScanReader> reader;
    if (!ReadSharedScan(reader, scan.File))
    {
      GTEST_SKIP() << "real data missing: " << reader->GetErrorMessage();
    }
    vtkNew<vtkTrivialProducer> producer;
    producer->SetOutput(reader->GetOutput());
    auto ref = Renderer(producer, ScanCamera(reader->GetOutput(), scan.Up), 40);
    ref->GetScene()->AddIsosurface(Surface(scan.Iso[0], 0.8, 0.1));
    ref->GetScene()->AddIsosurface(Surface(scan.Iso[1], 0.9, 0.3));
    vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
    s->SetDiffuseSamples(8);
    s->SetSpecularSamples(8);
    s->SetAmbientOcclusionRays(8);
    s->SetAmbientOcclusionSteps(16);
    s->SetAmbientOcclusionStepSize(0.5);
    s->SetIterations(2);
    s->SetSeed(3);
    ref->Update();
    std::string error;
    auto gpu = RenderOnGPU(ref, 2, 4, error);
    ASSERT_TRUE(gpu) << error;
    auto e = CompareHits(gpu, ref->GetOutput(), 1.0);
    std::cout << scan.File << ": depth error median " << e->GetPositionErrorQuantile(0.5) << " p99 "
              << e->GetPositionErrorQuantile(0.99) << " voxel; " << e->GetNumberOfMismatchedPixels()
              << " silhouette pixels of " << e->GetNumberOfComparedPixels() << "\n";
    ASSERT_GT(e->GetNumberOfComparedPixels(), 200);
    // Real scans are noisy: thin features that a 0.5-voxel step skips show as a small tail.
    EXPECT_LT(e->GetPositionErrorQuantile(0.5), 0.004) << scan.File;
    EXPECT_LT(e->GetPositionErrorQuantile(0.95), 0.01) << scan.File;
    ExpectLayersAgree(gpu, ref->GetOutput(), 5e-3, 0.05, scan.File);
  }
}

// The eye path (translucency, emission) against the reference's exact crossings and per-cell
// quadrature: the head phantom with a refracting translucent skin and a translucent skull,
// sigma(s) and epsilon(s) from transfer functions, and the closed-form slab of the reference
// test. The GPU integrates by the midpoint rule at its step and finds crossings by bisection;
// refraction magnifies a crossing's error along the rest of the path, so a few paths near
// silhouettes and grazing crossings differ.
TEST(GPUMapper, EyePathAgainstTheReference)
{
  auto volume = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  auto ref = Renderer(volume, Camera({ 22.0, -62.0, 18.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0), 40);
  ref->GetScene()->AddIsosurface(Surface(500.0, 0.8, 0.0, 0.7, 12.0, 3.0));
  ref->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.0, 0.4, 48.0, 3.0));
  ref->GetScene()->GetIsosurface(0)->SetIndexOfRefraction(1.3);
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(400.0, 0.0);
  opacity->AddPoint(1000.0, 0.03);
  opacity->AddPoint(2000.0, 0.08);
  s->SetScalarOpacity(opacity);
  vtkNew<vtkColorTransferFunction> emission;
  emission->AddRGBPoint(0.0, 0.0, 0.0, 0.0);
  emission->AddRGBPoint(1200.0, 0.0, 0.0, 0.0);
  emission->AddRGBPoint(2000.0, 0.2, 0.05, 0.01);
  s->SetEmission(emission);
  s->SetTranslucency(true);
  ref->Update();
  std::string error;
  vtkMCVolumeMapper* mapper = nullptr;
  auto gpu = RenderOnGPU(ref, 1, 0, error, &mapper);
  ASSERT_TRUE(gpu) << error;
  // The sigma(s) and epsilon(s) tables (4096 entries of 1 and 3 floats) are reported.
  EXPECT_EQ(mapper->GetStatistics()->GetGPUMemory("transfer functions"), 4.0 * 4096 * 4);
  mapper->Delete();
  ExpectLayersAgree(gpu, ref->GetOutput(), 1e-2, 0.04);
  double sum[2] = { 0.0, 0.0 }, refSum[2] = { 0.0, 0.0 };
  for (vtkIdType p = 0; p < gpu->GetNumberOfPoints(); ++p)
  {
    sum[0] += Layer(gpu, "translucency")->GetComponent(p, 0);
    sum[1] += Layer(gpu, "emission")->GetComponent(p, 0);
    refSum[0] += Layer(ref->GetOutput(), "translucency")->GetComponent(p, 0);
    refSum[1] += Layer(ref->GetOutput(), "emission")->GetComponent(p, 0);
  }
  std::cout << "translucency " << sum[0] << " (reference " << refSum[0] << "), emission " << sum[1]
            << " (reference " << refSum[1] << ")\n";
  EXPECT_GT(sum[0], 1.0) << "light shows through";
  EXPECT_GT(sum[1], 1.0) << "the skull glows";
}

// Layered subsurface scattering: the closed-form planes of the reference's test on the GPU (each
// estimate exact, so the layers must equal their closed forms), and the head phantom with a
// translucent skull below the translucent skin, every layer within the noise of the reference's
// (independent seeds).
TEST(GPUMapper, LayeredSubsurfaceAgainstTheReference)
{
  {
    std::string error;
    auto gpu = RenderOnGPU(LayeredPlanes(), 2, 1, error);
    ASSERT_TRUE(gpu) << error;
    for (vtkIdType p = 0; p < gpu->GetNumberOfPoints(); ++p)
    {
      EXPECT_NEAR(Layer(gpu, "sss")->GetComponent(p, 0), kLayeredPlanesSSS, 1e-5);
      EXPECT_NEAR(Layer(gpu, "sss.1")->GetComponent(p, 0), kLayeredPlanesSSS1, 1e-5);
    }
  }
  auto volume = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  auto ref = Renderer(volume, Camera({ 22.0, -62.0, 18.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0), 40);
  ref->GetScene()->AddIsosurface(Surface(500.0, 0.85, 0.08, 0.7, 12.0, 3.0));
  ref->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.25, 0.5, 48.0, 3.0));
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetSubsurfacePrimarySamples(4);
  s->SetSubsurfaceSecondarySamples(2);
  s->SetIterations(3);
  s->SetSeed(1);
  ref->Update();
  ASSERT_TRUE(Layer(ref->GetOutput(), "sss.1"));
  std::string error;
  auto gpu = RenderOnGPU(ref, 3, 2, error);
  ASSERT_TRUE(gpu) << error;
  ExpectLayersAgree(gpu, ref->GetOutput(), 2e-3, 0.03);
}

// Outside the box the volume is empty: AO rays end where they leave it. A sphere larger than its
// box (isovalue -1500: radius 0.63 of the box) is cut by every face, and the camera sees the
// caps at the faces, where half the hemisphere leaves the box at once: open on both renderers,
// not occluded by the border's clamped extension (the GPU's AO was 2 % dark on headsq's cut top).
TEST(GPUMapper, AmbientOcclusionEndsAtTheBox)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 33);
  auto ref = Renderer(sphere, Camera({ 40.0, -70.0, 30.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0), 32);
  ref->GetScene()->AddIsosurface(Surface(-1500.0));
  ref->GetScene()->GetSettings()->SetAmbientOcclusionRays(16);
  ref->Update();
  std::string error;
  auto gpu = RenderOnGPU(ref, 1, 2, error);
  ASSERT_TRUE(gpu) << error;
  double sum[2] = { 0.0, 0.0 };
  long caps = 0;
  for (vtkIdType p = 0; p < gpu->GetNumberOfPoints(); ++p)
  {
    const double* x = Layer(ref->GetOutput(), "hit.position")->GetTuple3(p);
    if (Layer(gpu, "hit.surface")->GetTuple1(p) == 0.0 &&
      std::max({ std::abs(x[0]), std::abs(x[1]), std::abs(x[2]) }) > 15.999)
    {
      sum[0] += Layer(gpu, "ao")->GetTuple1(p);
      sum[1] += Layer(ref->GetOutput(), "ao")->GetTuple1(p);
      ++caps;
    }
  }
  ASSERT_GT(caps, 300);
  std::cout << "mean AO on " << caps << " cap pixels: GPU " << sum[0] / caps << ", reference "
            << sum[1] / caps << "\n";
  EXPECT_NEAR(sum[0] / sum[1], 1.0, 0.01);
  ExpectLayersAgree(gpu, ref->GetOutput(), 2e-3, 0.03);
}

// A layer's relative bias, (sum GPU - sum reference) / sum reference over the pixels where both
// hit the same surface (and `include` holds, where given), and its standard error from the two
// renders' variances (as scripts/gpu-bias.py measures it on every scan).
std::pair<double, double> RelativeBias(vtkImageData* gpu, vtkImageData* ref, const char* layer,
  const std::function<bool(vtkIdType)>& include = {})
{
  double sum[2] = { 0.0, 0.0 };
  double variance = 0.0;
  const std::string var = std::string(layer) + ".var";
  for (vtkIdType p = 0; p < ref->GetNumberOfPoints(); ++p)
  {
    const double k = Layer(ref, "hit.surface")->GetTuple1(p);
    if (k < 0.0 || Layer(gpu, "hit.surface")->GetTuple1(p) != k || (include && !include(p)))
    {
      continue;
    }
    sum[0] += Layer(gpu, layer)->GetTuple1(p);
    sum[1] += Layer(ref, layer)->GetTuple1(p);
    variance += Layer(gpu, var.c_str())->GetTuple1(p) + Layer(ref, var.c_str())->GetTuple1(p);
  }
  return { (sum[0] - sum[1]) / sum[1], std::sqrt(variance) / sum[1] };
}

// The pixels where the reference sees the floor of the thin-plate scene below.
std::function<bool(vtkIdType)> FloorPixels(vtkImageData* ref)
{
  return [ref](vtkIdType p) { return Layer(ref, "hit.position")->GetComponent(p, 2) < -10.0; };
}

// The GPU's render of the reference's scene with exact crossings and with the paper's march (the
// same iterations and seed); Stepped is null where either failed, with `error` saying why.
struct CrossingsRenders
{
  vtkSmartPointer<vtkImageData> Exact, Stepped;
};
CrossingsRenders RenderBothCrossings(
  vtkMCVolumeReferenceRenderer* ref, int iterations, int seed, std::string& error)
{
  CrossingsRenders r;
  r.Exact = RenderOnGPU(
    ref, iterations, seed, error, nullptr, [](vtkMCVolumeMapper* m) { m->ExactCrossingsOn(); });
  if (r.Exact)
  {
    r.Stepped = RenderOnGPU(ref, iterations, seed, error);
  }
  return r;
}

// A layer's bias under both settings, each as (relative bias, standard error): exact crossings
// within the noise of the reference's exact roots, the paper's march above it.
void ExpectExactCrossingsCloseTheBias(const std::string& what,
  const std::pair<double, double>& exact, const std::pair<double, double>& stepped)
{
  std::cout << what << " bias: exact crossings " << 100 * exact.first << " % (s.e. "
            << 100 * exact.second << " %), the paper's march " << 100 * stepped.first << " % (s.e. "
            << 100 * stepped.second << " %)\n";
  EXPECT_LT(std::abs(exact.first), 3.5 * exact.second) << what;
  EXPECT_GT(stepped.first, 4.0 * stepped.second) << what;
}

// A plate thinner than a step: a plane of voxels at 501 in a field at 490 with the isovalue 500
// is inside for 1/11 voxel on each side of it, 0.18 voxel in all, and the half-voxel march steps
// over it on most rays. The plate covers half the box (x < 0) above a floor (z <= -12), so the
// camera sees the plate, and the floor beside it, whose AO rays pass the plate. With exact
// crossings the GPU finds every crossing the reference's exact roots find: the same hits to
// 1e-3 voxel, and the floor's AO within its noise; the paper's march misses the plate on most
// pixels and leaves the floor too open (the test can fail: it checks that too). The plate's own
// AO agrees within its noise too: its gradient is weak (11 a voxel), so the rays that leave
// within a degree of its tangent plane start on the side the cell's cubic gives, not the one
// two float samples' rounding gives (mcvStartMask: it was 0.22 % too dark, t -4.4).
TEST(GPUMapper, ExactCrossingsFindAPlateThinnerThanAStep)
{
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(33, 33, 33);
  volume->SetOrigin(-16.0, -16.0, -16.0);
  vtkNew<vtkFloatArray> values;
  values->SetName("scalars");
  values->SetNumberOfTuples(33 * 33 * 33);
  for (int k = 0; k < 33; ++k)
  {
    for (int j = 0; j < 33; ++j)
    {
      for (int i = 0; i < 33; ++i)
      {
        const float v = k <= 4 ? 600.0f : (k == 20 && i < 16 ? 501.0f : 490.0f);
        values->SetValue((static_cast<vtkIdType>(k) * 33 + j) * 33 + i, v);
      }
    }
  }
  volume->GetPointData()->SetScalars(values);
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(volume);
  auto ref = Renderer(producer, Camera({ 18.0, -46.0, 52.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 36.0), 48);
  ref->GetScene()->AddIsosurface(Surface(500.0));
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetAmbientOcclusionRays(32);
  s->SetAmbientOcclusionSteps(48);
  s->SetAmbientOcclusionStepSize(0.5);
  s->SetIterations(16);
  ref->Update();
  vtkImageData* exactRoots = ref->GetOutput();
  std::string error;
  const CrossingsRenders gpu = RenderBothCrossings(ref, 16, 5, error);
  ASSERT_TRUE(gpu.Stepped) << error;
  vtkImageData* exact = gpu.Exact;
  vtkImageData* stepped = gpu.Stepped;
  // Pixels where the reference sees the plate (its crossing lies 1/11 voxel above z = 4).
  int plate = 0;
  int missedExact = 0;
  int missedStepped = 0;
  for (vtkIdType p = 0; p < exactRoots->GetNumberOfPoints(); ++p)
  {
    const double z = Layer(exactRoots, "hit.position")->GetComponent(p, 2);
    if (Layer(exactRoots, "hit.surface")->GetTuple1(p) != 0.0 || std::abs(z - 4.0) > 0.1)
    {
      continue;
    }
    ++plate;
    missedExact += std::abs(Layer(exact, "hit.position")->GetComponent(p, 2) - z) > 1e-3;
    missedStepped += std::abs(Layer(stepped, "hit.position")->GetComponent(p, 2) - z) > 1e-3;
  }
  std::cout << "plate pixels " << plate << ": missed by exact crossings " << missedExact
            << ", by the paper's march " << missedStepped << "\n";
  ASSERT_GT(plate, 300);
  EXPECT_EQ(missedExact, 0);
  EXPECT_GT(missedStepped, plate / 3);
  auto e = CompareHits(exact, exactRoots, 1.0);
  EXPECT_LT(e->GetPositionErrorQuantile(0.99), 1e-3);
  ExpectExactCrossingsCloseTheBias("floor AO",
    RelativeBias(exact, exactRoots, "ao", FloorPixels(exactRoots)),
    RelativeBias(stepped, exactRoots, "ao", FloorPixels(exactRoots)));
  const auto plateAO = RelativeBias(exact, exactRoots, "ao",
    [&](vtkIdType p)
    { return std::abs(Layer(exactRoots, "hit.position")->GetComponent(p, 2) - 4.0) < 0.1; });
  std::cout << "plate AO bias: exact crossings " << 100 * plateAO.first << " % (s.e. "
            << 100 * plateAO.second << " %)\n";
  EXPECT_LT(std::abs(plateAO.first), 3.5 * plateAO.second);
}

// The noisy 4 mm MRI of ../shared/data at default AO settings (the preview preset): its noise
// blobs are thinner than a step, so the paper's march leaves AO about 1.9 % too open, beyond its
// noise here, and exact crossings bring it within the noise of the reference's exact test.
TEST(GPUMapper, ExactCrossingsAgreeOnANoisyScan)
{
  vtkNew<vtkMCVolumeScanReader> reader;
  if (!ReadSharedScan(reader, "HeadMRVolume.mhd"))
  {
    GTEST_SKIP() << "real data missing: " << reader->GetErrorMessage();
  }
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(reader->GetOutput());
  auto ref = Renderer(producer, ScanCamera(reader->GetOutput(), 1.0), 64);
  ref->GetScene()->AddIsosurface(Surface(42.0));
  ref->GetScene()->AddIsosurface(Surface(95.0));
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  s->SetDiffuseSamples(0);
  s->SetSpecularSamples(0);
  s->SetSubsurfacePrimarySamples(0);
  s->SetIterations(8);
  s->SetSeed(4);
  ref->Update();
  std::string error;
  const CrossingsRenders gpu = RenderBothCrossings(ref, 8, 9, error);
  ASSERT_TRUE(gpu.Stepped) << error;
  ExpectExactCrossingsCloseTheBias("MRI AO", RelativeBias(gpu.Exact, ref->GetOutput(), "ao"),
    RelativeBias(gpu.Stepped, ref->GetOutput(), "ao"));
}

// Largest difference of a deterministic layer between two renders, and how many values differ.
std::pair<double, vtkIdType> LayerDifference(vtkImageData* a, vtkImageData* b, const char* name)
{
  vtkDataArray* x = Layer(a, name);
  vtkDataArray* y = Layer(b, name);
  double worst = 0.0;
  vtkIdType differing = 0;
  for (vtkIdType i = 0; i < x->GetNumberOfValues(); ++i)
  {
    const double d = std::abs(x->GetVariantValue(i).ToDouble() - y->GetVariantValue(i).ToDouble());
    worst = std::max(worst, d);
    differing += d != 0.0;
  }
  return { worst, differing };
}

// Empty-space skipping jumps only over samples that could not see a change, and integer texels
// hold 16-bit data exactly: on CThead (uint16) the first-hit layers with skipping on, off, and
// from a float copy of the scan must be the same hits, with the paper's march and with exact
// crossings (whose slope bounds decide which steps the cell test sees: without skipping it sees
// every step, so the same hits show that the bounds lose none). They are compared to 1e-5 voxel
// (1e-4 with exact crossings, below), not bit for bit, because the three are different shader
// variants the driver may schedule differently.
TEST(GPUMapper, SkippingAndNativeTexelsChangeNoHit)
{
  vtkNew<vtkMCVolumeScanReader> reader;
  if (!ReadSharedScan(reader, "CThead.mhd"))
  {
    GTEST_SKIP() << "real data missing: " << reader->GetErrorMessage();
  }
  ASSERT_EQ(reader->GetOutput()->GetScalarType(), VTK_UNSIGNED_SHORT);
  vtkNew<vtkImageData> asFloat;
  asFloat->DeepCopy(reader->GetOutput());
  vtkNew<vtkFloatArray> floats;
  floats->DeepCopy(reader->GetOutput()->GetPointData()->GetScalars());
  floats->SetName("scalars");
  asFloat->GetPointData()->SetScalars(floats);
  // With exact crossings too, whose secant finishes brackets that the variants may shorten
  // differently (a cell test that finds the change before the step's end): there the hits agree
  // to the float rounding of their coordinates (up to 256 here), not to 1e-5.
  for (bool exactCrossings : { false, true })
  {
    vtkNew<vtkTrivialProducer> producer;
    producer->SetOutput(reader->GetOutput());
    auto ref = Renderer(producer, ScanCamera(reader->GetOutput(), -1.0), 96);
    ref->GetScene()->AddIsosurface(Surface(700.0, 0.8, 0.1));
    ref->GetScene()->AddIsosurface(Surface(1700.0, 0.9, 0.3));
    auto render = [&](bool skipping)
    {
      std::string error;
      auto image = RenderOnGPU(ref, 1, 0, error, nullptr,
        [&](vtkMCVolumeMapper* m)
        {
          m->SetEmptySpaceSkipping(skipping);
          m->SetExactCrossings(exactCrossings);
        });
      EXPECT_TRUE(image) << error;
      return image;
    };
    auto skipping = render(true);
    auto marching = render(false);
    vtkNew<vtkTrivialProducer> floatProducer;
    floatProducer->SetOutput(asFloat);
    ref->SetInputConnection(floatProducer->GetOutputPort());
    auto fromFloat = render(true);
    ASSERT_TRUE(skipping && marching && fromFloat);
    int hits = 0;
    for (vtkIdType p = 0; p < skipping->GetNumberOfPoints(); ++p)
    {
      hits += Layer(skipping, "hit.surface")->GetTuple1(p) >= 0;
    }
    ASSERT_GT(hits, 2000);
    for (auto* other : { marching.GetPointer(), fromFloat.GetPointer() })
    {
      EXPECT_EQ(LayerDifference(skipping, other, "hit.surface").second, 0);
      for (const char* name : { "hit.position", "hit.normal" })
      {
        const auto d = LayerDifference(skipping, other, name);
        std::cout << (exactCrossings ? "exact crossings, " : "")
                  << (other == marching ? "skipping on/off" : "uint16/float texels") << ", " << name
                  << ": max difference " << d.first << ", " << d.second << " values differ\n";
        EXPECT_LT(d.first, exactCrossings ? 1e-4 : 1e-5) << name;
      }
    }
  }
}

// The filtered march (the texture unit's trilinear filter for the steps, exact weights for the
// bisection and the gradient) against the exact march, on the phantoms and CThead (skin 700, bone
// 1700): the crossings may differ only where the field grazes an isovalue within the filter's
// rounding at a lattice point, so the depth difference stays within the bisection's bound
// (0.5 / 2^7 = 0.0039 voxel) at the 99th percentile; and the filtered march reads fewer texels
// (the counting variant's totals: a filtered fetch is one fetch, an exact sample eight).
TEST(GPUMapper, FilteredMarchKeepsTheExactCrossings)
{
  vtkNew<vtkMCVolumeScanReader> reader;
  const bool haveScan = ReadSharedScan(reader, "CThead.mhd");
  std::vector<vtkSmartPointer<vtkMCVolumeReferenceRenderer>> scenes;
  for (int phantom : { vtkMCVolumePhantomSource::SPHERE, vtkMCVolumePhantomSource::SKIN_AND_BONE })
  {
    auto ref = Renderer(
      Phantom(phantom, 41), Camera({ 25.0, -70.0, 20.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 35.0), 96);
    ref->GetScene()->AddIsosurface(Surface(500.0));
    if (phantom == vtkMCVolumePhantomSource::SKIN_AND_BONE)
    {
      ref->GetScene()->AddIsosurface(Surface(1500.0));
    }
    scenes.push_back(ref);
  }
  vtkNew<vtkTrivialProducer> producer;
  if (haveScan)
  {
    producer->SetOutput(reader->GetOutput());
    auto ref = Renderer(producer, ScanCamera(reader->GetOutput(), -1.0), 128);
    ref->GetScene()->AddIsosurface(Surface(700.0, 0.8, 0.1));
    ref->GetScene()->AddIsosurface(Surface(1700.0, 0.9, 0.3));
    scenes.push_back(ref);
  }
  for (auto& ref : scenes)
  {
    std::string error;
    double fetches[2][2];
    vtkSmartPointer<vtkImageData> hits[2];
    for (int filtered = 0; filtered < 2; ++filtered)
    {
      vtkMCVolumeMapper* mapper = nullptr;
      hits[filtered] = RenderOnGPU(ref, 1, 0, error, &mapper,
        [filtered](vtkMCVolumeMapper* m)
        {
          m->SetFilteredMarching(filtered != 0);
          m->FetchCountingOn();
        });
      ASSERT_TRUE(hits[filtered]) << error;
      const char* pass = "first-hit";
      fetches[filtered][0] = mapper->GetStatistics()->GetPassFetches(pass, "texel");
      fetches[filtered][1] = mapper->GetStatistics()->GetPassFetches(pass, "filtered");
    }
    auto e = CompareHits(hits[1], hits[0], 1.0);
    ref->Update();
    auto exact = CompareHits(hits[1], ref->GetOutput(), 1.0);
    std::cout << (ref == scenes.back() && haveScan ? "CThead" : "phantom")
              << ": filtered against exact march: depth difference p99 "
              << e->GetPositionErrorQuantile(0.99) << " max " << e->GetPositionErrorQuantile(1.0)
              << " voxel, " << e->GetNumberOfMismatchedPixels() << " of "
              << e->GetNumberOfComparedPixels() << " pixels hit another surface; against the exact "
              << "roots p99 " << exact->GetPositionErrorQuantile(0.99) << " voxel; texel fetches "
              << fetches[0][0] << " (exact march) against " << fetches[1][0] << " + "
              << fetches[1][1] << " filtered\n";
    ASSERT_GT(e->GetNumberOfComparedPixels(), 1000);
    EXPECT_LE(e->GetPositionErrorQuantile(0.99), 0.0039);
    EXPECT_LE(e->GetNumberOfMismatchedPixels(), e->GetNumberOfComparedPixels() / 1000);
    EXPECT_EQ(fetches[0][1], 0.0);
    EXPECT_GT(fetches[1][1], 0.0);
    EXPECT_LT(fetches[1][0] + fetches[1][1], 0.5 * fetches[0][0]);
  }
  if (!haveScan)
  {
    GTEST_SKIP() << "CThead missing (phantoms checked): " << reader->GetErrorMessage();
  }
}

// The counting variant counts the fetches the compiled shader makes, and only those: in a field
// that crosses no isovalue where the camera looks (one corner voxel lifts the data's range above
// it), seen in parallel projection straight along z so that every ray
// crosses the whole box (32 voxels), the first hit without skipping reads one sample per step of
// 0.5 voxel (64 or 65 lattice points past the entry), a filtered fetch or eight texel ones, and
// one exact sample where the ray enters; nothing for the optical depth it ignores (a sample the
// compiler drops, which was once counted too).
TEST(GPUMapper, FetchCountsAreTheMarchsSamples)
{
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(33, 33, 33);
  volume->AllocateScalars(VTK_FLOAT, 1);
  std::fill_n(static_cast<float*>(volume->GetScalarPointer()), 33 * 33 * 33, 100.0f);
  static_cast<float*>(volume->GetScalarPointer())[0] = 1000.0f;
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(volume);
  auto ref = Renderer(
    producer, Camera({ 16.0, 16.0, 80.0 }, { 16.0, 16.0, 16.0 }, { 0, 1, 0 }, 30.0, 8.0), 24);
  ref->GetScene()->AddIsosurface(Surface(500.0));
  ASSERT_EQ(ref->GetScene()->GetSettings()->GetStepFactor(), 0.5);
  const double pixels = 24.0 * 24.0;
  for (bool filtered : { true, false })
  {
    std::string error;
    vtkMCVolumeMapper* mapper = nullptr;
    auto hits = RenderOnGPU(ref, 1, 0, error, &mapper,
      [filtered](vtkMCVolumeMapper* m)
      {
        m->SetFilteredMarching(filtered);
        m->EmptySpaceSkippingOff();
        m->FetchCountingOn();
      });
    ASSERT_TRUE(hits) << error;
    vtkMCVolumeRenderStatistics* stats = mapper->GetStatistics();
    const double texel = stats->GetPassFetches("first-hit", "texel") / pixels;
    const double samples = stats->GetPassFetches("first-hit", "filtered") / pixels;
    std::cout << (filtered ? "filtered" : "exact") << " march: per pixel " << texel << " texel and "
              << samples << " filtered fetches, "
              << stats->GetPassFetches("first-hit", "map") / pixels << " map fetches\n";
    EXPECT_EQ(stats->GetHitPixelCount(), 0);
    EXPECT_EQ(stats->GetPassFetches("first-hit", "map"), 0.0);
    // The steps' samples and one exact sample where the ray enters.
    const double steps = filtered ? samples : texel / 8.0 - 1.0;
    EXPECT_GE(steps, 64.0);
    EXPECT_LE(steps, 65.0);
    EXPECT_EQ(filtered ? texel : samples, filtered ? 8.0 : 0.0);
  }
}

// The benchmark's variant draws pixel 0's random numbers in every pixel: on a flat plane seen in
// parallel projection (the same normal and view everywhere) under a map with a bright window, each
// pixel's diffuse estimate is then the same number; without it the estimates scatter with the
// noise.
TEST(GPUMapper, SamePixelSamplesRepeatOnePixelsNumbers)
{
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(33, 33, 33);
  volume->AllocateScalars(VTK_FLOAT, 1);
  auto* scalars = static_cast<float*>(volume->GetScalarPointer());
  for (int z = 0; z < 33; ++z)
  {
    std::fill_n(scalars + z * 33 * 33, 33 * 33, 100.0f * static_cast<float>(32 - z));
  }
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(volume);
  auto ref = Renderer(
    producer, Camera({ 16.0, 16.0, 80.0 }, { 16.0, 16.0, 16.0 }, { 0, 1, 0 }, 30.0, 8.0), 24);
  ref->GetScene()->AddIsosurface(Surface(1600.0));
  ref->GetScene()->GetSettings()->SetDiffuseSamples(4);
  auto map = UniformMap(32, 16, 0.3f);
  for (int y = 9; y < 13; ++y)
  {
    for (int x = 4; x < 10; ++x)
    {
      SetTexel(map, x, y, 20.0f);
    }
  }
  ASSERT_TRUE(ref->GetScene()->GetEnvironment()->SetEquirectangularMap(map));
  for (bool same : { true, false })
  {
    std::string error;
    auto layers = RenderOnGPU(
      ref, 1, 3, error, nullptr, [same](vtkMCVolumeMapper* m) { m->SetSamePixelSamples(same); });
    ASSERT_TRUE(layers) << error;
    double low = VTK_DOUBLE_MAX;
    double high = -VTK_DOUBLE_MAX;
    vtkIdType hits = 0;
    for (vtkIdType p = 0; p < layers->GetNumberOfPoints(); ++p)
    {
      if (Layer(layers, "hit.surface")->GetTuple1(p) == 0.0)
      {
        const double diffuse = Layer(layers, "beauty.diffuse")->GetComponent(p, 0);
        low = std::min(low, diffuse);
        high = std::max(high, diffuse);
        ++hits;
      }
    }
    std::cout << (same ? "the same" : "each pixel's own") << " samples: beauty.diffuse in [" << low
              << ", " << high << "] over " << hits << " pixels\n";
    ASSERT_EQ(hits, layers->GetNumberOfPoints());
    ASSERT_GT(low, 0.0);
    if (same)
    {
      EXPECT_LE(high - low, 1e-5 * high);
    }
    else
    {
      EXPECT_GT(high - low, 0.05 * high);
    }
  }
}

// Signed 8- and 16-bit scans (CT in Hounsfield units is signed short) are stored as codes shifted
// by the type's minimum, which give every value back exactly: the skin-and-bone phantom in
// integers, shifted into the signed range (a corner voxel at the type's minimum, which must not
// upset the texture), renders the same hits as its float copy with the exact march (the filtered
// one rounds codes and floats differently, within its bound).
TEST(GPUMapper, SignedTexelsKeepTheirValues)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  vtkImageData* source = vtkImageData::SafeDownCast(phantom->GetOutputDataObject(0));
  struct Kind
  {
    vtkSmartPointer<vtkDataArray> Values;
    double Scale, Offset, Minimum;
  };
  const Kind kinds[] = { { vtkSmartPointer<vtkShortArray>::New(), 1.0, -1000.0, -32768.0 },
    { vtkSmartPointer<vtkSignedCharArray>::New(), 20.0, -50.0, -128.0 } };
  for (const Kind& kind : kinds)
  {
    vtkDataArray* in = source->GetPointData()->GetScalars();
    kind.Values->SetNumberOfTuples(in->GetNumberOfTuples());
    vtkNew<vtkFloatArray> floats;
    floats->SetNumberOfTuples(in->GetNumberOfTuples());
    for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
    {
      const double v =
        i == 0 ? kind.Minimum : std::round(in->GetTuple1(i) / kind.Scale) + kind.Offset;
      kind.Values->SetTuple1(i, v);
      floats->SetTuple1(i, v);
    }
    vtkSmartPointer<vtkImageData> images[2];
    vtkSmartPointer<vtkImageData> hits[2];
    for (int asFloat = 0; asFloat < 2; ++asFloat)
    {
      images[asFloat] = vtkSmartPointer<vtkImageData>::New();
      images[asFloat]->CopyStructure(source);
      images[asFloat]->GetPointData()->SetScalars(asFloat ? floats.GetPointer() : kind.Values);
      vtkNew<vtkTrivialProducer> producer;
      producer->SetOutput(images[asFloat]);
      auto ref =
        Renderer(producer, Camera({ 22.0, -62.0, 18.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0), 64);
      ref->GetScene()->AddIsosurface(Surface(500.0 / kind.Scale + kind.Offset));
      ref->GetScene()->AddIsosurface(Surface(1500.0 / kind.Scale + kind.Offset));
      std::string error;
      hits[asFloat] = RenderOnGPU(
        ref, 1, 0, error, nullptr, [](vtkMCVolumeMapper* m) { m->FilteredMarchingOff(); });
      ASSERT_TRUE(hits[asFloat]) << error;
    }
    int hit = 0;
    for (vtkIdType p = 0; p < hits[0]->GetNumberOfPoints(); ++p)
    {
      hit += Layer(hits[0], "hit.surface")->GetTuple1(p) >= 0;
    }
    ASSERT_GT(hit, 500) << kind.Values->GetClassName();
    EXPECT_EQ(LayerDifference(hits[0], hits[1], "hit.surface").second, 0);
    // Integer data and isovalues make exact ties (s == c at a sample), where the two shader
    // variants' rounding of the same arithmetic may decide differently: a pixel in a few hundred
    // may move, by one bisection bracket (0.5 / 2^6 voxel) at most.
    const auto d = LayerDifference(hits[0], hits[1], "hit.position");
    std::cout << kind.Values->GetClassName() << ": " << d.second << " position values of "
              << 3 * hit << " differ, by at most " << d.first << " voxel\n";
    EXPECT_LE(d.first, 0.5 / 64.0 + 1e-5) << kind.Values->GetClassName();
    EXPECT_LE(d.second, 3 * hit / 200) << kind.Values->GetClassName();
  }
}

// RenderLayers(..., 0) follows the settings' stopping rules as the reference does: a target error
// stops it once the composite's estimate (read back from the GPU) reaches the target.
TEST(GPUMapper, RenderLayersStopsAtTheTargetError)
{
  auto ref = ProgressiveScene(32);
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  std::string error;
  vtkMCVolumeMapper* mapper = nullptr;
  auto once = RenderOnGPU(ref, 8, 0, error, &mapper);
  ASSERT_TRUE(once) << error;
  const double first = mapper->GetStatistics()->GetEstimatedRMSError("composite");
  mapper->Delete();
  ASSERT_GT(first, 0.0);
  s->SetTargetError(first / 2.0);
  s->SetIterations(200);
  auto layers = RenderOnGPU(ref, 0, 0, error, &mapper);
  ASSERT_TRUE(layers) << error;
  EXPECT_EQ(mapper->GetStatistics()->GetStopReason(), "target error");
  const double reached = mapper->GetStatistics()->GetEstimatedRMSError("composite");
  EXPECT_LE(reached, first / 2.0);
  EXPECT_GT(reached, 0.75 * first / 2.0);
  EXPECT_GE(mapper->GetStatistics()->GetIterations(), 20);
  EXPECT_LE(mapper->GetStatistics()->GetIterations(), 48);
  mapper->Delete();
}

// A driver that rejects a pass's program fails the render with an error that names the pass,
// instead of a success whose layers that pass never drew. Run as OpenGL.GPUMapper.RejectedProgram
// under Mesa with the storage-buffer extension switched off, which only the fetch-counting variant
// requires: its first pass is refused, and the plain variant still renders on that context.
TEST(GPUMapper, AProgramTheDriverRejectsFailsTheRender)
{
  const char* extensions = std::getenv("MESA_EXTENSION_OVERRIDE");
  if (!extensions ||
    std::string(extensions).find("-GL_ARB_shader_storage_buffer_object") == std::string::npos)
  {
    GTEST_SKIP() << "runs as OpenGL.GPUMapper.RejectedProgram, on a context without storage "
                    "buffers";
  }
  auto ref = ProgressiveScene(32);
  ErrorMessages errors;
  std::string error;
  EXPECT_FALSE(RenderOnGPU(ref, 1, 0, error, nullptr,
    [&errors](vtkMCVolumeMapper* m)
    {
      errors.Watch(m);
      m->FetchCountingOn();
    }));
  EXPECT_NE(
    errors.Text.find("could not compile the program of the first-hit pass"), std::string::npos)
    << errors.Text;
  auto layers = RenderOnGPU(ref, 1, 0, error);
  ASSERT_TRUE(layers) << error;
  EXPECT_EQ(FirstNonFinite(layers), "");
  vtkDataArray* ao = Layer(layers, "ao");
  ASSERT_NE(ao, nullptr);
  EXPECT_GT(ao->GetRange(0)[1], 0.0) << "the plain variant drew no AO";
}

// A volume longer than any GPU's 3D texture (16384 texels on current hardware): a VTK error that
// names the limit, no crash, and a failed render.
TEST(GPUMapper, VolumeBeyondTheTextureLimitIsRefused)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(16385, 2, 2);
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(image->GetScalarPointer());
  for (vtkIdType i = 0; i < 16385 * 4; ++i)
  {
    values[i] = static_cast<float>(i % 7);
  }
  vtkRenderWindow* window = SharedWindow(16, 16);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputData(image);
  mapper->GetScene()->AddIsosurface(Surface(3.0));
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  ErrorMessages errors;
  errors.Watch(mapper);
  EXPECT_FALSE(mapper->RenderLayers(renderer, volume, 1));
  EXPECT_NE(errors.Text.find("3D texture size"), std::string::npos) << errors.Text;
  // The mapper recovers once the input fits.
  image->SetDimensions(64, 2, 2);
  image->AllocateScalars(VTK_FLOAT, 1);
  std::fill_n(static_cast<float*>(image->GetScalarPointer()), 256, 1.0f);
  static_cast<float*>(image->GetScalarPointer())[0] = 5.0f;
  EXPECT_TRUE(mapper->RenderLayers(renderer, volume, 1));
}

// The texture memory of each resource is in the statistics, and a render the context cannot
// hold is refused before anything is allocated, with each resource's size in the message (here
// under the settings' memory limit, as on drivers that keep textures in system memory). The
// skipping map holds a byte per brick for each of its slabs (the outside and two surfaces), the
// slope bounds 16 bytes per brick, and exact crossings' apron bounds 16 more, built only for them.
TEST(GPUMapper, GPUMemoryIsReportedAndWhatDoesNotFitRefused)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 33);
  phantom->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(phantom->GetOutputDataObject(0));
  vtkRenderWindow* window = SharedWindow(48, 40);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer->GetActiveCamera()->SetPosition(20, -60, 15);
  window->Render();
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputData(image);
  mapper->GetScene()->AddIsosurface(Surface(500.0));
  mapper->GetScene()->AddIsosurface(Surface(1500.0));
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  ASSERT_TRUE(mapper->RenderLayers(renderer, volume, 1));
  vtkMCVolumeRenderStatistics* stats = mapper->GetStatistics();
  int dims[3];
  image->GetDimensions(dims);
  const double bytes = image->GetScalarSize() * double(dims[0]) * dims[1] * dims[2];
  EXPECT_EQ(stats->GetGPUMemory("volume"), bytes);
  const double bricks = std::pow(std::ceil(32.0 / mcv::kSkipBrickCells), 3);
  // One RGBA16F lookup per brick and inside state (3), and the apron's RGBA32F bounds under exact
  // crossings.
  EXPECT_EQ(stats->GetGPUMemory("skipping"), 8.0 * bricks * 3);
  EXPECT_GE(stats->GetGPUMemory("targets"), 16.0 * 48 * 40 * 5); // first hit and composite
  EXPECT_NE(stats->GetGPUMemoryJSON().find("\"targets\""), std::string::npos);
  ErrorMessages errors;
  errors.Watch(mapper);
  mapper->GetScene()->GetSettings()->SetMemoryLimit(64 * 1024);
  EXPECT_FALSE(mapper->RenderLayers(renderer, volume, 1));
  EXPECT_NE(errors.Text.find("render targets"), std::string::npos) << errors.Text;
  EXPECT_NE(errors.Text.find("memory limit"), std::string::npos) << errors.Text;
  mapper->GetScene()->GetSettings()->SetMemoryLimit(0);
  EXPECT_TRUE(mapper->RenderLayers(renderer, volume, 1));
  mapper->ExactCrossingsOn();
  ASSERT_TRUE(mapper->RenderLayers(renderer, volume, 1));
  EXPECT_EQ(stats->GetGPUMemory("skipping"), bricks * (8.0 * 3 + 16.0));
  mapper->ExactCrossingsOff();
  ASSERT_TRUE(mapper->RenderLayers(renderer, volume, 1));
  EXPECT_EQ(stats->GetGPUMemory("skipping"), 8.0 * bricks * 3);
}

// The vtkVolume's user matrix moves the volume for the GPU as the volume matrix does for the
// reference: the same hits where both see the moved phantom, and not the unmoved one's.
TEST(GPUMapper, UserMatrixMovesTheVolume)
{
  auto volume = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 41);
  // Volume matrix: a rotation of 90 degrees about x and a translation of 10 along x.
  auto user = QuarterTurnAboutX(10.0);
  auto camera = Camera({ 35.0, -70.0, -30.0 }, { 10.0, 0.0, 0.0 }, { 0, 0, 1 }, 35.0);
  auto ref = Renderer(volume, camera, 48);
  ref->GetScene()->AddIsosurface(Surface(500.0));
  ref->SetVolumeMatrix(user);
  ref->Update();
  std::string error;
  auto moved = RenderOnGPU(ref, 1, 0, error);
  ASSERT_TRUE(moved) << error;
  auto e = CompareHits(moved, ref->GetOutput(), 1.0);
  auto hits = [](vtkImageData* layers)
  {
    int n = 0;
    vtkDataArray* s = layers->GetPointData()->GetArray("hit.surface");
    for (vtkIdType p = 0; p < s->GetNumberOfTuples(); ++p)
    {
      n += s->GetTuple1(p) >= 0;
    }
    return n;
  };
  std::cout << "hits: gpu " << hits(moved) << " reference " << hits(ref->GetOutput()) << "\n";
  std::cout << "user matrix: " << e->GetNumberOfComparedPixels() << " hits, p99 position error "
            << e->GetPositionErrorQuantile(0.99) << " voxel, " << e->GetNumberOfMismatchedPixels()
            << " mismatched\n";
  EXPECT_GT(e->GetNumberOfComparedPixels(), 500);
  EXPECT_LT(e->GetPositionErrorQuantile(0.99), 0.01);
  EXPECT_LE(e->GetNumberOfMismatchedPixels(), e->GetNumberOfComparedPixels() / 100);
  ref->SetVolumeMatrix(nullptr);
  ref->Update();
  auto unmoved = CompareHits(moved, ref->GetOutput(), 1.0);
  EXPECT_GT(unmoved->GetPositionErrorQuantile(0.5), 1.0) << "the matrix was ignored";
}

// VTK's conventions: one vtkVolume whose vtkVolumeProperty holds an isovalue, a colour transfer
// function and a scalar opacity renders the same surface with vtkGPUVolumeRayCastMapper in
// isosurface mode and with ours, swapping only the mapper: hit.depth agrees with VTK's depth
// image where both hit, and albedo is the colour function's kd at the isovalue plus ks.
TEST(GPUMapper, SwappedInForVTKsIsosurfaceMapperRendersThePropertysSurface)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 64);
  phantom->Update();
  const int size = 64;
  vtkRenderWindow* window = SharedWindow(size, size);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  auto camera = Camera({ 40.0, -110.0, 30.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0);
  renderer->SetActiveCamera(camera);
  vtkNew<vtkColorTransferFunction> colour;
  colour->AddRGBPoint(0.0, 0.2, 0.2, 0.2);
  colour->AddRGBPoint(500.0, 0.9, 0.6, 0.5);
  colour->AddRGBPoint(2000.0, 1.0, 1.0, 0.9);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(400.0, 1.0);
  opacity->AddPoint(2000.0, 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(colour);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(2.0);
  property->SetSpecular(0.3);
  property->SetSpecularPower(20.0);
  property->ShadeOn();
  property->SetInterpolationTypeToLinear();
  property->GetIsoSurfaceValues()->SetValue(0, 500.0);
  vtkNew<vtkVolume> volume;
  volume->SetProperty(property);
  renderer->AddVolume(volume);

  // VTK's mapper, its depth image of the first crossing.
  vtkNew<vtkGPUVolumeRayCastMapper> vtkMapper;
  vtkMapper->SetInputConnection(phantom->GetOutputPort());
  vtkMapper->SetBlendModeToIsoSurface();
  vtkMapper->AutoAdjustSampleDistancesOff();
  vtkMapper->SetSampleDistance(0.1);
  vtkMapper->RenderToImageOn();
  vtkMapper->SetDepthImageScalarTypeToFloat();
  volume->SetMapper(vtkMapper);
  renderer->ResetCameraClippingRange();
  window->Render();
  vtkNew<vtkImageData> depthImage;
  vtkMapper->GetDepthImage(depthImage);
  ASSERT_EQ(depthImage->GetNumberOfPoints(), size * size);
  // Window depth back to camera-space depth, through the renderer's own inverse projection.
  std::vector<double> vtkDepth(size * size, -1.0);
  double direction[3];
  camera->GetDirectionOfProjection(direction);
  const double* eye = camera->GetPosition();
  for (int y = 0; y < size; ++y)
  {
    for (int x = 0; x < size; ++x)
    {
      const double d = depthImage->GetScalarComponentAsDouble(x, y, 0, 0);
      if (d >= 1.0)
      {
        continue;
      }
      renderer->SetDisplayPoint(x + 0.5, y + 0.5, d);
      renderer->DisplayToWorld();
      const double* w = renderer->GetWorldPoint();
      const double p[3] = { w[0] / w[3] - eye[0], w[1] / w[3] - eye[1], w[2] / w[3] - eye[2] };
      vtkDepth[y * size + x] = vtkMath::Dot(p, direction);
    }
  }

  // Ours, in the same vtkVolume, with no isosurface of its own.
  vtkNew<vtkMCVolumeMapper> ours;
  ours->SetInputConnection(phantom->GetOutputPort());
  ours->GetScene()->GetSettings()->SetDiffuseSamples(1);
  ours->GetScene()->GetSettings()->SetSpecularSamples(1);
  ours->GetScene()->GetSettings()->SetAmbientOcclusionRays(1);
  ours->GetScene()->GetSettings()->SetSubsurfacePrimarySamples(1);
  volume->SetMapper(ours);
  ASSERT_TRUE(ours->RenderLayers(renderer, volume, 1));
  vtkImageData* layers = ours->GetLayers();
  vtkDataArray* depth = layers->GetPointData()->GetArray("hit.depth");
  vtkDataArray* surface = layers->GetPointData()->GetArray("hit.surface");
  vtkDataArray* albedo = layers->GetPointData()->GetArray("albedo");
  ASSERT_TRUE(depth && surface && albedo);
  std::vector<double> differences;
  int onlyOne = 0, albedoOff = 0;
  double signedSum = 0.0;
  for (vtkIdType p = 0; p < size * size; ++p)
  {
    const bool ourHit = surface->GetTuple1(p) >= 0, theirHit = vtkDepth[p] >= 0.0;
    if (ourHit != theirHit)
    {
      ++onlyOne;
      continue;
    }
    if (!ourHit)
    {
      continue;
    }
    differences.push_back(std::abs(depth->GetTuple1(p) - vtkDepth[p]));
    signedSum += depth->GetTuple1(p) - vtkDepth[p];
    const double* a = albedo->GetTuple3(p);
    albedoOff += std::abs(a[0] - (0.9 + 0.3)) > 1e-3 || std::abs(a[2] - (0.5 + 0.3)) > 1e-3;
  }
  ASSERT_GT(differences.size(), 1000U);
  std::sort(differences.begin(), differences.end());
  const double median = differences[differences.size() / 2];
  const double p90 = differences[differences.size() * 9 / 10];
  std::cout << "mapper swap: " << differences.size() << " pixels hit by both, " << onlyOne
            << " by one; |depth difference| median " << median << " p90 " << p90
            << " voxel, mean (ours - VTK's) " << signedSum / static_cast<double>(differences.size())
            << "\n";
  // Ours meets the exact roots within 0.004 voxel (FirstHitAgainstExactRoots). VTK's depth image
  // lies behind: the first sample past the crossing (half its step, 0.05 voxel, on average; 0.2
  // at a step of 0.4) plus about 0.25 voxel more, measured (-0.30 mean at step 0.1, -0.45 at
  // 0.4). So the surfaces agree when VTK's depth is at most 0.4 voxel behind ours, and never in
  // front of it.
  const double meanSigned = signedSum / static_cast<double>(differences.size());
  EXPECT_LT(median, 0.4);
  EXPECT_LT(p90, 0.5);
  EXPECT_LT(meanSigned, 0.0) << "VTK's first sample past the surface cannot lie in front of it";
  EXPECT_GT(meanSigned, -0.4);
  EXPECT_LT(onlyOne, static_cast<int>(differences.size() / 50)) << "silhouettes only";
  EXPECT_EQ(albedoOff, 0) << "kd from the colour function at 500, ks from the property";
  // The property's opacity makes the surface opaque here: no SSS in the plan.
  EXPECT_NE(ours->GetStatistics()->GetPlanDescription().find("sss: left out"), std::string::npos)
    << ours->GetStatistics()->GetPlanDescription();
  // A change of the property is a change of the scene: the next render reads the new colour.
  colour->AddRGBPoint(500.0, 0.2, 0.9, 0.2);
  ASSERT_TRUE(ours->RenderLayers(renderer, volume, 1));
  albedo = ours->GetLayers()->GetPointData()->GetArray("albedo");
  surface = ours->GetLayers()->GetPointData()->GetArray("hit.surface");
  for (vtkIdType p = 0; p < size * size; ++p)
  {
    if (surface->GetTuple1(p) >= 0)
    {
      EXPECT_NEAR(albedo->GetTuple3(p)[1], 0.9 + 0.3, 1e-3) << "pixel " << p;
      break;
    }
  }
}

TEST(GPUMapper, ProgressiveInARenderWindowAndRestartsOnChange)
{
  auto volume = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 32);
  vtkRenderWindow* window = SharedWindow(40, 40);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0, 0, 0);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(20, -60, 15);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputConnection(volume->GetOutputPort());
  mapper->GetScene()->AddIsosurface(Surface(500.0, 0.8, 0.1, 0.5));
  mapper->GetScene()->GetSettings()->SetDiffuseSamples(2);
  mapper->GetScene()->GetSettings()->SetSpecularSamples(2);
  mapper->GetScene()->GetSettings()->SetAmbientOcclusionRays(2);
  mapper->GetScene()->GetSettings()->SetSubsurfacePrimarySamples(1);
  // The sky replaces the renderer's black background (by default it stays: TestVTKScene).
  mapper->GetScene()->GetSettings()->ShowBackgroundOn();
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  renderer->AddVolume(actor);
  for (int i = 0; i < 3; ++i)
  {
    window->Render();
  }
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 3) << "each Render() adds one iteration";
  // The window shows the running composite: the sky behind, the phantom in the middle.
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, 39, 39, 0, pixels);
  int lit = 0;
  for (vtkIdType i = 0; i < pixels->GetNumberOfValues(); ++i)
  {
    lit += pixels->GetValue(i) > 10;
  }
  EXPECT_GT(lit, 40 * 40 * 3 / 2);
  // A change of camera or material restarts the accumulation.
  camera->Azimuth(10);
  window->Render();
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 1);
  window->Render();
  mapper->GetScene()->GetIsosurface(0)->SetDiffuse(0.5, 0.5, 0.5);
  window->Render();
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 1);

  // Bad input: a clear error, no crash, and the mapper recovers.
  vtkNew<vtkMCVolumeMapper> bad;
  vtkNew<vtkVolume> badActor;
  badActor->SetMapper(bad);
  bad->GlobalWarningDisplayOff();
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "no isosurface";
  bad->GetScene()->AddIsosurface(Surface(500.0));
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "no input";
  bad->SetInputConnection(volume->GetOutputPort());
  bad->GetScene()->GetIsosurface(0)->SetValue(5000.0);
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "isovalue outside the data";
  bad->GetScene()->GetIsosurface(0)->SetValue(500.0);
  bad->GetScene()->SetEnvironment(nullptr);
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "no environment";
  bad->GetScene()->SetEnvironment(vtkNew<vtkMCVolumeEnvironment>());
  vtkNew<vtkImageData> unsupported;
  unsupported->SetDimensions(4, 4, 4);
  unsupported->AllocateScalars(VTK_UNSIGNED_LONG_LONG, 1);
  bad->SetInputData(unsupported);
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "unsupported scalar type";
  vtkNew<vtkImageData> vectors;
  vectors->SetDimensions(4, 4, 4);
  vectors->AllocateScalars(VTK_FLOAT, 3);
  bad->SetInputData(vectors);
  EXPECT_FALSE(bad->RenderLayers(renderer, badActor, 1)) << "three components";
  bad->SetInputConnection(volume->GetOutputPort());
  EXPECT_TRUE(bad->RenderLayers(renderer, badActor, 1));
  EXPECT_EQ(glGetError(), static_cast<unsigned>(GL_NO_ERROR)) << "a GL error left behind";
  bad->GlobalWarningDisplayOn();
}
