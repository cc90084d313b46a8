// First-hit pass of the reference: exact roots of the trilinear interpolant, sphere hits within
// their interpolation error, normals against the closed form, a cubic with two roots inside one
// cell, and results independent of Embree and of the thread count.
#include "mcvTestScene.h"

#include "vtkColorTransferFunction.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkMatrix4x4.h"
#include "vtkTrivialProducer.h"
#include "vtkImageData.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <sstream>
#include <cmath>
#include <thread>
#include <vector>

using namespace mcvtest;

namespace
{
// Percentile of a sample (nearest rank).
double Percentile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}
} // namespace

TEST(ReferenceFirstHit, ExactRootsOfTheTrilinearPhantom)
{
  // 41^3 voxels, spacing 1, origin -20: R = 16, s = x y / 16 + z takes exactly representable
  // float values at the voxels and trilinear interpolation reproduces it exactly, so the only
  // error left is the root finder's. Along a ray s(t) - c is a quadratic with closed-form roots.
  auto phantom = Phantom(vtkMCVolumePhantomSource::TRILINEAR, 41);
  ASSERT_DOUBLE_EQ(phantom->GetRadius(), 16.0);
  const double eye[3] = { 37.0, -61.0, 29.0 };
  auto camera = Camera({ eye[0], eye[1], eye[2] }, { 0, 0, 0 }, { 0, 0, 1 }, 40.0);
  const double c = 3.0;
  auto r = Renderer(phantom, camera, 96);
  r->GetScene()->AddIsosurface(Surface(c));
  r->Update();
  vtkImageData* out = r->GetOutput();
  vtkDataArray* position = Layer(out, "hit.position");
  vtkDataArray* surface = Layer(out, "hit.surface");
  std::vector<double> errors;
  int hits = 0, misses = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    if (surface->GetTuple1(p) < 0)
    {
      ++misses;
      continue;
    }
    ++hits;
    double x[3];
    position->GetTuple(p, x);
    // The pixel's ray, recovered from its hit; its first root in the box by the closed form.
    double d[3], len = 0;
    for (int a = 0; a < 3; ++a)
    {
      d[a] = x[a] - eye[a];
      len += d[a] * d[a];
    }
    len = std::sqrt(len);
    for (double& v : d)
    {
      v /= len;
    }
    // (ex + t dx)(ey + t dy) / 16 + ez + t dz - c = A t^2 + B t + C
    const double A = d[0] * d[1] / 16.0;
    const double B = (eye[0] * d[1] + eye[1] * d[0]) / 16.0 + d[2];
    const double C = eye[0] * eye[1] / 16.0 + eye[2] - c;
    double t0 = -1e300, t1 = 1e300;
    for (int a = 0; a < 3; ++a)
    {
      double ta = (-20.0 - eye[a]) / d[a], tb = (20.0 - eye[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    double best = 1e300;
    const double disc = B * B - 4 * A * C;
    ASSERT_GE(disc, 0.0);
    for (double sign : { -1.0, 1.0 })
    {
      const double t = (-B + sign * std::sqrt(disc)) / (2 * A);
      if (t >= t0 - 1e-9 && t <= t1 + 1e-9)
      {
        best = std::min(best, t);
      }
    }
    // The box entry itself counts when the field is already >= c there (a cap).
    if (A * t0 * t0 + B * t0 + C >= 0)
    {
      best = t0;
    }
    ASSERT_LT(best, 1e300) << "pixel " << p << " hit where the closed form has no root";
    errors.push_back(std::abs(best - len));
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 100);
  // Voxel units (spacing 1). Positions come back as float32, whose spacing near |x| = 20 is
  // 1.9e-6: that bounds what the layer can show.
  EXPECT_LT(Percentile(errors, 0.5), 1e-5) << "median depth error";
  EXPECT_LT(Percentile(errors, 0.99), 1e-5) << "99th percentile depth error";
  std::ostringstream figures;
  figures << std::scientific << Percentile(errors, 0.5) << " / " << Percentile(errors, 0.99);
  RecordProperty("median_and_p99_depth_error_voxels", figures.str());
  std::cout << "depth error (voxels): median / p99 = " << figures.str() << "\n";
}

TEST(ReferenceFirstHit, SphereWithinInterpolationErrorAndNormals)
{
  // s = 1000 (1 - r^2 / R^2): trilinear interpolation of r^2 errs by at most 3 h^2 / 4 (a quarter
  // voxel^2 per axis), so the radius of the iso-sphere errs by at most 3 h^2 / (8 r).
  const int n = 64;
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, n);
  const double R = phantom->GetRadius();
  const double c = 500.0;
  const double radius = R * std::sqrt(1.0 - c / 1000.0);
  auto camera = Camera({ 30.0, -140.0, 45.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 25.0);
  auto r = Renderer(phantom, camera, 80);
  r->GetScene()->AddIsosurface(Surface(c));
  r->Update();
  vtkImageData* out = r->GetOutput();
  vtkDataArray* position = Layer(out, "hit.position");
  vtkDataArray* normal = Layer(out, "hit.normal");
  vtkDataArray* gradient = Layer(out, "hit.gradient");
  vtkDataArray* surface = Layer(out, "hit.surface");
  const double bound = 3.0 / (8.0 * radius);
  double worstRadius = 0, worstAngle = 0;
  int hits = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    if (surface->GetTuple1(p) < 0)
    {
      continue;
    }
    ++hits;
    double x[3], nn[3];
    position->GetTuple(p, x);
    normal->GetTuple(p, nn);
    const double rr = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    worstRadius = std::max(worstRadius, std::abs(rr - radius));
    // The gradient points inwards; turned to the viewer it is the outward normal, negative sign.
    const double cosAngle = (nn[0] * x[0] + nn[1] * x[1] + nn[2] * x[2]) / rr;
    worstAngle = std::max(worstAngle, std::acos(std::min(1.0, cosAngle)));
    EXPECT_LT(gradient->GetTuple1(p), 0.0);
  }
  EXPECT_GT(hits, 1000);
  EXPECT_LT(worstRadius, bound) << "radius error against the interpolation bound " << bound;
  // Central differences of the interpolant differ from the true gradient by the same O(h^2 / r)
  // interpolation error relative to |g| ~ 2000 r / R^2; 0.5 degree is ample at r ~ 18 voxels.
  EXPECT_LT(worstAngle * 180.0 / M_PI, 0.5) << "normal angle error (degrees)";
  RecordProperty("max_radius_error_voxels", std::to_string(worstRadius));
  RecordProperty("max_normal_error_degrees", std::to_string(worstAngle * 180.0 / M_PI));
}

TEST(ReferenceFirstHit, TwoRootsInsideOneCellAreNotMissed)
{
  // One cell, corner values f(x, y) = 2x + 2y - 4xy (independent of z). Along the diagonal
  // x = y = t, f = 4 t (1 - t): both cell faces see 0 < c = 0.5, yet the ray crosses c twice
  // inside, first at t = (1 - sqrt(1/2)) / 2.
  vtkNew<vtkImageData> cell;
  cell->SetDimensions(2, 2, 2);
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(8);
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 2; ++i)
      {
        values->SetValue(i + 2 * j + 4 * k, 2.0 * i + 2.0 * j - 4.0 * i * j);
      }
    }
  }
  cell->GetPointData()->SetScalars(values);
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(cell);
  // A parallel camera looking along +x+y through the cell's centre line at z = 0.5.
  auto camera = Camera({ -5.0, -5.0, 0.5 }, { 0.5, 0.5, 0.5 }, { 0, 0, 1 }, 30.0, 0.01);
  auto r = Renderer(producer, camera, 3);
  r->GetScene()->AddIsosurface(Surface(0.5));
  r->Update();
  double x[3];
  Layer(r->GetOutput(), "hit.position")->GetTuple(4, x); // the centre pixel
  ASSERT_EQ(Layer(r->GetOutput(), "hit.surface")->GetTuple1(4), 0.0);
  const double t = 0.5 * (1.0 - std::sqrt(0.5));
  EXPECT_NEAR(x[0], t, 1e-6);
  EXPECT_NEAR(x[1], t, 1e-6);
  EXPECT_NEAR(x[2], 0.5, 1e-6);
}

