#include "mcvEnvironmentDistribution.h"

#include "mcvShading.h"
#include "vtkMCVolumeEnvironment.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mcv
{
namespace
{
// Largest i in [0, n) with cdf[i] <= u, by bisection; cdf[0] = 0 <= u < cdf[n] = 1. The GPU's
// mcvEnvironmentCell() runs the same search.
int FindCell(const float* cdf, int n, float u)
{
  int lo = 0, hi = n;
  while (hi - lo > 1)
  {
    const int mid = (lo + hi) / 2;
    if (cdf[mid] <= u)
    {
      lo = mid;
    }
    else
    {
      hi = mid;
    }
  }
  return lo;
}

// Normalised running sums of f: cdf[0] = 0, cdf[n] = 1 exactly; returns the sum. A row of zeros
// gets a uniform cdf (it is never chosen: its marginal mass is 0).
double AccumulateCdf(const double* f, int n, float* cdf)
{
  double sum = 0.0;
  cdf[0] = 0.0f;
  for (int i = 0; i < n; ++i)
  {
    sum += f[i];
  }
  double running = 0.0;
  for (int i = 1; i < n; ++i)
  {
    running += f[i - 1];
    cdf[i] = sum > 0.0 ? static_cast<float>(running / sum) : static_cast<float>(i) / n;
  }
  cdf[n] = 1.0f;
  return sum;
}

// The mean over cell (x, y) of the bilinear lookup between texel centres (u wraps, v clamps): per
// axis the weights 1/8, 3/4, 1/8 of the texel and its neighbours. It is > 0 wherever the lookup
// is anywhere inside the cell, so the density covers everything the renderers can see.
double CellRadiance(const std::vector<double>& luminance, int w, int h, int x, int y)
{
  static const double weight[3] = { 0.125, 0.75, 0.125 };
  double sum = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
  {
    const int yy = std::clamp(y + dy, 0, h - 1);
    for (int dx = -1; dx <= 1; ++dx)
    {
      const int xx = ((x + dx) % w + w) % w;
      sum += weight[dy + 1] * weight[dx + 1] * luminance[static_cast<size_t>(yy) * w + xx];
    }
  }
  return sum;
}
} // namespace

bool EnvironmentDistribution::Build(
  vtkMCVolumeEnvironment* environment, bool compensate, std::string& why)
{
  int size[2] = { 0, 0 };
  std::vector<float> rgb;
  if (!environment)
  {
    why = "no environment to sample";
    return false;
  }
  if (!environment->GetEquirectangularTexels(size, rgb))
  {
    // The sky and a constant have no image: tabulate their radiance at cell centres.
    const bool sky = environment->GetMode() == vtkMCVolumeEnvironment::SKY;
    size[0] = sky ? kSkyTableWidth : 1;
    size[1] = sky ? kSkyTableWidth / 2 : 1;
    rgb.resize(static_cast<size_t>(size[0]) * size[1] * 3);
    const double* c = environment->GetConstantColor();
    for (int y = 0; y < size[1]; ++y)
    {
      for (int x = 0; x < size[0]; ++x)
      {
        const vec3 d = mcvEquirectToDirection(
          vec2((x + 0.5f) / static_cast<float>(size[0]), (y + 0.5f) / static_cast<float>(size[1])),
          0.0f);
        const vec3 value = sky ? mcvSkyRadiance(d) : vec3(c[0], c[1], c[2]);
        float* out = &rgb[(static_cast<size_t>(y) * size[0] + x) * 3];
        out[0] = value.x;
        out[1] = value.y;
        out[2] = value.z;
      }
    }
  }
  this->Build(size[0], size[1], rgb, compensate);
  return true;
}

void EnvironmentDistribution::Build(
  int width, int height, const std::vector<float>& rgb, bool compensate)
{
  this->W = width;
  this->H = height;
  const size_t cells = static_cast<size_t>(width) * height;
  std::vector<double> luminance(cells), f(cells);
  for (size_t i = 0; i < cells; ++i)
  {
    // The channels' mean: positive wherever any channel is.
    luminance[i] = (std::max(0.0f, rgb[3 * i]) + std::max(0.0f, rgb[3 * i + 1]) +
                     std::max(0.0f, rgb[3 * i + 2])) /
      3.0;
  }
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      f[static_cast<size_t>(y) * width + x] = CellRadiance(luminance, width, height, x, y);
    }
  }
  const double mean = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(cells);
  for (double& value : f)
  {
    value = compensate ? std::max(0.0, value - mean)
                       : std::max(value, static_cast<double>(kEnvironmentDensityFloor) * mean);
  }
  if (std::all_of(f.begin(), f.end(), [](double value) { return value <= 0.0; }))
  {
    std::fill(f.begin(), f.end(), 1.0); // an all-black (or uniform, compensated) map
  }
  // Radiance times sin(theta) at the row's centre is the density over (u, v) up to a constant.
  std::vector<double> rowMass(height);
  this->Conditional.assign(static_cast<size_t>(width + 1) * height, 0.0f);
  for (int y = 0; y < height; ++y)
  {
    const double sinTheta = std::sin(MCV_PI * (y + 0.5) / height);
    double* row = &f[static_cast<size_t>(y) * width];
    for (int x = 0; x < width; ++x)
    {
      row[x] *= sinTheta;
    }
    rowMass[y] =
      AccumulateCdf(row, width, &this->Conditional[static_cast<size_t>(y) * (width + 1)]);
  }
  this->Marginal.assign(static_cast<size_t>(height) + 1, 0.0f);
  const double total = AccumulateCdf(rowMass.data(), height, this->Marginal.data());
  // The sampler's density over [0, 1]^2 is f / (mean of f).
  this->Density.resize(cells);
  for (size_t i = 0; i < cells; ++i)
  {
    this->Density[i] = static_cast<float>(f[i] * static_cast<double>(cells) / total);
  }
}

