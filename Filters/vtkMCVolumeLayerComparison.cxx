#include "vtkMCVolumeLayerComparison.h"

#include "mcvLayerTable.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

vtkStandardNewMacro(vtkMCVolumeLayerComparison);

namespace
{
bool SameSize(vtkImageData* a, vtkImageData* b)
{
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  return da[0] == db[0] && da[1] == db[1] && da[2] == db[2];
}

// The figures of one layer: values beyond their tolerance, the worst |z| or relative error, the
// bias of the per-pixel mean z (a t statistic) and the RMSE.
struct LayerFigures
{
  vtkIdType Bad = 0, Values = 0;
  double Worst = 0.0, SumSquares = 0.0;
  double ZSum = 0.0, ZSquares = 0.0;
  vtkIdType ZPixels = 0;

  // Self-normalised, so that correlated channels and imperfect variance estimates do not inflate
  // it: a shift far below the per-pixel noise but shared by many pixels shows here. It needs
  // enough pixels with a variance to estimate the spread of their z (30, the usual rule for a t
  // statistic); with fewer, only the per-pixel test applies.
  double Bias() const
  {
    if (this->ZPixels < 30)
    {
      return 0.0;
    }
    const double mean = this->ZSum / this->ZPixels;
    const double sd =
      std::sqrt(std::max(0.0, (this->ZSquares - this->ZSum * mean) / (this->ZPixels - 1)));
    return sd > 0.0 ? mean / (sd / std::sqrt(static_cast<double>(this->ZPixels)))
                    : (mean == 0.0 ? 0.0 : HUGE_VAL);
  }
  double RMSE() const { return this->Values ? std::sqrt(this->SumSquares / this->Values) : 0.0; }
};

double LargestMagnitude(vtkDataArray* a)
{
  double scale = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      scale = std::max(scale, std::abs(a->GetComponent(i, c)));
    }
  }
  return scale;
}

// Variances estimated from a few samples per pixel are themselves noisy (with 4 samples their
// relative spread is 80 %), and a pixel whose samples happen to agree would give a huge z: a
// quarter of the layer's mean variance floors every pixel's.
double VarianceFloor(vtkDataArray* tv, vtkDataArray* bv, const std::vector<bool>& silhouette)
{
  double sum = 0.0;
  vtkIdType count = 0;
  for (vtkIdType i = 0; i < tv->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; !silhouette[i] && c < tv->GetNumberOfComponents(); ++c)
    {
      sum += tv->GetComponent(i, c) + bv->GetComponent(i, c);
      ++count;
    }
  }
  return count ? 0.25 * sum / count : 0.0;
}

// Per value: a z-score against the two variances where the values have one, else the relative
// difference against the deterministic tolerance; per pixel, the mean z for the bias test.
// Monte-Carlo values of silhouette pixels are left out. tv and bv are null for a deterministic
// layer.
LayerFigures Measure(vtkDataArray* t, vtkDataArray* b, vtkDataArray* tv, vtkDataArray* bv,
  const std::vector<bool>& silhouette, double zLimit, double tolerance)
{
  const bool monteCarlo = tv != nullptr;
  const int nc = b->GetNumberOfComponents();
  const int varianceChannels = monteCarlo ? tv->GetNumberOfComponents() : 0;
  const double scale = LargestMagnitude(b);
  const double varianceFloor = monteCarlo ? VarianceFloor(tv, bv, silhouette) : 0.0;
  LayerFigures f;
  for (vtkIdType i = 0; i < b->GetNumberOfTuples(); ++i)
  {
    if (monteCarlo && silhouette[i])
    {
      continue;
    }
    double pixelZ = 0.0;
    int pixelChannels = 0;
    for (int c = 0; c < nc; ++c)
    {
      const double x = t->GetComponent(i, c), d = x - b->GetComponent(i, c);
      f.SumSquares += d * d;
      ++f.Values;
      if (!std::isfinite(x))
      {
        ++f.Bad;
        f.Worst = HUGE_VAL;
        continue;
      }
      const double pixelVariance =
        c < varianceChannels ? tv->GetComponent(i, c) + bv->GetComponent(i, c) : 0.0;
      // Where both variances vanish the two values are deterministic (a delta lobe, AO exactly
      // 1, a background): they are held to the deterministic tolerance.
      if (pixelVariance > 0.0)
      {
        const double floor = 1e-7 * std::max(1.0, scale);
        const double z = d / std::sqrt(std::max(pixelVariance, varianceFloor) + floor * floor);
        f.Worst = std::max(f.Worst, std::abs(z));
        f.Bad += std::abs(z) > zLimit;
        pixelZ += z;
        ++pixelChannels;
      }
      else
      {
        const double e = std::abs(d) / std::max(1.0, scale);
        f.Worst = std::max(f.Worst, e);
        f.Bad += e > tolerance;
      }
    }
    if (pixelChannels > 0)
    {
      pixelZ /= pixelChannels;
      f.ZSum += pixelZ;
      f.ZSquares += pixelZ * pixelZ;
      ++f.ZPixels;
    }
  }
  return f;
}