TEST(ReferenceFirstHit, EmbreeAndPlainMarchingAgreeExactly)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 48);
  auto camera = Camera({ 20.0, -90.0, 25.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0);
  std::vector<vtkSmartPointer<vtkImageData>> images;
  for (bool embree : { true, false })
  {
    auto r = Renderer(phantom, camera, 64);
    r->GetScene()->AddIsosurface(Surface(500.0));
    r->GetScene()->AddIsosurface(Surface(1500.0));
    r->SetUseEmbree(embree);
    r->GetScene()->GetSettings()->SetAmbientOcclusionRays(4);
    r->Update();
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(r->GetOutput());
    images.push_back(copy);
  }
  for (const char* layer : { "hit.depth", "hit.surface", "hit.normal", "ao" })
  {
    vtkDataArray* a = Layer(images[0], layer);
    vtkDataArray* b = Layer(images[1], layer);
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        ASSERT_EQ(a->GetComponent(i, c), b->GetComponent(i, c)) << layer << " pixel " << i;
      }
    }
  }
}

TEST(ReferenceFirstHit, BitIdenticalForAnyThreadCount)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  auto camera = Camera({ 20.0, -80.0, 25.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0);
  std::vector<vtkSmartPointer<vtkImageData>> images;
  for (int threads : { 1, 2, 3 })
  {
    auto r = Renderer(phantom, camera, 40);
    r->GetScene()->AddIsosurface(Surface(500.0, 0.8, 0.2, 0.5));
    r->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.3));
    vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
    s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
    s->SetNumberOfThreads(threads);
    s->SetSeed(7);
    r->Update();
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(r->GetOutput());
    images.push_back(copy);
  }
  vtkPointData* ref = images[0]->GetPointData();
  ASSERT_GE(ref->GetNumberOfArrays(), 15);
  for (size_t k = 1; k < images.size(); ++k)
  {
    for (int a = 0; a < ref->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* x = ref->GetArray(a);
      vtkDataArray* y = images[k]->GetPointData()->GetArray(x->GetName());
      ASSERT_NE(y, nullptr) << x->GetName();
      for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
      {
        for (int c = 0; c < x->GetNumberOfComponents(); ++c)
        {
          ASSERT_EQ(x->GetComponent(i, c), y->GetComponent(i, c)) << x->GetName() << " pixel " << i;
        }
      }
    }
  }
}

