// Numerical stability on stiff and extreme cases (issue 4), one test per case, each rendering
// with both renderers: no NaN or Inf in any layer of either, and the GPU within its stated
// tolerance of the reference (vtkMCVolumeLayerComparison: z and bias tests for Monte-Carlo layers,
// the march's resolution for hits), or the documented behaviour where the two must differ.
// Every case prints "FIGURE <case>: ..." lines; Documentation/Stability.md tabulates them.
// Needs an OpenGL 3.2 context (xvfb-run); exits 125 without a display.
#include "mcvTestMaps.h"
#include "mcvGPUTestMain.h"
#include "mcvGPUTestScene.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkTrivialProducer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

using namespace mcvtest;

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

// A volume of any scalar type from a field of world coordinates, centred on the origin.
vtkSmartPointer<vtkTrivialProducer> Field(std::array<int, 3> dims, std::array<double, 3> spacing,
  int type, const std::function<double(double, double, double)>& f)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims.data());
  image->SetSpacing(spacing.data());
  image->SetOrigin(-0.5 * (dims[0] - 1) * spacing[0], -0.5 * (dims[1] - 1) * spacing[1],
    -0.5 * (dims[2] - 1) * spacing[2]);
  image->AllocateScalars(type, 1);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  vtkIdType i = 0;
  for (int z = 0; z < dims[2]; ++z)
  {
    for (int y = 0; y < dims[1]; ++y)
    {
      for (int x = 0; x < dims[0]; ++x, ++i)
      {
        double p[3];
        image->GetPoint(i, p);
        scalars->SetComponent(i, 0, f(p[0], p[1], p[2]));
      }
    }
  }
  auto producer = vtkSmartPointer<vtkTrivialProducer>::New();
  producer->SetOutput(image);
  return producer;
}

struct Pair
{
  vtkSmartPointer<vtkImageData> Reference, GPU;
  vtkSmartPointer<vtkMCVolumeReferenceRenderer> Renderer;
};

// Renders the reference's scene with both renderers (GPU seed gpuSeed: independent unless equal
// to the reference's) and checks that no layer of either holds a NaN or an Inf.
Pair RenderBoth(vtkSmartPointer<vtkMCVolumeReferenceRenderer> ref, int iterations, unsigned gpuSeed)
{
  Pair pair;
  pair.Renderer = ref;
  ref->GetScene()->GetSettings()->SetIterations(iterations);
  ref->Update();
  pair.Reference = vtkSmartPointer<vtkImageData>::New();
  pair.Reference->DeepCopy(ref->GetOutput());
  std::string error;
  pair.GPU = RenderOnGPU(ref, iterations, gpuSeed, error);
  EXPECT_TRUE(pair.GPU) << error;
  EXPECT_EQ(FirstNonFinite(pair.Reference), "") << "reference";
  if (pair.GPU)
  {
    EXPECT_EQ(FirstNonFinite(pair.GPU), "") << "GPU";
  }
  return pair;
}

// The GPU's layers against the reference's: Monte-Carlo layers by their noise, deterministic
// layers by `tolerance` (relative to max(1, |value|)) with up to `mismatch` of them beyond it.
bool WithinTolerance(const Pair& pair, double tolerance, double mismatch,
  std::string* report = nullptr, double outliers = 0.01)
{
  if (!pair.GPU)
  {
    return false;
  }
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(pair.GPU);
  compare->SetBaselineData(pair.Reference);
  compare->SetAbsoluteTolerance(tolerance);
  compare->SetMismatchFraction(mismatch);
  compare->SetOutlierFraction(outliers);
  const bool same = compare->Compare();
  if (report)
  {
    *report = compare->GetReport();
  }
  if (!same)
  {
    std::cout << compare->GetReport();
  }
  return same;
}

