// The eye path of the reference (section 7: backlit translucency and volume emission) against
// closed forms: a uniform emitter gives epsilon / sigma (1 - e^(-sigma d)), and epsilon d as
// sigma -> 0 (no 0/0), and epsilon / sigma in a stiff medium; a linearly emitting slab seen through
// a transmissive plane; two shells of known kt give the product of every crossing's filter;
// the environment and the emission along a path turned by total internal reflection.
#include "mcvShading.h"
#include "mcvTestScene.h"

#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace mcvtest;

namespace
{
// A parallel camera at `from` looking at `at`, its view-up `up`, half height 10.
vtkSmartPointer<vtkCamera> Parallel(
  std::array<double, 3> from, std::array<double, 3> at, std::array<double, 3> up)
{
  return Camera(from, at, up, 30.0, 10.0);
}

vtkSmartPointer<vtkColorTransferFunction> Emission(
  std::initializer_list<std::array<double, 4>> points)
{
  auto e = vtkSmartPointer<vtkColorTransferFunction>::New();
  for (const auto& p : points)
  {
    e->AddRGBPoint(p[0], p[1], p[2], p[3]);
  }
  return e;
}

void ConstantLight(vtkMCVolumeReferenceRenderer* r, double c)
{
  r->GetScene()->GetEnvironment()->SetConstantColor(c, c, c);
}

// The transmittance per unit length that gives sigma.
double TauOf(double sigma)
{
  return std::exp(-sigma);
}
} // namespace

TEST(ReferenceEyePath, UniformEmitterFromTransparentToStiff)
{
  // The plane phantom s = -z on [-16, 16]^3 with its surface at z = -15: horizontal rays above it
  // cross 32 units of a medium of constant sigma and epsilon = (2, 1, 0.5), hitting nothing.
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  auto r = Renderer(plane, Parallel({ -40, 0, 5 }, { 0, 0, 5 }, { 0, 0, 1 }), 5);
  r->GetScene()->AddIsosurface(Surface(15.0));
  ConstantLight(r, 1.0);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->ShowBackgroundOn(); // misses: the constant light behind plus the emission in front
  s->SetEmission(Emission({ { -16.0, 2.0, 1.0, 0.5 } }));
  for (double sigma : { 0.05, 1e-12, 0.0, 690.0 })
  {
    s->SetTransmittance(sigma > 0.0 ? TauOf(sigma) : 1.0);
    const double trueSigma = -std::log(s->GetTransmittance());
    r->Modified();
    r->Update();
    vtkImageData* out = r->GetOutput();
    const double d = 32.0;
    const double expected =
      trueSigma > 0.0 ? -std::expm1(-trueSigma * d) / trueSigma : d; // epsilon / sigma (1 - e^-sd)
    for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
    {
      ASSERT_LT(Layer(out, "hit.surface")->GetTuple1(p), 0.0);
      for (int c = 0; c < 3; ++c)
      {
        const double epsilon = 2.0 / (1 << c);
        EXPECT_NEAR(
          Layer(out, "emission")->GetComponent(p, c), epsilon * expected, 2e-6 * epsilon * expected)
          << "sigma " << sigma;
      }
      // The composite of a miss is the environment plus the emission.
      EXPECT_NEAR(Layer(out, "composite")->GetComponent(p, 0),
        1.0 + Layer(out, "emission")->GetComponent(p, 0), 1e-6 * (1.0 + 2.0 * expected));
    }
  }
}