double Quantile(const std::vector<double>& sorted, double q)
{
  if (sorted.empty())
  {
    return 0.0;
  }
  const double clamped = std::clamp(q, 0.0, 1.0);
  return sorted[std::min(sorted.size() - 1, static_cast<size_t>(clamped * sorted.size()))];
}
} // namespace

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

std::vector<bool> vtkMCVolumeLayerComparison::Silhouettes(vtkIdType& count)
{
  const vtkIdType n = this->Baseline->GetNumberOfPoints();
  std::vector<bool> silhouette(n, false);
  count = 0;
  vtkDataArray* ts = this->Test->GetPointData()->GetArray(mcv::Name(mcv::Layer::HitSurface));
  vtkDataArray* bs = this->Baseline->GetPointData()->GetArray(mcv::Name(mcv::Layer::HitSurface));
  for (vtkIdType i = 0; ts && bs && i < n; ++i)
  {
    silhouette[i] = ts->GetComponent(i, 0) != bs->GetComponent(i, 0);
    count += silhouette[i];
  }
  return silhouette;
}

bool vtkMCVolumeLayerComparison::CompareLayer(
  const std::string& name, const std::vector<bool>& silhouette, std::string& line)
{
  vtkPointData* tp = this->Test->GetPointData();
  vtkPointData* bp = this->Baseline->GetPointData();
  vtkDataArray* b = bp->GetArray(name.c_str());
  vtkDataArray* t = tp->GetArray(name.c_str());
  if (!t || t->GetNumberOfComponents() != b->GetNumberOfComponents())
  {
    line = name + ": missing from the test or with another component count -- FAILED";
    return false;
  }
  const int nc = b->GetNumberOfComponents();
  // A denoised layer (X.denoised) is judged by its raw layer's variance: more than its own
  // noise, so the z-test is lenient, while the bias test still catches a changed picture.
  const std::string denoised = ".denoised";
  const bool isDenoised = name.size() > denoised.size() &&
    name.compare(name.size() - denoised.size(), denoised.size(), denoised) == 0;
  const std::string variance =
    (isDenoised ? name.substr(0, name.size() - denoised.size()) : name) + ".var";
  vtkDataArray* tv = tp->GetArray(variance.c_str());
  vtkDataArray* bv = bp->GetArray(variance.c_str());
  const bool monteCarlo = tv && bv && tv->GetNumberOfComponents() >= std::min(nc, 3);
  if (isDenoised && !monteCarlo)
  {
    line = name + ": not compared (no raw variance to judge a denoised layer by)";
    return true;
  }
  const LayerFigures f = Measure(t, b, monteCarlo ? tv : nullptr, monteCarlo ? bv : nullptr,
    silhouette, this->ZLimit, this->AbsoluteTolerance);
  const double bias = f.Bias();
  const double limit = (monteCarlo ? this->OutlierFraction : this->MismatchFraction) * f.Values;
  // A bias counts when it is significant and not negligible: a shift of a thousandth of the
  // per-pixel noise (float rounding that moves every pixel alike) is no regression.
  const double meanZ = f.ZPixels ? f.ZSum / f.ZPixels : 0.0;
  const bool biased = monteCarlo && std::abs(bias) > this->BiasLimit && std::abs(meanZ) > 1e-3;
  const bool failed = f.Bad > limit || biased;
  char text[512];
  if (monteCarlo)
  {
    std::snprintf(text, sizeof(text),
      "%s: z-test, max |z| %.3g, %lld of %lld values beyond, bias t %.3g, rmse %.3g%s",
      name.c_str(), f.Worst, static_cast<long long>(f.Bad), static_cast<long long>(f.Values), bias,
      f.RMSE(), failed ? " -- FAILED" : "");
  }
  else
  {
    std::snprintf(text, sizeof(text),
      "%s: tolerance, max rel. error %.3g, %lld of %lld values beyond, rmse %.3g%s", name.c_str(),
      f.Worst, static_cast<long long>(f.Bad), static_cast<long long>(f.Values), f.RMSE(),
      failed ? " -- FAILED" : "");
  }
  line = text;
  return !failed;
}