double MeanOverHits(vtkImageData* image, const char* layer, int component = -1)
{
  vtkDataArray* surface = Layer(image, "hit.surface");
  vtkDataArray* values = Layer(image, layer);
  double sum = 0.0;
  long n = 0;
  for (vtkIdType p = 0; values && p < values->GetNumberOfTuples(); ++p)
  {
    if (surface->GetTuple1(p) < 0)
    {
      continue;
    }
    const int c0 = component < 0 ? 0 : component;
    const int c1 = component < 0 ? values->GetNumberOfComponents() : component + 1;
    for (int c = c0; c < c1; ++c)
    {
      sum += values->GetComponent(p, c) / (c1 - c0);
    }
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

long HitCount(vtkImageData* image)
{
  long n = 0;
  vtkDataArray* surface = Layer(image, "hit.surface");
  for (vtkIdType p = 0; p < surface->GetNumberOfTuples(); ++p)
  {
    n += surface->GetTuple1(p) >= 0;
  }
  return n;
}

// Largest hit-position distance (in `voxel` units) where both hit the same surface, and the
// number of pixels where they hit different surfaces (or one misses).
std::pair<double, long> HitDifference(vtkImageData* a, vtkImageData* b, double voxel)
{
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(a);
  compare->SetBaselineData(b);
  compare->SetVoxelSize(voxel);
  EXPECT_TRUE(compare->CompareHits());
  return { compare->GetPositionErrorQuantile(1.0),
    static_cast<long>(compare->GetNumberOfMismatchedPixels()) };
}

// The relative RMS difference of a layer between the GPU's and the reference's renders, over the
// pixels both hit (or every pixel).
double RelativeRMSDifference(const Pair& pair, const char* layer, bool hitsOnly)
{
  vtkDataArray* a = Layer(pair.Reference, layer);
  vtkDataArray* b = Layer(pair.GPU, layer);
  double num = 0.0, den = 0.0;
  for (vtkIdType p = 0; p < a->GetNumberOfTuples(); ++p)
  {
    if (hitsOnly &&
      (Layer(pair.Reference, "hit.surface")->GetTuple1(p) < 0 ||
        Layer(pair.GPU, "hit.surface")->GetTuple1(p) < 0))
    {
      continue;
    }
    for (int c = 0; c < 3; ++c)
    {
      num += std::pow(a->GetComponent(p, c) - b->GetComponent(p, c), 2);
      den += std::pow(a->GetComponent(p, c), 2);
    }
  }
  EXPECT_GT(den, 0.0) << layer;
  return std::sqrt(num / den);
}

// The GPU's error in `layer` against the reference's at march steps of 1, 1/2, 1/4 and 1/8 voxel
// (printed as FIGURE lines of case `name`), and the observed order of its convergence.
double StepStudy(vtkMCVolumeReferenceRenderer* ref, const char* name, const char* layer,
  bool hitsOnly, std::vector<double>& errors)
{
  const std::vector<double> steps = { 1.0, 0.5, 0.25, 0.125 };
  for (double step : steps)
  {
    ref->GetScene()->GetSettings()->SetStepFactor(step);
    Pair pair = RenderBoth(ref, 1, ref->GetScene()->GetSettings()->GetSeed());
    if (!pair.GPU)
    {
      return 0.0;
    }
    errors.push_back(RelativeRMSDifference(pair, layer, hitsOnly));
    std::cout << "FIGURE " << name << ": step " << step << " voxel: relative RMS difference of "
              << layer << " " << errors.back() << "\n";
  }
  const double order = std::log(errors[0] / errors[3]) / std::log(steps[0] / steps[3]);
  std::cout << "FIGURE " << name << ": observed order " << order << "\n";
  return order;
}

vtkSmartPointer<vtkCamera> SideCamera(double distance = 80.0)
{
  return Camera({ 0.35 * distance, -distance, 0.25 * distance }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0);
}

// The step studies' scene: a transmissive sphere whose sigma(s) is an opacity ramp above its
// surface, with 16 bisections so that the hit error is negligible.
vtkSmartPointer<vtkMCVolumeReferenceRenderer> StepStudyScene()
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  auto ref = Renderer(sphere, SideCamera(), 24);
  ref->GetScene()->AddIsosurface(Surface(200.0, 0.8, 0.0, 1.0, 8.0, 4.0));
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(200.0, 0.0);
  opacity->AddPoint(1000.0, 0.3);
  s->SetScalarOpacity(opacity);
  s->SetAttenuationUnitDistance(4.0);
  s->SetBisectionSteps(16);
  return ref;
}
} // namespace

// The specular layer of a sphere with exponent s and lobe threshold T: finite, and the GPU's
// within its noise of the reference's.
void CheckSpecular(double s, double T, unsigned seed)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  auto ref = Renderer(sphere, SideCamera(), 24);
  ref->GetScene()->AddIsosurface(Surface(500.0, 0.2, 0.8, 0.0, s));
  ref->GetScene()->GetSettings()->SetSpecularSamples(8);
  ref->GetScene()->GetSettings()->SetLobeThreshold(T);
  Pair pair = RenderBoth(ref, 2, seed);
  // A cone narrower than the two renderers' normals agree (T = 1 - 1e-6 at s = 32: 0.014 degrees
  // against their 0.03) is sampled by the Phong sampler with weight ks exactly: the layer is then
  // the sky in the mirror direction of each one's normal, a deterministic layer, whose
  // differences are bounded as the deterministic layers' are (3 % of the pixels).
  const double coneDegrees = std::acos(std::pow(T, 1.0 / s)) * 180.0 / M_PI;
  EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03, nullptr, coneDegrees < 0.03 ? 0.03 : 0.01))
    << "s = " << s << ", T = " << T;
  std::cout << "FIGURE Specular: s = " << s << ", T = " << T << ": mean specular ref "
            << MeanOverHits(pair.Reference, "beauty.specular") << ", GPU "
            << MeanOverHits(pair.GPU, "beauty.specular") << "\n";
}

// s in {0, 1e-6, 1, 1e3, 1e6, inf}: from the hemisphere (s = 0) to the mirror (s = inf, a delta
// lobe, deterministic on both sides).
TEST(Stability, SpecularExponents)
{
  for (double s : { 0.0, 1e-6, 1.0, 1e3, 1e6, kInf })
  {
    CheckSpecular(s, 0.1, 11);
  }
}

// T in {1e-9, 0.1, 1 - 1e-6}: the lobe cone from nearly the hemisphere to nearly the mirror
// direction; gamma_max without cancellation keeps the weight finite at both ends.
TEST(Stability, LobeThresholds)
{
  for (double T : { 1e-9, 0.1, 1.0 - 1e-6 })
  {
    CheckSpecular(32.0, T, 12);
  }
}

// Stiff attenuation: tau = 1e-300 per unit distance (sigma = 691 per voxel, an optical depth of
// 345 per half-voxel march step), constant and as a transfer function: transmitted light is
// exactly 0 in both, never NaN (exp of a huge negative number, not 0 * inf).
TEST(Stability, StiffAttenuation)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  for (int mode : { vtkMCVolumeRenderSettings::ATTENUATION_CONSTANT,
         vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION })
  {
    auto ref = Renderer(sphere, SideCamera(), 24);
    ref->GetScene()->AddIsosurface(Surface(300.0, 0.6, 0.0, 1.0, 8.0, 4.0));
    vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
    s->SetSubsurfacePrimarySamples(4);
    s->SetSubsurfaceSecondarySamples(2);
    s->SetAttenuationMode(mode);
    s->SetTransmittance(1e-300);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(300.0, 1.0);
    opacity->AddPoint(1000.0, 1.0);
    s->SetScalarOpacity(opacity);
    s->SetAttenuationUnitDistance(1e-3);
    Pair pair = RenderBoth(ref, 1, 13);
    const double ref_sss = MeanOverHits(pair.Reference, "sss"),
                 gpu_sss = MeanOverHits(pair.GPU, "sss");
    std::cout << "FIGURE StiffAttenuation: "
              << (mode ? "transfer function (sigma 1.6e4 per voxel)" : "tau 1e-300")
              << ": mean sss ref " << ref_sss << ", GPU " << gpu_sss << "\n";
    EXPECT_LT(ref_sss, 1e-12);
    EXPECT_LT(gpu_sss, 1e-12);
  }
}