TEST(ReferenceEyePath, LinearEmitterBelowATransmissivePlane)
{
  // Looking down -z onto the plane s = -z at z = 0 (kt 0.6, w = opacity 0.25): behind it the
  // medium of sigma is dark down to z = -8 and emits epsilon = a (s - 8) below, so the light that
  // reaches the plane is a integral_0^8 u e^(-sigma (8 + u)) du and the emission layer holds
  // (1 - w) kt of it; the translucency is kt e^(-16 sigma) C of the constant light C.
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  auto r = Renderer(plane, Parallel({ 0, 0, 40 }, { 0, 0, 0 }, { 0, 1, 0 }), 5);
  r->GetScene()->AddIsosurface(Surface(0.0, 0.5, 0.0, 0.6));
  r->GetScene()->GetIsosurface(0)->SetOpacity(0.25);
  ConstantLight(r, 2.0);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  const double a = 0.3, sigma = 0.05;
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetTransmittance(TauOf(sigma));
  s->SetTranslucency(true);
  s->SetEmission(Emission({ { 8.0, 0.0, 0.0, 0.0 }, { 16.0, 8 * a, 8 * a, 8 * a } }));
  r->Update();
  vtkImageData* out = r->GetOutput();
  const double slab = a * (1.0 - std::exp(-8 * sigma) * (1.0 + 8 * sigma)) / (sigma * sigma);
  const double emission = 0.75 * 0.6 * std::exp(-8 * sigma) * slab;
  const double translucency = 0.6 * std::exp(-16 * sigma) * 2.0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    ASSERT_EQ(Layer(out, "hit.surface")->GetTuple1(p), 0.0);
    EXPECT_NEAR(Layer(out, "emission")->GetComponent(p, 1), emission, 2e-4 * emission)
      << "relative error " << Layer(out, "emission")->GetComponent(p, 1) / emission - 1.0;
    EXPECT_NEAR(Layer(out, "translucency")->GetComponent(p, 1), translucency, 1e-6 * translucency);
    // The composite adds both: w beauty + (1 - w) translucency + emission (beauty is off).
    EXPECT_NEAR(Layer(out, "composite")->GetComponent(p, 1),
      0.75 * Layer(out, "translucency")->GetComponent(p, 1) +
        Layer(out, "emission")->GetComponent(p, 1),
      1e-6);
  }
}

TEST(ReferenceEyePath, TwoShellsGiveTheProductOfTheirFilters)
{
  // Shells of the sphere phantom at s = 200 and 600, kt 0.8 and 0.5, weights (opacity) 0.1 and
  // 0.3, no attenuation: a ray through both crosses the outer one twice and the inner one twice,
  // kt1 ((1 - w2) kt2)^2 (1 - w1) kt1; one that passes the inner shell by, kt1 (1 - w1) kt1.
  const int n = 41;
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, n);
  auto r = Renderer(sphere, Parallel({ 0, -60, 0 }, { 0, 0, 0 }, { 0, 0, 1 }), 31);
  r->GetScene()->AddIsosurface(Surface(200.0, 0.5, 0.0, 0.8));
  r->GetScene()->AddIsosurface(Surface(600.0, 0.5, 0.0, 0.5));
  r->GetScene()->GetIsosurface(0)->SetOpacity(0.1);
  r->GetScene()->GetIsosurface(1)->SetOpacity(0.3);
  ConstantLight(r, 1.0);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetTransmittance(1.0);
  s->SetTranslucency(true);
  r->Update();
  vtkImageData* out = r->GetOutput();
  const double R = 0.4 * (n - 1), r2 = R * std::sqrt(1.0 - 0.6);
  const double outer = 0.8 * 0.9 * 0.8, both = outer * std::pow(0.7 * 0.5, 2);
  int counted[2] = { 0, 0 };
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    if (Layer(out, "hit.surface")->GetTuple1(p) != 0.0)
    {
      continue;
    }
    // The ray's distance from the centre: the hit's x and z (the rays run along +y).
    const double* x = Layer(out, "hit.position")->GetTuple3(p);
    const double radius = std::hypot(x[0], x[2]);
    if (std::abs(radius - r2) < 1.0)
    {
      continue; // grazing the inner shell, whose trilinear radius differs from the analytic one
    }
    const bool inner = radius < r2;
    EXPECT_NEAR(Layer(out, "translucency")->GetComponent(p, 0), inner ? both : outer, 1e-6 * outer)
      << "pixel " << p << " radius " << radius;
    ++counted[inner];
  }
  EXPECT_GT(counted[0], 20);
  EXPECT_GT(counted[1], 20);
}