// NumberOfThreads 0 means every core: nothing in the process (Embree's device included, whose
// "threads=N" configuration becomes a tbb::global_control) may cap TBB's parallelism below them.
TEST(ReferenceFirstHit, UsesEveryCoreByDefault)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 24);
  auto r = Renderer(phantom, Camera({ 0.0, -80.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0), 16);
  r->GetScene()->AddIsosurface(Surface(500.0));
  r->Update();
  ASSERT_TRUE(r->GetUseEmbree());
  EXPECT_GE(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism),
    static_cast<size_t>(std::max(1u, std::thread::hardware_concurrency())));
}

TEST(ReferenceFirstHit, RespectsSpacingDirectionMatrixAndVolumeMatrix)
{
  // A world-space sphere sampled on a rotated, anisotropic, offset grid, then moved by a volume
  // (user) matrix: hits must lie on the moved sphere, normals radial. Radius 12, centre c.
  const double R = 12.0, c[3] = { 4.0, -3.0, 2.0 };
  vtkNew<vtkImageData> image;
  const int n[3] = { 44, 36, 26 };
  image->SetDimensions(n[0], n[1], n[2]);
  const double spacing[3] = { 0.8, 1.0, 1.3 };
  image->SetSpacing(spacing);
  const double angle = 30.0 * M_PI / 180.0;
  const double dir[9] = { std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0,
    0, 0, 1 };
  image->SetDirectionMatrix(dir);
  double origin[3];
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = 0.0;
  }
  // Centre the grid on c: origin = c - D S (n - 1) / 2.
  double half[3];
  for (int a = 0; a < 3; ++a)
  {
    half[a] = 0.5 * (n[a] - 1) * spacing[a];
  }
  for (int r = 0; r < 3; ++r)
  {
    origin[r] = c[r] - (dir[3 * r] * half[0] + dir[3 * r + 1] * half[1] + dir[3 * r + 2] * half[2]);
  }
  image->SetOrigin(origin);
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        double x[3];
        const double ijk[3] = { i * spacing[0], j * spacing[1], k * spacing[2] };
        double r2 = 0;
        for (int r = 0; r < 3; ++r)
        {
          x[r] =
            origin[r] + dir[3 * r] * ijk[0] + dir[3 * r + 1] * ijk[1] + dir[3 * r + 2] * ijk[2];
          r2 += (x[r] - c[r]) * (x[r] - c[r]);
        }
        values->SetValue(i + n[0] * (j + n[1] * k), 1000.0 * (1.0 - r2 / (R * R)));
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(image);
  // Volume matrix: a rotation of 90 degrees about x and a translation of 10 along x.
  auto user = QuarterTurnAboutX(10.0);
  const double moved[3] = { c[0] + 10.0, -c[2], c[1] };
  auto camera = Camera({ moved[0] + 30, moved[1] - 80, moved[2] + 20 },
    { moved[0], moved[1], moved[2] }, { 0, 0, 1 }, 30.0);
  auto r = Renderer(producer, camera, 48);
  r->SetVolumeMatrix(user);
  r->GetScene()->AddIsosurface(Surface(0.0));
  r->Update();
  vtkImageData* out = r->GetOutput();
  int hits = 0;
  double worst = 0, worstAngle = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    if (Layer(out, "hit.surface")->GetTuple1(p) < 0)
    {
      continue;
    }
    ++hits;
    double x[3], nn[3], d[3];
    Layer(out, "hit.position")->GetTuple(p, x);
    Layer(out, "hit.normal")->GetTuple(p, nn);
    double len = 0;
    for (int a = 0; a < 3; ++a)
    {
      d[a] = x[a] - moved[a];
      len += d[a] * d[a];
    }
    len = std::sqrt(len);
    worst = std::max(worst, std::abs(len - R));
    worstAngle = std::max(
      worstAngle, std::acos(std::min(1.0, (nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2]) / len)));
  }
  EXPECT_GT(hits, 400);
  // Interpolation bound 3 h^2 / (8 r) with the largest spacing h = 1.3.
  EXPECT_LT(worst, 3.0 * 1.3 * 1.3 / (8.0 * R));
  EXPECT_LT(worstAngle * 180.0 / M_PI, 1.0);
}