// The GPU integrates a tabulated sigma(s) by the midpoint rule of its march; the reference
// exactly. With the same seed both draw the same directions, so the difference of their SSS
// layers is the integration error (bisections at 16 make the hit error negligible). Measured at
// four step sizes; the order is the slope of log error against log step.
TEST(Stability, TransmittanceStepStudy)
{
  auto ref = StepStudyScene();
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetSubsurfacePrimarySamples(4);
  s->SetSubsurfaceSecondarySamples(2);
  s->SetSeed(5);
  ref->GetScene()->GetEnvironment()->SetConstantColor(1.0, 1.0, 1.0);
  std::vector<double> errors;
  const double order = StepStudy(ref, "TransmittanceStepStudy", "sss", true, errors);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_GT(order, 0.8) << "the GPU's transmittance error must shrink with the step";
  EXPECT_LT(errors[3], errors[0]);
}

// A spherical shell 0.35 voxel thick: the reference's exact roots find it wherever the trilinear
// field reaches the isovalue; a march with a half-voxel step skips some crossings (documented:
// features thinner than the step may be missed), a tenth of a voxel finds almost all. The GPU
// never reports a hit the reference does not have.
TEST(Stability, ThinShells)
{
  const double R = 12.0, w = 0.35;
  auto shell = Field({ 32, 32, 32 }, { 1, 1, 1 }, VTK_FLOAT,
    [&](double x, double y, double z)
    { return std::max(0.0, 1.0 - std::abs(std::sqrt(x * x + y * y + z * z) - R) / w); });
  double missed[2] = { 0, 0 };
  int k = 0;
  for (double step : { 0.5, 0.1 })
  {
    auto ref = Renderer(shell, SideCamera(60.0), 32);
    ref->GetScene()->AddIsosurface(Surface(0.5));
    ref->GetScene()->GetSettings()->SetStepFactor(step);
    Pair pair = RenderBoth(ref, 1, 0);
    ASSERT_TRUE(pair.GPU);
    long refHits = 0, gpuMisses = 0, falseHits = 0;
    for (vtkIdType p = 0; p < pair.Reference->GetNumberOfPoints(); ++p)
    {
      const bool r = Layer(pair.Reference, "hit.surface")->GetTuple1(p) >= 0;
      const bool g = Layer(pair.GPU, "hit.surface")->GetTuple1(p) >= 0;
      refHits += r;
      gpuMisses += r && !g;
      falseHits += g && !r;
    }
    missed[k++] = static_cast<double>(gpuMisses) / std::max(1L, refHits);
    std::cout << "FIGURE ThinShells: step " << step << " voxel: reference " << refHits
              << " hits, GPU misses " << gpuMisses << " (" << 100.0 * missed[k - 1]
              << " %), false hits " << falseHits << "\n";
    EXPECT_GT(refHits, 150);
    EXPECT_EQ(falseHits, 0);
  }
  EXPECT_LE(missed[1], missed[0]);
  EXPECT_LT(missed[1], 0.02);
}

// Plateaus: an isovalue equal to a flat region's value (a box of exactly 100 in 0; the surface is
// where the ramp reaches the plateau) and a hit with |grad s| = 0 (a uniform volume seen through
// its box: every pixel hits the cap with a zero gradient, which both flag with gradient 0 and
// normal = view).
TEST(Stability, Plateaus)
{
  auto box = Field({ 24, 24, 24 }, { 1, 1, 1 }, VTK_FLOAT,
    [](double x, double y, double z) {
      return std::max({ std::abs(x), std::abs(y), std::abs(z) }) <= 6.5 ? 100.0 : 0.0;
    });
  auto ref = Renderer(box, SideCamera(60.0), 24);
  ref->GetScene()->AddIsosurface(Surface(100.0, 0.7));
  ref->GetScene()->GetSettings()->SetDiffuseSamples(4);
  Pair plateau = RenderBoth(ref, 1, 14);
  const auto hit = HitDifference(plateau.Reference, plateau.GPU, 1.0);
  std::cout << "FIGURE Plateaus: isovalue on a plateau: " << HitCount(plateau.Reference)
            << " hits, max position difference " << hit.first << " voxel, " << hit.second
            << " mismatched\n";
  EXPECT_GT(HitCount(plateau.Reference), 100);
  EXPECT_LT(hit.first, 0.01);
  EXPECT_TRUE(WithinTolerance(plateau, 2e-3, 0.03));

  auto uniform = Phantom(vtkMCVolumePhantomSource::UNIFORM, 8);
  auto flat = Renderer(uniform, SideCamera(30.0), 24);
  flat->GetScene()->AddIsosurface(Surface(1.0, 0.7));
  flat->GetScene()->GetSettings()->SetDiffuseSamples(4);
  Pair zero = RenderBoth(flat, 1, 15);
  ASSERT_TRUE(zero.GPU);
  long flagged[2] = { 0, 0 };
  for (vtkIdType p = 0; p < zero.Reference->GetNumberOfPoints(); ++p)
  {
    flagged[0] += Layer(zero.Reference, "hit.surface")->GetTuple1(p) >= 0 &&
      Layer(zero.Reference, "hit.gradient")->GetTuple1(p) == 0.0;
    flagged[1] += Layer(zero.GPU, "hit.surface")->GetTuple1(p) >= 0 &&
      Layer(zero.GPU, "hit.gradient")->GetTuple1(p) == 0.0;
  }
  std::cout << "FIGURE Plateaus: |grad s| = 0 at the hit: " << HitCount(zero.Reference)
            << " hits, flagged ref " << flagged[0] << ", GPU " << flagged[1] << "\n";
  EXPECT_EQ(flagged[0], HitCount(zero.Reference));
  EXPECT_EQ(flagged[1], HitCount(zero.GPU));
  EXPECT_TRUE(WithinTolerance(zero, 2e-3, 0.03));
}