// Adaptive sampling picks each pixel's iterations by that render's own noise, so two renders
// differ pixel by pixel; the work they spent, the mean over the pixels, agrees (to the mismatch
// fraction).
bool vtkMCVolumeLayerComparison::CompareIterations(std::string& line)
{
  const char* name = mcv::Name(mcv::Layer::Iterations);
  vtkDataArray* t = this->Test->GetPointData()->GetArray(name);
  vtkDataArray* b = this->Baseline->GetPointData()->GetArray(name);
  if (!t || t->GetNumberOfTuples() != b->GetNumberOfTuples())
  {
    line = std::string(name) + ": missing from the test -- FAILED";
    return false;
  }
  double sumT = 0.0, sumB = 0.0;
  for (vtkIdType i = 0; i < b->GetNumberOfTuples(); ++i)
  {
    sumT += t->GetComponent(i, 0);
    sumB += b->GetComponent(i, 0);
  }
  const double relative = std::abs(sumT - sumB) / std::max(sumB, 1.0);
  const bool failed = relative > this->MismatchFraction;
  char text[256];
  std::snprintf(text, sizeof(text), "%s: total, test %.6g, baseline %.6g (%.3g %% apart)%s", name,
    sumT, sumB, 100.0 * relative, failed ? " -- FAILED" : "");
  line = text;
  return !failed;
}

bool vtkMCVolumeLayerComparison::Compare()
{
  std::ostringstream report;
  this->FailedLayers = 0;
  auto record = [&](bool passed, const std::string& line)
  {
    report << line << "\n";
    this->FailedLayers += !passed;
  };
  if (!this->Test || !this->Baseline || !SameSize(this->Test, this->Baseline))
  {
    int dt[3] = { 0, 0, 0 }, db[3] = { 0, 0, 0 };
    if (this->Test && this->Baseline)
    {
      this->Test->GetDimensions(dt);
      this->Baseline->GetDimensions(db);
    }
    record(false,
      this->Test && this->Baseline
        ? "size: test " + std::to_string(dt[0]) + "x" + std::to_string(dt[1]) + ", baseline " +
          std::to_string(db[0]) + "x" + std::to_string(db[1])
        : "comparison: a test and a baseline layer set are both needed");
    this->Report = report.str();
    return false;
  }
  vtkIdType silhouettes = 0;
  const std::vector<bool> silhouette = this->Silhouettes(silhouettes);
  const vtkIdType n = this->Baseline->GetNumberOfPoints();
  const bool tooMany = silhouettes > this->MismatchFraction * n;
  record(!tooMany,
    "silhouette: " + std::to_string(silhouettes) + " of " + std::to_string(n) +
      " pixels hit another surface" + (tooMany ? " -- FAILED" : ""));
  vtkPointData* bp = this->Baseline->GetPointData();
  for (int a = 0; a < bp->GetNumberOfArrays(); ++a)
  {
    const char* name = bp->GetArrayName(a);
    const std::string text = name ? name : "";
    const std::string suffix = ".var";
    if (!name ||
      (text.size() > suffix.size() &&
        text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0))
    {
      continue; // variance layers are read with their layer
    }
    std::string line;
    const bool passed = text == mcv::Name(mcv::Layer::Iterations)
      ? this->CompareIterations(line)
      : this->CompareLayer(text, silhouette, line);
    record(passed, line);
  }
  this->Report = report.str();
  return this->FailedLayers == 0;
}