glm::vec3 EnvironmentDistribution::Sample(glm::vec2 u, float rotation, float& pdf) const
{
  const int row = FindCell(this->Marginal.data(), this->H, u.y);
  const float v = mcvCdfCellOffset(u.y, this->Marginal[row], this->Marginal[row + 1], row, this->H);
  const float* cdf = &this->Conditional[static_cast<size_t>(row) * (this->W + 1)];
  const int column = FindCell(cdf, this->W, u.x);
  const float x = mcvCdfCellOffset(u.x, cdf[column], cdf[column + 1], column, this->W);
  pdf = mcvEquirectSolidAnglePdf(
    this->Density[static_cast<size_t>(row) * this->W + column], std::sin(MCV_PI * v));
  return mcvEquirectToDirection(vec2(x, v), rotation);
}

float EnvironmentDistribution::Pdf(glm::vec3 w, float rotation) const
{
  const ivec2 cell = mcvEquirectCell(mcvDirectionToEquirect(w, rotation), ivec2(this->W, this->H));
  const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - w.z * w.z));
  return mcvEquirectSolidAnglePdf(
    this->Density[static_cast<size_t>(cell.y) * this->W + cell.x], sinTheta);
}

std::vector<float> EnvironmentDistribution::Texels() const
{
  const int tw = this->TableWidth();
  std::vector<float> texels(static_cast<size_t>(tw) * (this->H + 1) * 2, 0.0f);
  auto at = [&](int x, int y) { return &texels[(static_cast<size_t>(y) * tw + x) * 2]; };
  for (int y = 0; y < this->H; ++y)
  {
    for (int x = 0; x <= this->W; ++x)
    {
      at(x, y)[0] = this->Conditional[static_cast<size_t>(y) * (this->W + 1) + x];
      at(x, y)[1] = x < this->W ? this->Density[static_cast<size_t>(y) * this->W + x] : 0.0f;
    }
  }
  for (int y = 0; y <= this->H; ++y)
  {
    at(y, this->H)[0] = this->Marginal[y];
  }
  return texels;
}
} // namespace mcv