// Grazing views: from inside the volume 0.02 voxel above a plane, a 0.3-degree field of view
// centred 0.076 degrees below the horizon, so rays meet the plane at 0.04 to 0.23 degrees,
// 5 to 30 voxels away. Both march in t, so the hit error stays the bisection bound along the ray.
TEST(Stability, GrazingView)
{
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 32);
  auto camera = Camera({ 0.0, -15.0, 0.02 }, { 0.0, 0.0, 0.0 }, { 0, 0, 1 }, 0.3);
  auto ref = Renderer(plane, camera, 32);
  ref->GetScene()->AddIsosurface(Surface(0.0, 0.7, 0.3, 0.0, 16.0));
  ref->GetScene()->GetSettings()->SetDiffuseSamples(4);
  ref->GetScene()->GetSettings()->SetSpecularSamples(4);
  Pair pair = RenderBoth(ref, 1, 16);
  const auto hit = HitDifference(pair.Reference, pair.GPU, 1.0);
  double farthest = 0.0;
  for (vtkIdType p = 0; p < pair.Reference->GetNumberOfPoints(); ++p)
  {
    if (Layer(pair.Reference, "hit.surface")->GetTuple1(p) >= 0)
    {
      farthest = std::max(farthest, Layer(pair.Reference, "hit.depth")->GetTuple1(p));
    }
  }
  std::cout << "FIGURE GrazingView: " << HitCount(pair.Reference) << " hits up to " << farthest
            << " voxels away, max position difference " << hit.first << " voxel, " << hit.second
            << " mismatched pixels\n";
  EXPECT_GT(HitCount(pair.Reference), 100);
  EXPECT_GT(farthest, 20.0);
  EXPECT_LT(hit.first, 0.01);
  EXPECT_LE(hit.second, 32);
  EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03));
}

// Total internal reflection: seen from inside a sphere of index 1.5, rays beyond the critical
// angle (41.8 degrees) reflect; with index 1 nothing refracts or reflects. The reference counts
// the reflections; the GPU's SSS layer stays within the reference's noise in both.
TEST(Stability, TotalInternalReflection)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  for (double ior : { 1.5, 1.0 })
  {
    // Near the wall, looking along it, so that most rays meet the surface obliquely.
    auto camera = Camera({ 0.0, 8.0, 0.0 }, { 10.0, 8.0, 0.0 }, { 0, 0, 1 }, 90.0);
    auto ref = Renderer(sphere, camera, 24);
    auto surface = Surface(300.0, 0.6, 0.1, 0.8, 16.0, 8.0);
    surface->SetIndexOfRefraction(ior);
    ref->GetScene()->AddIsosurface(surface);
    ref->GetScene()->GetSettings()->SetSubsurfacePrimarySamples(4);
    ref->GetScene()->GetSettings()->SetSubsurfaceSecondarySamples(2);
    Pair pair = RenderBoth(ref, 2, 17);
    const long reflections = pair.Renderer->GetStatistics()->GetTotalInternalReflectionCount();
    std::cout << "FIGURE TotalInternalReflection: ior " << ior << ": " << HitCount(pair.Reference)
              << " hits from inside, " << reflections << " total internal reflections\n";
    EXPECT_EQ(HitCount(pair.Reference), 24 * 24);
    if (ior > 1.0)
    {
      EXPECT_GT(reflections, 0);
    }
    else
    {
      EXPECT_EQ(reflections, 0);
    }
    EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03)) << "ior " << ior;
  }
}

// Emission (section 7) from a transparent to a stiff medium: rays through 32 units of a uniform
// emitter epsilon with sigma = 0 (exactly epsilon d, no 0/0), 1e-12, 0.05 and 690 per unit
// (epsilon / sigma: the transmittance underflows after the first step) on both renderers, against
// the closed form epsilon / sigma (1 - e^(-sigma d)).
TEST(Stability, EmissionFromTransparentToStiff)
{
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  for (double sigma : { 0.0, 1e-12, 0.05, 690.0 })
  {
    auto ref = Renderer(plane, Camera({ -40, 0, 5 }, { 0, 0, 5 }, { 0, 0, 1 }, 30.0, 10.0), 8);
    ref->GetScene()->AddIsosurface(Surface(15.0));
    vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
    vtkNew<vtkColorTransferFunction> emission;
    emission->AddRGBPoint(-16.0, 2.0, 1.0, 0.5);
    s->SetEmission(emission);
    s->SetTransmittance(std::exp(-sigma));
    Pair pair = RenderBoth(ref, 1, 0);
    ASSERT_TRUE(pair.GPU);
    const double trueSigma = -std::log(s->GetTransmittance());
    const double expected =
      trueSigma > 0.0 ? -2.0 * std::expm1(-32.0 * trueSigma) / trueSigma : 64.0;
    const double r = Layer(pair.Reference, "emission")->GetComponent(0, 0);
    const double g = Layer(pair.GPU, "emission")->GetComponent(0, 0);
    std::cout << "FIGURE EmissionFromTransparentToStiff: sigma " << trueSigma
              << " per unit: closed form " << expected << ", reference " << r << ", GPU " << g
              << "\n";
    EXPECT_NEAR(r, expected, 1e-6 * expected) << "sigma " << sigma;
    EXPECT_NEAR(g, expected, 1e-4 * expected) << "sigma " << sigma;
  }
}

// The GPU integrates emission by the midpoint rule of its step (each step in closed form for its
// midpoint's sigma and epsilon); the reference per cell on the exact cubic. A glowing core in a
// sphere of tabulated sigma(s): the relative RMS difference of the emission layers at four steps,
// and the observed order.
TEST(Stability, EmissionStepStudy)
{
  auto ref = StepStudyScene();
  vtkNew<vtkColorTransferFunction> emission;
  emission->AddRGBPoint(400.0, 0.0, 0.0, 0.0);
  emission->AddRGBPoint(1000.0, 0.5, 0.2, 0.1);
  ref->GetScene()->GetSettings()->SetEmission(emission);
  std::vector<double> errors;
  const double order = StepStudy(ref, "EmissionStepStudy", "emission", false, errors);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_GT(order, 1.5) << "the midpoint rule is second order";
  EXPECT_LT(errors[1], 5e-3) << "at the default step";
}