bool vtkMCVolumeLayerComparison::CompareHits()
{
  this->PositionErrors.clear();
  this->NormalErrors.clear();
  this->MismatchedPixels = 0;
  auto layer = [](vtkImageData* image, mcv::Layer l)
  { return image ? image->GetPointData()->GetArray(mcv::Name(l)) : nullptr; };
  vtkDataArray* ts = layer(this->Test, mcv::Layer::HitSurface);
  vtkDataArray* bs = layer(this->Baseline, mcv::Layer::HitSurface);
  vtkDataArray* tp = layer(this->Test, mcv::Layer::HitPosition);
  vtkDataArray* bp = layer(this->Baseline, mcv::Layer::HitPosition);
  vtkDataArray* tn = layer(this->Test, mcv::Layer::HitNormal);
  vtkDataArray* bn = layer(this->Baseline, mcv::Layer::HitNormal);
  if (!ts || !bs || !tp || !bp || !tn || !bn || !SameSize(this->Test, this->Baseline))
  {
    vtkErrorMacro("CompareHits needs two layer sets of one size with hit.surface, hit.position and "
                  "hit.normal.");
    return false;
  }
  for (vtkIdType p = 0; p < bs->GetNumberOfTuples(); ++p)
  {
    const double st = ts->GetComponent(p, 0), sb = bs->GetComponent(p, 0);
    this->MismatchedPixels += st != sb;
    if (st != sb || sb < 0)
    {
      continue;
    }
    double a[3], b[3], na[3], nb[3];
    tp->GetTuple(p, a);
    bp->GetTuple(p, b);
    tn->GetTuple(p, na);
    bn->GetTuple(p, nb);
    this->PositionErrors.push_back(
      std::sqrt(vtkMath::Distance2BetweenPoints(a, b)) / this->VoxelSize);
    this->NormalErrors.push_back(
      vtkMath::DegreesFromRadians(std::acos(std::clamp(vtkMath::Dot(na, nb), -1.0, 1.0))));
  }
  std::sort(this->PositionErrors.begin(), this->PositionErrors.end());
  std::sort(this->NormalErrors.begin(), this->NormalErrors.end());
  return true;
}

double vtkMCVolumeLayerComparison::GetPositionErrorQuantile(double q)
{
  return Quantile(this->PositionErrors, q);
}

double vtkMCVolumeLayerComparison::GetPositionRMSError()
{
  double sum = 0.0;
  for (double e : this->PositionErrors)
  {
    sum += e * e;
  }
  return this->PositionErrors.empty() ? 0.0 : std::sqrt(sum / this->PositionErrors.size());
}

double vtkMCVolumeLayerComparison::GetNormalErrorQuantile(double q)
{
  return Quantile(this->NormalErrors, q);
}

void vtkMCVolumeLayerComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ZLimit: " << this->ZLimit << "\n";
  os << indent << "OutlierFraction: " << this->OutlierFraction << "\n";
  os << indent << "AbsoluteTolerance: " << this->AbsoluteTolerance << "\n";
  os << indent << "MismatchFraction: " << this->MismatchFraction << "\n";
  os << indent << "BiasLimit: " << this->BiasLimit << "\n";
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "FailedLayers: " << this->FailedLayers << "\n";
}
