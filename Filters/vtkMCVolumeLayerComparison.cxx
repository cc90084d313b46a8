#include "vtkMCVolumeLayerComparison.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkMCVolumeLayerComparison);

void vtkMCVolumeLayerComparison::SetTestData(vtkImageData* image)
{
  this->Test = image;
  this->Modified();
}

void vtkMCVolumeLayerComparison::SetBaselineData(vtkImageData* image)
{
  this->Baseline = image;
  this->Modified();
}

bool vtkMCVolumeLayerComparison::Compare()
{
  std::ostringstream report;
  this->FailedLayers = 0;
  auto fail = [&](const std::string& line) {
    report << line << "\n";
    ++this->FailedLayers;
  };
  if (!this->Test || !this->Baseline)
  {
    fail("comparison: a test and a baseline layer set are both needed");
    this->Report = report.str();
    return false;
  }
  int dt[3], db[3];
  this->Test->GetDimensions(dt);
  this->Baseline->GetDimensions(db);
  if (dt[0] != db[0] || dt[1] != db[1] || dt[2] != db[2])
  {
    fail("size: test " + std::to_string(dt[0]) + "x" + std::to_string(dt[1]) + ", baseline " +
      std::to_string(db[0]) + "x" + std::to_string(db[1]));
    this->Report = report.str();
    return false;
  }
  vtkPointData* tp = this->Test->GetPointData();
  vtkPointData* bp = this->Baseline->GetPointData();
  const vtkIdType n = this->Baseline->GetNumberOfPoints();
  // Silhouette pixels: the surface hit differs.
  std::vector<bool> silhouette(n, false);
  vtkIdType silhouettes = 0;
  vtkDataArray* ts = tp->GetArray("hit.surface");
  vtkDataArray* bs = bp->GetArray("hit.surface");
  if (ts && bs)
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      silhouette[i] = ts->GetComponent(i, 0) != bs->GetComponent(i, 0);
      silhouettes += silhouette[i];
    }
  }
  const double allowedMismatch = this->MismatchFraction * n;
  char line[512];
  std::snprintf(line, sizeof(line), "silhouette: %lld of %lld pixels hit another surface%s",
    static_cast<long long>(silhouettes), static_cast<long long>(n),
    silhouettes > allowedMismatch ? " -- FAILED" : "");
  if (silhouettes > allowedMismatch)
  {
    fail(line);
  }
  else
  {
    report << line << "\n";
  }
  for (int a = 0; a < bp->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* b = bp->GetArray(a);
    if (!b || !b->GetName())
    {
      continue;
    }
    const std::string name = b->GetName();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".var") == 0)
    {
      continue;
    }
    vtkDataArray* t = tp->GetArray(name.c_str());
    if (!t || t->GetNumberOfComponents() != b->GetNumberOfComponents())
    {
      fail(name + ": missing from the test or with another component count -- FAILED");
      continue;
    }
    const int nc = b->GetNumberOfComponents();
    vtkDataArray* tv = tp->GetArray((name + ".var").c_str());
    vtkDataArray* bv = bp->GetArray((name + ".var").c_str());
    double scale = 0.0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      for (int c = 0; c < nc; ++c)
      {
        scale = std::max(scale, std::abs(b->GetComponent(i, c)));
      }
    }
    double sumSquares = 0.0, worst = 0.0;
    vtkIdType bad = 0, values = 0;
    const bool monteCarlo = tv && bv && tv->GetNumberOfComponents() >= std::min(nc, 3);
    // Variances estimated from a few samples per pixel are themselves noisy (with 4 samples
    // their relative spread is 80 %), and a pixel whose samples happen to agree would give a
    // huge z: a quarter of the layer's mean variance floors every pixel's.
    double varianceFloor = 0.0;
    if (monteCarlo)
    {
      double sum = 0.0;
      vtkIdType count = 0;
      for (vtkIdType i = 0; i < n; ++i)
      {
        for (int c = 0; !silhouette[i] && c < std::min(nc, tv->GetNumberOfComponents()); ++c)
        {
          sum += tv->GetComponent(i, c) + bv->GetComponent(i, c);
          ++count;
        }
      }
      varianceFloor = count ? 0.25 * sum / count : 0.0;
    }
    // Per-pixel signed z averaged over the channels, for the bias test.
    double zSum = 0.0, zSquares = 0.0;
    vtkIdType zPixels = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (monteCarlo && silhouette[i])
      {
        continue;
      }
      double pixelZ = 0.0;
      int pixelChannels = 0;
      for (int c = 0; c < nc; ++c)
      {
        const double x = t->GetComponent(i, c), y = b->GetComponent(i, c);
        const double d = x - y;
        sumSquares += d * d;
        ++values;
        if (!std::isfinite(x))
        {
          ++bad;
          worst = HUGE_VAL;
          continue;
        }
        const double pixelVariance =
          monteCarlo && c < tv->GetNumberOfComponents() ? tv->GetComponent(i, c) + bv->GetComponent(i, c) : 0.0;
        // Where both variances vanish the two values are deterministic (a delta lobe, AO
        // exactly 1, a background): they are held to the deterministic tolerance.
        if (monteCarlo && c < tv->GetNumberOfComponents() && pixelVariance > 0.0)
        {
          const double var = std::max(pixelVariance, varianceFloor);
          const double floor = 1e-7 * std::max(1.0, scale);
          const double z = d / std::sqrt(var + floor * floor);
          worst = std::max(worst, std::abs(z));
          bad += std::abs(z) > this->ZLimit;
          pixelZ += z;
          ++pixelChannels;
        }
        else
        {
          const double e = std::abs(d) / std::max(1.0, scale);
          worst = std::max(worst, e);
          bad += e > this->AbsoluteTolerance;
        }
      }
      if (pixelChannels > 0)
      {
        pixelZ /= pixelChannels;
        zSum += pixelZ;
        zSquares += pixelZ * pixelZ;
        ++zPixels;
      }
    }
    // Bias: the t statistic of the per-pixel mean z, self-normalised so that correlated channels
    // and imperfect variance estimates do not inflate it. A shift far below the per-pixel noise
    // but shared by many pixels shows here.
    // It needs enough pixels with a variance to estimate the spread of their z (30, the usual
    // rule for a t statistic); with fewer, only the per-pixel test applies.
    double bias = 0.0;
    if (zPixels >= 30)
    {
      const double mean = zSum / zPixels;
      const double sd = std::sqrt(std::max(0.0, (zSquares - zSum * mean) / (zPixels - 1)));
      bias = sd > 0.0 ? mean / (sd / std::sqrt(static_cast<double>(zPixels))) : (mean == 0.0 ? 0.0 : HUGE_VAL);
    }
    const double rmse = values ? std::sqrt(sumSquares / values) : 0.0;
    const double limit = (monteCarlo ? this->OutlierFraction : this->MismatchFraction) * values;
    const bool biased = monteCarlo && std::abs(bias) > this->BiasLimit;
    const bool failed = bad > limit || biased;
    if (monteCarlo)
    {
      std::snprintf(line, sizeof(line),
        "%s: z-test, max |z| %.3g, %lld of %lld values beyond, bias t %.3g, rmse %.3g%s",
        name.c_str(), worst, static_cast<long long>(bad), static_cast<long long>(values), bias, rmse,
        failed ? " -- FAILED" : "");
    }
    else
    {
      std::snprintf(line, sizeof(line),
        "%s: tolerance, max rel. error %.3g, %lld of %lld values beyond, rmse %.3g%s", name.c_str(),
        worst, static_cast<long long>(bad), static_cast<long long>(values), rmse,
        failed ? " -- FAILED" : "");
    }
    if (failed)
    {
      fail(line);
    }
    else
    {
      report << line << "\n";
    }
  }
  this->Report = report.str();
  return this->FailedLayers == 0;
}

void vtkMCVolumeLayerComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ZLimit: " << this->ZLimit << "\n";
  os << indent << "OutlierFraction: " << this->OutlierFraction << "\n";
  os << indent << "AbsoluteTolerance: " << this->AbsoluteTolerance << "\n";
  os << indent << "MismatchFraction: " << this->MismatchFraction << "\n";
  os << indent << "BiasLimit: " << this->BiasLimit << "\n";
  os << indent << "FailedLayers: " << this->FailedLayers << "\n";
}