// Twenty layered crossings: a field sin(2 pi x / 3.2 + 0.3) along x enters the box inside its
// surface s = 0 (the first hit is the cap at the box) and crosses it 20 times on the way across;
// with kt 0.9 and weight (opacity) 0.1 and no attenuation the translucency is kt ((1 - w) kt)^20
// of the light, on both renderers.
TEST(Stability, TwentyLayeredCrossings)
{
  const double period = 3.2;
  auto layers = Field({ 33, 9, 9 }, { 1, 1, 1 }, VTK_FLOAT,
    [&](double x, double, double)
    { return std::sin(2.0 * vtkMath::Pi() * (x + 16.0) / period + 0.3); });
  auto ref = Renderer(layers, Camera({ -40, 0, 0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0, 2.0), 4);
  ref->GetScene()->AddIsosurface(Surface(0.0, 0.5, 0.0, 0.9));
  ref->GetScene()->GetIsosurface(0)->SetOpacity(0.1);
  ref->GetScene()->GetEnvironment()->SetConstantColor(1.0, 1.0, 1.0);
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetTransmittance(1.0);
  s->SetTranslucency(true);
  Pair pair = RenderBoth(ref, 1, 0);
  ASSERT_TRUE(pair.GPU);
  // Crossings: where 2 pi (x + 16) / 3.2 + 0.3 passes a multiple of pi for x in (-16, 16).
  const int crossings =
    static_cast<int>(std::floor((2.0 * vtkMath::Pi() * 32.0 / period + 0.3) / vtkMath::Pi())) -
    static_cast<int>(std::floor(0.3 / vtkMath::Pi()));
  ASSERT_EQ(crossings, 20);
  const double expected = 0.9 * std::pow(0.9 * 0.9, crossings);
  for (vtkIdType p = 0; p < pair.Reference->GetNumberOfPoints(); ++p)
  {
    const double r = Layer(pair.Reference, "translucency")->GetComponent(p, 0);
    const double g = Layer(pair.GPU, "translucency")->GetComponent(p, 0);
    if (p == 0)
    {
      std::cout << "FIGURE TwentyLayeredCrossings: expected " << expected << ", reference " << r
                << ", GPU " << g << "\n";
    }
    EXPECT_NEAR(r, expected, 1e-5 * expected) << "pixel " << p;
    EXPECT_NEAR(g, expected, 1e-4 * expected) << "pixel " << p;
  }
}

// Translucency at total internal reflection: from inside the dense side of a refracting plane
// (eta 1.5), rays meet it beyond the critical angle and turn back into the medium; both
// renderers follow the turned path (no NaN) to the same light and emission.
TEST(Stability, TranslucencyAtTotalInternalReflection)
{
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  auto ref = Renderer(plane, Camera({ 0.0, -10.0, -5.0 }, { 0, 10, 0 }, { 0, 0, 1 }, 40.0), 16);
  auto surface = Surface(0.5, 0.5, 0.0, 0.6);
  surface->SetIndexOfRefraction(1.5);
  ref->GetScene()->AddIsosurface(surface);
  vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
  s->SetTranslucency(true);
  vtkNew<vtkColorTransferFunction> emission;
  emission->AddRGBPoint(-16.0, 0.1, 0.1, 0.1);
  s->SetEmission(emission);
  Pair pair = RenderBoth(ref, 1, 0);
  std::string report;
  EXPECT_TRUE(WithinTolerance(pair, 1e-3, 0.01, &report)) << report;
  std::cout << "FIGURE TranslucencyAtTotalInternalReflection: mean translucency reference "
            << MeanOverHits(pair.Reference, "translucency") << ", GPU "
            << MeanOverHits(pair.GPU, "translucency") << "\n";
}

// Data magnitudes: the sphere's field times 1e-30 and 1e30 (float), mapped onto the full uint16
// range, and onto negative int16 values: the same hits as the unscaled field, normals included
// (the gradient is scaled by its largest component before it is normalised).
TEST(Stability, DataMagnitudes)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  vtkMCVolumePhantomSource* source = phantom;
  auto field = [source](double x, double y, double z) { return source->Evaluate(x, y, z); };
  auto baseline = Renderer(phantom, SideCamera(), 24);
  baseline->GetScene()->AddIsosurface(Surface(500.0, 0.7));
  baseline->Update();
  struct Case
  {
    const char* Name;
    int Type;
    double Scale, Shift;
  };
  // Sphere values run from about -2500 (corners) to 1000 (centre).
  for (const Case& c :
    { Case{ "float x 1e-30", VTK_FLOAT, 1e-30, 0.0 }, Case{ "float x 1e30", VTK_FLOAT, 1e30, 0.0 },
      Case{ "uint16, full range", VTK_UNSIGNED_SHORT, 65535.0 / 3600.0, 2600.0 * 65535.0 / 3600.0 },
      Case{ "int16, negative", VTK_SHORT, 8.0, -32000.0 } })
  {
    auto volume = Field({ 32, 32, 32 }, { 1, 1, 1 }, c.Type,
      [&](double x, double y, double z)
      {
        const double v = field(x, y, z) * c.Scale + c.Shift;
        return c.Type == VTK_FLOAT ? v
                                   : std::round(std::clamp(v, c.Type == VTK_SHORT ? -32768.0 : 0.0,
                                       c.Type == VTK_SHORT ? 32767.0 : 65535.0));
      });
    vtkDataArray* scalars =
      vtkImageData::SafeDownCast(volume->GetOutputDataObject(0))->GetPointData()->GetScalars();
    double range[2];
    scalars->GetRange(range);
    auto ref = Renderer(volume, SideCamera(), 24);
    ref->GetScene()->AddIsosurface(Surface(500.0 * c.Scale + c.Shift, 0.7));
    ref->GetScene()->GetSettings()->SetDiffuseSamples(4);
    Pair pair = RenderBoth(ref, 1, 18);
    ASSERT_TRUE(pair.GPU);
    const auto toBaseline = HitDifference(pair.Reference, baseline->GetOutput(), 1.0);
    const auto gpu = HitDifference(pair.Reference, pair.GPU, 1.0);
    std::cout << "FIGURE DataMagnitudes: " << c.Name << " [" << range[0] << ", " << range[1]
              << "]: reference vs unscaled field " << toBaseline.first << " voxel ("
              << toBaseline.second << " mismatched), GPU vs reference " << gpu.first << " voxel ("
              << gpu.second << " mismatched)\n";
    // Integer data is the field rounded: at most half a step of the scaled data off.
    EXPECT_LT(toBaseline.first, c.Type == VTK_FLOAT ? 1e-4 : 0.05) << c.Name;
    EXPECT_LE(toBaseline.second, 8) << c.Name;
    EXPECT_LT(gpu.first, 0.01) << c.Name;
    EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03)) << c.Name;
  }
}