TEST(ReferenceFirstHit, PrimaryRaysEnteringInsideASurfaceHitACap)
{
  // The uniform box (s = 1 everywhere) at isovalue 1 is all inside: the exterior counts as below
  // every isovalue, so primary rays hit the box face where they enter.
  auto box = Phantom(vtkMCVolumePhantomSource::UNIFORM, 17); // [-8, 8]^3
  auto camera = Camera({ 0.0, -40.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0, 12.0);
  auto r = Renderer(box, camera, 24);
  r->GetScene()->AddIsosurface(Surface(1.0));
  r->Update();
  vtkImageData* out = r->GetOutput();
  int hits = 0, misses = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    double x[3];
    Layer(out, "hit.position")->GetTuple(p, x);
    if (Layer(out, "hit.surface")->GetTuple1(p) < 0)
    {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_NEAR(x[1], -8.0, 1e-9);
    EXPECT_NEAR(Layer(out, "hit.depth")->GetTuple1(p), 32.0, 1e-6);
    EXPECT_EQ(Layer(out, "hit.gradient")->GetTuple1(p), 0.0) << "flat field: flagged";
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
  EXPECT_EQ(r->GetStatistics()->GetFlaggedPixelCount(), hits);
}

// Bad scenes are a VTK error naming the problem, never a crash, and the renderer recovers.
TEST(ReferenceFirstHit, BadScenesAreErrorsNotCrashes)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 16);
  auto r = Renderer(phantom, Camera({ 0.0, -60.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0), 8);
  ErrorMessages errors;
  errors.Watch(r);
  errors.Watch(r->GetExecutive());
  std::string& messages = errors.Text;
  auto expectError = [&](const char* what)
  {
    messages.clear();
    r->Modified();
    r->Update();
    EXPECT_NE(messages.find(what), std::string::npos)
      << "expected '" << what << "' in: " << messages;
  };
  expectError("1 to 4 isosurfaces");
  r->GetScene()->AddIsosurface(Surface(5000.0));
  expectError("outside the data range");
  r->GetScene()->GetIsosurface(0)->SetValue(500.0);
  r->GetScene()->SetEnvironment(nullptr);
  expectError("Environment: none");
  r->GetScene()->SetEnvironment(vtkNew<vtkMCVolumeEnvironment>());
  r->GetScene()->SetSettings(nullptr);
  expectError("Render settings: none");
  r->GetScene()->SetSettings(vtkNew<vtkMCVolumeRenderSettings>());
  vtkNew<vtkColorTransferFunction> emission;
  emission->AddRGBPoint(0.0, 0.0, 0.0, 0.0);
  emission->AddRGBPoint(100.0, 1.0, -0.5, std::nan(""));
  r->GetScene()->GetSettings()->SetEmission(emission);
  expectError("attenuation.emission: point 1 has a component outside [0, 1e15]");
  r->GetScene()->GetSettings()->SetEmission(nullptr);
  // The clamping setters let NaN through, and a finite coefficient can still overflow: each was a
  // crash (Embree's assertion on a NaN ray, an index from a NaN rotation) or NaN layers.
  vtkMCVolumeRenderSettings* settings = r->GetScene()->GetSettings();
  settings->SetAmbientOcclusionStepSize(std::nan(""));
  expectError("AmbientOcclusionStepSize is not a number");
  settings->SetAmbientOcclusionStepSize(2.0);
  vtkMCVolumeIsosurface* surface = r->GetScene()->GetIsosurface(0);
  surface->SetDiffuse(1e308, 0.5, 0.5);
  expectError("kd must be in [0, 1000]");
  surface->SetDiffuse(0.5, 0.5, 0.5);
  surface->SetFresnelF0(std::nan(""));
  expectError("f0 is not a number");
  surface->SetFresnelF0(0.04);
  vtkMCVolumeEnvironment* environment = r->GetScene()->GetEnvironment();
  environment->SetConstantColor(1.0, -std::numeric_limits<double>::infinity(), 1.0);
  expectError("the constant colour must be finite and >= 0");
  environment->SetConstantColor(1.0, 1.0, 1.0);
  environment->SetRotation(std::nan(""));
  expectError("the rotation and the intensity must be finite");
  // A finite turn of any size is the same turn, kept exactly.
  environment->SetRotation(1e308);
  EXPECT_LE(std::abs(environment->GetRotation()), 180.0);
  EXPECT_EQ(environment->GetRotation(), std::remainder(1e308, 360.0));
  environment->SetRotation(370.0);
  EXPECT_EQ(environment->GetRotation(), 10.0);
  messages.clear();
  r->Modified();
  r->Update();
  EXPECT_EQ(messages, "");
  EXPECT_GT(r->GetStatistics()->GetHitPixelCount(), 0);
}
