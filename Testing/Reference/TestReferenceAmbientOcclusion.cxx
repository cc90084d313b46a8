// Ambient occlusion of the reference against closed forms: an open plane is unoccluded, and
// beside a concave edge the open fraction of uniform hemisphere rays is (1 + d / R) / 2.
#include "mcvTestScene.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mcvtest;

TEST(ReferenceAmbientOcclusion, OpenPlaneIsOneAndBentNormalIsTheNormal)
{
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33); // solid below z = 0
  auto camera = Camera({ 3.0, -12.0, 60.0 }, { 0, 0, 0 }, { 0, 1, 0 }, 20.0);
  auto r = Renderer(plane, camera, 40);
  r->GetScene()->AddIsosurface(Surface(0.0));
  r->GetScene()->GetSettings()->SetAmbientOcclusionRays(64);
  // Independent random directions: the spread of the mean below is theirs (Sobol' points are
  // stratified, and their mean lies far closer to n / 2: checked after).
  r->GetScene()->GetSettings()->SetSamplingSequence(vtkMCVolumeRenderSettings::SEQUENCE_RANDOM);
  r->Update();
  vtkImageData* out = r->GetOutput();
  vtkDataArray* ao = Layer(out, "ao");
  vtkDataArray* bent = Layer(out, "ao.bent");
  vtkDataArray* surface = Layer(out, "hit.surface");
  int hits = 0;
  double meanBent[3] = { 0, 0, 0 };
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    if (surface->GetTuple1(p) < 0)
    {
      continue;
    }
    ++hits;
    ASSERT_EQ(ao->GetTuple1(p), 1.0) << "pixel " << p;
    for (int c = 0; c < 3; ++c)
    {
      meanBent[c] += bent->GetComponent(p, c);
    }
  }
  ASSERT_GT(hits, 500);
  // The mean of uniform hemisphere directions is n / 2; each bent normal is the normalised mean
  // of 64 rays, whose x and y parts spread by sqrt(1/3 / 64) / 0.5 = 0.144 each, so its z part
  // averages 1 - 0.144^2 = 0.979 and the x, y parts average 0 (to 0.144 / sqrt(hits)).
  EXPECT_NEAR(meanBent[0] / hits, 0.0, 0.02);
  EXPECT_NEAR(meanBent[1] / hits, 0.0, 0.02);
  EXPECT_NEAR(meanBent[2] / hits, 0.979, 0.005);

  // Owen-scrambled Sobol' directions through the exact hemisphere warp: each pixel's 64 rays
  // stratify the hemisphere, so the bent normals' tangential parts nearly vanish.
  r->GetScene()->GetSettings()->SetSamplingSequence(vtkMCVolumeRenderSettings::SEQUENCE_SOBOL);
  r->Update();
  double sobolZ = 0.0;
  vtkImageData* sobol = r->GetOutput();
  for (vtkIdType p = 0; p < sobol->GetNumberOfPoints(); ++p)
  {
    sobolZ += Layer(sobol, "hit.surface")->GetTuple1(p) < 0
      ? 0.0
      : Layer(sobol, "ao.bent")->GetComponent(p, 2);
  }
  EXPECT_GT(sobolZ / hits, 0.995);
}

TEST(ReferenceAmbientOcclusion, ConcaveEdgeMatchesClosedForm)
{
  // Solid where x <= 0 or z <= 0: a floor z = 0 meeting a wall x = 0. From a floor point at
  // distance d from the wall, a uniform hemisphere ray is blocked when it reaches the wall
  // within R, i.e. when w_x < -d / R; w_x is uniform on [-1, 1] over the hemisphere
  // (Archimedes), so the open fraction is (1 + d / R) / 2 for d < R and 1 beyond.
  auto corner = Phantom(vtkMCVolumePhantomSource::CORNER, 49); // [-24, 24]^3
  auto camera = Camera({ 12.0, 0.0, 80.0 }, { 12.0, 0.0, 0.0 }, { 0, 1, 0 }, 30.0, 12.0);
  auto r = Renderer(corner, camera, 48);
  r->GetScene()->AddIsosurface(Surface(0.0));
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetAmbientOcclusionRays(1024);
  s->SetAmbientOcclusionSteps(8);
  s->SetAmbientOcclusionStepSize(2.0); // R = 16 voxels
  const double R = 16.0;
  r->Update();
  vtkImageData* out = r->GetOutput();
  vtkDataArray* ao = Layer(out, "ao");
  vtkDataArray* aoVar = Layer(out, "ao.var");
  vtkDataArray* bent = Layer(out, "ao.bent");
  vtkDataArray* position = Layer(out, "hit.position");
  int checked = 0, outliers = 0;
  double worstZ = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    double x[3];
    position->GetTuple(p, x);
    const double d = x[0];
    // Away from the crease's own cell and from the box's far faces.
    if (std::abs(x[2]) > 1e-6 || d < 1.5 || d > 22.0 || std::abs(x[1]) > 20.0)
    {
      continue;
    }
    ++checked;
    const double expected = d < R ? 0.5 * (1.0 + d / R) : 1.0;
    const double sigma = std::sqrt(std::max(expected * (1 - expected), 1e-12) / 1024.0);
    const double z = std::abs(ao->GetTuple1(p) - expected) / sigma;
    worstZ = std::max(worstZ, z);
    outliers += z > 4.0;
    if (d < 0.8 * R)
    {
      // Bent normal leans away from the wall.
      EXPECT_GT(bent->GetComponent(p, 0), 0.05) << "d = " << d;
    }
    // The stored variance of the mean is the Bernoulli one of the measured fraction, p (1 - p) /
    // (n - 1), up to float storage.
    const double measured = ao->GetTuple1(p);
    EXPECT_NEAR(aoVar->GetTuple1(p), measured * (1 - measured) / 1023.0, 1e-6 * measured + 1e-9);
  }
  ASSERT_GT(checked, 300);
  // A 4-sigma excursion has probability 6e-5 per pixel.
  EXPECT_LE(outliers, 1) << "worst z " << worstZ;
}