// Grids: anisotropic spacing 1:1:10, a 2x2x2 volume (one cell), a 1024x1024x8 volume (8 M
// voxels, a 2048-texel-limit GPU takes it), and a single slice, which both refuse by name.
TEST(Stability, Grids)
{
  struct Case
  {
    const char* Name;
    vtkSmartPointer<vtkTrivialProducer> Volume;
    vtkSmartPointer<vtkCamera> View;
    double Isovalue, Voxel; // hit differences in units of the smallest spacing
    int Diffuse, AORays;
    long MinimumHits;
    double Mismatch;
  };
  const Case cases[] = {
    { "spacing 1:1:10",
      Field({ 24, 24, 5 }, { 1, 1, 10 }, VTK_FLOAT,
        [](double x, double y, double z)
        { return 1000.0 * (1.0 - (x * x + y * y + z * z) / 100.0); }),
      SideCamera(50.0), 300.0, 1.0, 4, 4, 100, 0.03 },
    { "2x2x2",
      Field({ 2, 2, 2 }, { 10, 10, 10 }, VTK_FLOAT,
        [](double x, double y, double z) { return (x > 0) + 2.0 * (y > 0) + 4.0 * (z > 0); }),
      SideCamera(30.0), 3.5, 10.0, 4, 0, 20, 0.05 },
    { "1024x1024x8",
      Field({ 1024, 1024, 8 }, { 0.05, 0.05, 1 }, VTK_FLOAT,
        [](double x, double y, double z)
        { return std::sin(0.5 * x) * std::cos(0.4 * y) + 0.3 * z; }),
      Camera({ 10.0, -40.0, 30.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 40.0), 0.0, 0.05, 2, 0, 200, 0.05 },
  };
  unsigned seed = 19;
  for (const Case& c : cases)
  {
    auto ref = Renderer(c.Volume, c.View, 24);
    ref->GetScene()->AddIsosurface(Surface(c.Isovalue, 0.7));
    ref->GetScene()->GetSettings()->SetDiffuseSamples(c.Diffuse);
    ref->GetScene()->GetSettings()->SetAmbientOcclusionRays(c.AORays);
    Pair pair = RenderBoth(ref, 1, seed++);
    const auto hit = HitDifference(pair.Reference, pair.GPU, c.Voxel);
    std::cout << "FIGURE Grids: " << c.Name << ": " << HitCount(pair.Reference)
              << " hits, GPU vs reference " << hit.first << " voxel, " << hit.second
              << " mismatched\n";
    EXPECT_GT(HitCount(pair.Reference), c.MinimumHits) << c.Name;
    EXPECT_TRUE(WithinTolerance(pair, 2e-3, c.Mismatch)) << c.Name;
  }
  {
    auto slice =
      Field({ 8, 8, 1 }, { 1, 1, 1 }, VTK_FLOAT, [](double x, double, double) { return x; });
    auto ref = Renderer(slice, SideCamera(30.0), 8);
    ref->GetScene()->AddIsosurface(Surface(0.0));
    ErrorMessages errors;
    errors.Watch(ref);
    const std::string& messages = errors.Text;
    ref->Update();
    std::string error;
    vtkMCVolumeMapper* mapper = nullptr;
    auto gpu = RenderOnGPU(ref, 1, 0, error, &mapper);
    EXPECT_FALSE(gpu);
    const size_t at = messages.find("the volume is");
    std::cout << "FIGURE Grids: single slice: refused by both (\""
              << (at == std::string::npos ? messages : messages.substr(at, 80)) << "\")\n";
    EXPECT_NE(messages.find("at least 2 along each axis"), std::string::npos) << messages;
  }
}

// Where the world puts the scan and in what units: the same sphere with voxels of 1e-12 and 1e12
// world units, and 1e7 and 1e9 units from the world's origin (a user matrix), the camera moved
// with it. Each renderer's hits, depths (in voxels; the GPU's to its bisection's bracket) and AO
// are its own at unit scale, and the GPU agrees with the reference. The GPU's shaders once held
// world positions in float (at 1e7 from the origin 4 hits were lost and AO fell from 0.98 to 0.54;
// at 1e9 every hit), and the reference's bisection stopped at an absolute width (with voxels of
// 1e-12 its AO came out 0.94 against 0.99).
TEST(Stability, WorldScaleAndPosition)
{
  struct Case
  {
    const char* Name;
    double Scale, Offset;
  };
  const Case cases[] = { { "unit", 1.0, 0.0 }, { "voxels of 1e-12", 1e-12, 0.0 },
    { "voxels of 1e12", 1e12, 0.0 }, { "1e7 from the origin", 1.0, 1e7 },
    { "1e9 from the origin", 1.0, 1e9 } };
  Pair unit;
  for (const Case& c : cases)
  {
    const double scale = c.Scale;
    auto volume = Field({ 24, 24, 24 }, { scale, scale, scale }, VTK_FLOAT,
      [scale](double x, double y, double z)
      { return 1000.0 * (1.0 - (x * x + y * y + z * z) / (121.0 * scale * scale)); });
    auto ref = Renderer(volume,
      Camera({ c.Offset + 20.0 * scale, -60.0 * scale, 15.0 * scale }, { c.Offset, 0, 0 },
        { 0, 0, 1 }, 30.0),
      24);
    vtkNew<vtkMatrix4x4> move;
    move->SetElement(0, 3, c.Offset);
    ref->SetVolumeMatrix(move);
    ref->GetScene()->AddIsosurface(Surface(500.0, 0.7));
    ref->GetScene()->GetSettings()->SetAmbientOcclusionRays(8);
    Pair pair = RenderBoth(ref, 2, ref->GetScene()->GetSettings()->GetSeed());
    ASSERT_TRUE(pair.GPU) << c.Name;
    EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03)) << c.Name;
    if (!unit.GPU)
    {
      unit = pair;
      continue;
    }
    for (const auto& [image, unitImage, renderer] :
      { std::make_tuple(pair.Reference, unit.Reference, "reference"),
        std::make_tuple(pair.GPU, unit.GPU, "GPU") })
    {
      vtkDataArray* surface = Layer(image, "hit.surface");
      vtkDataArray* depth = Layer(image, "hit.depth");
      long mismatched = 0;
      double depthError = 0.0;
      for (vtkIdType p = 0; p < surface->GetNumberOfTuples(); ++p)
      {
        mismatched += surface->GetTuple1(p) != Layer(unitImage, "hit.surface")->GetTuple1(p);
        if (surface->GetTuple1(p) >= 0)
        {
          depthError = std::max(depthError,
            std::abs(depth->GetTuple1(p) / scale - Layer(unitImage, "hit.depth")->GetTuple1(p)));
        }
      }
      const double ao = MeanOverHits(image, "ao");
      const double unitAO = MeanOverHits(unitImage, "ao");
      std::cout << "FIGURE WorldScaleAndPosition: " << c.Name << ", " << renderer << ": "
                << mismatched << " hits differ from unit scale, depth within " << depthError
                << " voxel, AO " << ao << " (unit " << unitAO << ")\n";
      EXPECT_LE(mismatched, 1) << c.Name << ", " << renderer;
      // The GPU's crossing is its bisected bracket's (mcvMarch): rounding at another scale may
      // move a lattice point and so pick the next bracket, one bracket's width away.
      vtkMCVolumeRenderSettings* settings = ref->GetScene()->GetSettings();
      const double bracket = image == pair.GPU
        ? settings->GetStepFactor() * std::ldexp(1.0, -settings->GetBisectionSteps())
        : 0.0;
      EXPECT_LT(depthError, bracket + 1e-3) << c.Name << ", " << renderer;
      EXPECT_NEAR(ao, unitAO, 2e-3) << c.Name << ", " << renderer;
    }
  }
}

