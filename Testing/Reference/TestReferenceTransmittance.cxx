// Attenuation of the reference (eq 7 made step-independent, DESIGN 1.4): Beer-Lambert through a
// slab of known sigma, including a stiff one, and a non-constant sigma against quadrature.
#include "mcvTestScene.h"

#include "vtkMCVolumeScene.h"
#include "vtkPiecewiseFunction.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mcvtest;

TEST(ReferenceTransmittance, ConstantTauIsBeerLambertInsideTheBoxOnly)
{
  // A 33^3 uniform box spans [-16, 16]^3. A segment from -40 to +40 along x crosses 32 units.
  auto box = Phantom(vtkMCVolumePhantomSource::UNIFORM, 33);
  vtkNew<vtkMCVolumeReferenceRenderer> r;
  r->SetInputConnection(box->GetOutputPort());
  r->GetScene()->GetSettings()->SetTransmittance(0.99);
  r->GetScene()->GetSettings()->SetAttenuationUnitDistance(2.0);
  const double a[3] = { -40.0, 3.0, -2.0 }, b[3] = { 40.0, 3.0, -2.0 };
  const double sigma = -std::log(0.99) / 2.0;
  EXPECT_NEAR(r->ComputeOpticalDepth(a, b), sigma * 32.0, 1e-12);
  const double inside[3] = { 5.0, 3.0, -2.0 };
  EXPECT_NEAR(r->ComputeOpticalDepth(inside, b), sigma * 11.0, 1e-12);
}

TEST(ReferenceTransmittance, TransferFunctionSlabIncludingStiff)
{
  auto box = Phantom(vtkMCVolumePhantomSource::UNIFORM, 33);
  vtkNew<vtkMCVolumeReferenceRenderer> r;
  r->SetInputConnection(box->GetOutputPort());
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  const double a[3] = { -16.0, -16.0, -16.0 }, b[3] = { 16.0, 16.0, 16.0 };
  const double length = 32.0 * std::sqrt(3.0);
  // alpha = 0.5 per unit distance 2: sigma = ln 2 / 2; and a stiff medium, alpha = 1 - 1e-6 per
  // 0.01 units: sigma = 1381.6 per unit, optical depth 7.7e4 over the diagonal (sigma * step of
  // any march >> 1): the integral stays exact, the transmittance underflows to 0, never NaN.
  for (auto [alpha, unit] : { std::pair<double, double>{ 0.5, 2.0 }, { 1.0 - 1e-6, 0.01 } })
  {
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, alpha);
    opacity->AddPoint(2.0, alpha);
    s->SetScalarOpacity(opacity);
    s->SetAttenuationUnitDistance(unit);
    const double sigma = -std::log1p(-alpha) / unit;
    const double depth = r->ComputeOpticalDepth(a, b);
    EXPECT_NEAR(depth / (sigma * length), 1.0, 1e-9) << "alpha " << alpha;
    EXPECT_TRUE(std::isfinite(std::exp(-depth)));
  }
}

TEST(ReferenceTransmittance, NonConstantSigmaMatchesQuadrature)
{
  // Plane phantom s = -z on [-16, 16]: along z the optical depth is the integral of sigma(s) ds
  // over s in [-16, 16], with a piecewise-linear opacity whose sigma is strongly non-linear.
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  vtkNew<vtkMCVolumeReferenceRenderer> r;
  r->SetInputConnection(plane->GetOutputPort());
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-16.0, 0.0);
  opacity->AddPoint(0.0, 0.9);
  opacity->AddPoint(16.0, 0.2);
  s->SetScalarOpacity(opacity);
  s->SetAttenuationUnitDistance(1.5);
  double expected = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
  {
    expected += s->Extinction(-16.0 + 32.0 * (i + 0.5) / n) * 32.0 / n;
  }
  const double a[3] = { 1.3, -2.1, -30.0 }, b[3] = { 1.3, -2.1, 30.0 };
  EXPECT_NEAR(r->ComputeOpticalDepth(a, b) / expected, 1.0, 1e-4);
}