TEST(ReferenceEyePath, TotalInternalReflectionTurnsThePath)
{
  // From inside the medium below the plane s = -z (eta 1.5 on its dense side), rays meet the
  // plane about 76 degrees from its normal, past the critical angle (41.8): they reflect back down
  // and leave through the box. Emission epsilon = 1, no attenuation: the layer holds the length of
  // the eye ray to the plane plus (1 - w) kt times the reflected ray's length to the box.
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  const std::array<double, 3> eye = { 0.0, -10.0, -5.0 };
  auto r = Renderer(plane, Camera(eye, { 0, 10, 0 }, { 0, 0, 1 }, 8.0), 9);
  r->GetScene()->AddIsosurface(
    Surface(0.5, 0.5, 0.0, 0.6)); // z = -0.5: every ray meets it inside the box
  r->GetScene()->GetIsosurface(0)->SetIndexOfRefraction(1.5);
  r->GetScene()->GetIsosurface(0)->SetOpacity(0.25);
  ConstantLight(r, 3.0);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetTransmittance(1.0);
  s->SetTranslucency(true);
  s->SetEmission(Emission({ { -16.0, 1.0, 1.0, 1.0 } }));
  r->Update();
  vtkImageData* out = r->GetOutput();
  ASSERT_EQ(FirstNonFinite(out), "");
  int checked = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    ASSERT_EQ(Layer(out, "hit.surface")->GetTuple1(p), 0.0);
    const double* hit = Layer(out, "hit.position")->GetTuple3(p);
    const glm::dvec3 x(hit[0], hit[1], hit[2]), e(eye[0], eye[1], eye[2]);
    const glm::dvec3 d = glm::normalize(x - e), reflected(d.x, d.y, -d.z);
    // Distance to the box [-16, 16]^3 along the reflected ray (leaving through y or z).
    double exit = 1e30;
    for (int a = 0; a < 3; ++a)
    {
      if (reflected[a] != 0.0)
      {
        exit = std::min(exit, ((reflected[a] > 0 ? 16.0 : -16.0) - x[a]) / reflected[a]);
      }
    }
    EXPECT_NEAR(Layer(out, "translucency")->GetComponent(p, 0), 0.6 * 3.0, 1e-6);
    EXPECT_NEAR(Layer(out, "emission")->GetComponent(p, 0), glm::length(x - e) + 0.75 * 0.6 * exit,
      1e-6 * (1.0 + exit));
    ++checked;
  }
  EXPECT_EQ(checked, 81);
}

TEST(ReferenceEyePath, EmissiveSphereThroughATransmissiveShell)
{
  // The sphere phantom's core (s > 600) emits epsilon = a (s - 600), inside a transmissive shell
  // at s = 200 (kt 0.7, w = opacity 0.4), no attenuation. The central pixel's ray runs along the
  // line of voxel centres through the centre, where the trilinear field is the piecewise-linear
  // interpolant of the voxels: its emission is (1 - w) kt a times the integral of (s - 600)+ over
  // that interpolant, summed segment by segment here.
  const int n = 41;
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, n);
  auto r = Renderer(sphere, Parallel({ 0, -60, 0 }, { 0, 0, 0 }, { 0, 0, 1 }), 5);
  r->GetScene()->AddIsosurface(Surface(200.0, 0.5, 0.0, 0.7));
  r->GetScene()->GetIsosurface(0)->SetOpacity(0.4);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetTransmittance(1.0);
  const double a = 0.01;
  s->SetEmission(Emission({ { 600.0, 0.0, 0.0, 0.0 }, { 1000.0, 400 * a, 400 * a, 400 * a } }));
  r->Update();
  vtkImageData* out = r->GetOutput();
  double integral = 0.0;
  for (int i = 0; i + 1 < n; ++i)
  {
    const double y0 = i - 0.5 * (n - 1), s0 = sphere->Evaluate(0.0, y0, 0.0) - 600.0;
    const double s1 = sphere->Evaluate(0.0, y0 + 1.0, 0.0) - 600.0;
    // The integral over one unit segment of max(0, linear): clipped where it crosses 0.
    if (s0 >= 0.0 && s1 >= 0.0)
    {
      integral += 0.5 * (s0 + s1);
    }
    else if (s0 > 0.0 || s1 > 0.0)
    {
      const double top = std::max(s0, s1);
      integral += 0.5 * top * top / (std::abs(s1 - s0));
    }
  }
  ASSERT_GT(integral, 100.0);
  const vtkIdType centre = 2 * 5 + 2;
  ASSERT_EQ(Layer(out, "hit.surface")->GetTuple1(centre), 0.0);
  const double expected = 0.6 * 0.7 * a * integral;
  EXPECT_NEAR(Layer(out, "emission")->GetComponent(centre, 0), expected, 1e-4 * expected);
}