// Cameras: inside the volume (and inside the skin), parallel projection, and view angles of 0.01
// and 179 degrees (from the centre of a hollow shell, which then fills the view): finite layers
// and the GPU within tolerance.
TEST(Stability, Cameras)
{
  auto head = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 32);
  auto hollow = Field({ 32, 32, 32 }, { 1, 1, 1 }, VTK_FLOAT,
    [](double x, double y, double z) {
      return 2000.0 * std::max(0.0, 1.0 - std::abs(std::sqrt(x * x + y * y + z * z) - 11.0) / 3.0);
    });
  struct Case
  {
    const char* Name;
    vtkAlgorithm* Volume;
    vtkSmartPointer<vtkCamera> View;
  };
  for (const Case& c : { Case{ "inside the volume", head,
                           Camera({ 0.0, -2.0, 1.0 }, { 0.0, 10.0, 0.0 }, { 0, 0, 1 }, 100.0) },
         Case{ "parallel projection", head,
           Camera({ 20.0, -60.0, 15.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0, 14.0) },
         Case{ "view angle 0.01 deg", head,
           Camera({ 20.0, -60000.0, 15.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 0.01) },
         Case{ "view angle 179 deg", hollow,
           Camera({ 0.0, 0.0, 0.0 }, { 0.0, 1.0, 0.0 }, { 0, 0, 1 }, 179.0) } })
  {
    auto ref = Renderer(c.Volume, c.View, 24);
    ref->GetScene()->AddIsosurface(Surface(500.0, 0.8, 0.1, 0.5, 12.0, 3.0));
    ref->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.2));
    vtkMCVolumeRenderSettings* s = ref->GetScene()->GetSettings();
    s->SetDiffuseSamples(2);
    s->SetSpecularSamples(2);
    s->SetAmbientOcclusionRays(8);
    // AO marched in small steps, so that the GPU resolves the occluders the reference's exact
    // test finds (with the paper's few large steps the GPU's AO is biased bright; see Model.md).
    s->SetAmbientOcclusionSteps(12);
    s->SetAmbientOcclusionStepSize(0.5);
    s->SetSubsurfacePrimarySamples(2);
    Pair pair = RenderBoth(ref, 2, 22);
    ASSERT_TRUE(pair.GPU);
    const auto hit = HitDifference(pair.Reference, pair.GPU, 1.0);
    std::cout << "FIGURE Cameras: " << c.Name << ": " << HitCount(pair.Reference)
              << " hits, GPU vs reference " << hit.first << " voxel, " << hit.second
              << " mismatched\n";
    EXPECT_GT(HitCount(pair.Reference), 50) << c.Name;
    // The phantom's skin is a logistic 0.15 voxel wide at 32^3: |grad s| changes by about 1.5 %
    // per 0.01 voxel along a ray, so the march's 0.004-voxel hit error moves it by up to 0.6 %.
    EXPECT_TRUE(WithinTolerance(pair, 1e-2, 0.05)) << c.Name;
  }
}

// An HDR environment whose sun is 1e5 times brighter than its sky: fireflies. Nothing is clamped;
// the variance says how noisy the layers are, and the GPU agrees with the reference within it.
TEST(Stability, BrightSun)
{
  auto map = UniformMap(64, 32, 0.5f);
  for (int y : { 24, 25 })
  {
    for (int x : { 20, 21 })
    {
      SetTexel(map, x, y, 1e5f);
    }
  }
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  double error[2] = { 0, 0 };
  for (int withSun = 0; withSun < 2; ++withSun)
  {
    auto ref = Renderer(sphere, SideCamera(), 24);
    ref->GetScene()->AddIsosurface(Surface(500.0, 0.7, 0.2, 0.0, 8.0));
    if (withSun)
    {
      ASSERT_TRUE(ref->GetScene()->GetEnvironment()->SetEquirectangularMap(map));
    }
    else
    {
      ref->GetScene()->GetEnvironment()->SetConstantColor(0.5, 0.5, 0.5);
    }
    ref->GetScene()->GetSettings()->SetDiffuseSamples(16);
    ref->GetScene()->GetSettings()->SetSpecularSamples(16);
    Pair pair = RenderBoth(ref, 4, 23);
    error[withSun] = pair.Renderer->GetStatistics()->GetEstimatedRMSError("composite");
    std::string report;
    const bool same = WithinTolerance(pair, 2e-3, 0.03, &report);
    std::cout << "FIGURE BrightSun: " << (withSun ? "sun 1e5 x sky" : "uniform sky")
              << ": composite mean " << MeanOverHits(pair.Reference, "composite", 0)
              << ", estimated RMS error " << error[withSun] << "\n";
    EXPECT_TRUE(same) << report;
  }
  EXPECT_GT(error[1], 10 * error[0]) << "the variance must show the fireflies";
}

// Environments that a radiance distribution must survive (issue 9), each sampled by MIS in both
// renderers: an all-black map (the distribution falls back to uniform; the image is black), a
// 1 x 1 map, and a single texel of 1e6 in a black map (nearly all the light in one texel). No
// NaN, no infinity, the GPU within the reference's noise.
TEST(Stability, HostileEnvironments)
{
  struct Map
  {
    const char* Name;
    int Width, Height;
    float Background, Peak;
  };
  for (const Map& m : { Map{ "black", 64, 32, 0.0f, 0.0f }, Map{ "1x1", 1, 1, 2.0f, 2.0f },
         Map{ "one bright texel", 64, 32, 0.0f, 1e6f } })
  {
    auto map = UniformMap(m.Width, m.Height, m.Background);
    const int peak = m.Width * m.Height / 3;
    SetTexel(map, peak % m.Width, peak / m.Width, m.Peak);
    auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
    auto ref = Renderer(sphere, SideCamera(), 24);
    ref->GetScene()->AddIsosurface(Surface(500.0, 0.7, 0.2, 0.0, 8.0));
    ASSERT_TRUE(ref->GetScene()->GetEnvironment()->SetEquirectangularMap(map));
    ref->GetScene()->GetSettings()->SetDiffuseSamples(16);
    ref->GetScene()->GetSettings()->SetSpecularSamples(16);
    Pair pair = RenderBoth(ref, 2, 29);
    std::string report;
    EXPECT_TRUE(WithinTolerance(pair, 2e-3, 0.03, &report)) << m.Name << "\n" << report;
    const double mean = MeanOverHits(pair.Reference, "composite", 0);
    std::cout << "FIGURE HostileEnvironments: " << m.Name << ": composite mean " << mean << "\n";
    if (m.Peak == 0.0f)
    {
      EXPECT_EQ(mean, 0.0) << "a black environment lights nothing";
    }
  }
}

// 100 000 samples on each of 16 pixels: the GPU's float32 running moments (Chan merges of
// per-iteration batches) against the reference's double-precision Welford sums over the same
// samples (same seed, the same hashed directions, a constant environment so each sample is
// 2 kd (n . w)): the running mean must not drift.
TEST(Stability, LongAccumulation)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 16);
  auto ref = Renderer(sphere, Camera({ 0.0, -40.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 3.0), 4);
  ref->GetScene()->AddIsosurface(Surface(500.0, 0.5));
  ref->GetScene()->GetEnvironment()->SetConstantColor(1.0, 1.0, 1.0);
  ref->GetScene()->GetSettings()->SetDiffuseSamples(100);
  ref->GetScene()->GetSettings()->SetSeed(9);
  Pair pair = RenderBoth(ref, 1000, 9);
  ASSERT_TRUE(pair.GPU);
  vtkDataArray* a = Layer(pair.Reference, "beauty.diffuse");
  vtkDataArray* b = Layer(pair.GPU, "beauty.diffuse");
  vtkDataArray* va = Layer(pair.Reference, "beauty.diffuse.var");
  double worstRelative = 0.0, worstSigma = 0.0;
  for (vtkIdType p = 0; p < a->GetNumberOfTuples(); ++p)
  {
    if (Layer(pair.Reference, "hit.surface")->GetTuple1(p) < 0)
    {
      continue;
    }
    const double d = std::abs(a->GetComponent(p, 0) - b->GetComponent(p, 0));
    worstRelative = std::max(worstRelative, d / a->GetComponent(p, 0));
    worstSigma = std::max(worstSigma, d / std::sqrt(va->GetComponent(p, 0)));
  }
  std::cout << "FIGURE LongAccumulation: 100000 samples per pixel: GPU float32 mean vs double "
            << "sums: max relative difference " << worstRelative << " (" << worstSigma
            << " standard errors of the mean)\n";
  EXPECT_EQ(HitCount(pair.Reference), 16);
  EXPECT_LT(worstRelative, 1e-4);
  EXPECT_LT(worstSigma, 0.1);
}
