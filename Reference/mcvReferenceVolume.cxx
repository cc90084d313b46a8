#include "mcvReferenceVolume.h"

#include "vtkMCVolumeRenderSettings.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcvref
{
namespace
{
const double kInfinity = std::numeric_limits<double>::infinity();

// The cubic f(tau) = A tau^3 + B tau^2 + C tau + D that the trilinear interpolant of the cell
// corners c[i + 2j + 4k] takes along p(tau) = p0 + tau d (cell-local p0). Each corner weight is a
// product of three linear factors (1 - x or x), expanded here term by term.
struct CellCubic
{
  double A = 0, B = 0, C = 0, D = 0;
  CellCubic() = default;
  CellCubic(const double c[8], const dvec3& p0, const dvec3& d)
  {
    for (int corner = 0; corner < 8; ++corner)
    {
      const bool i = corner & 1, j = corner & 2, k = corner & 4;
      const double ax = i ? p0.x : 1.0 - p0.x, bx = i ? d.x : -d.x;
      const double ay = j ? p0.y : 1.0 - p0.y, by = j ? d.y : -d.y;
      const double az = k ? p0.z : 1.0 - p0.z, bz = k ? d.z : -d.z;
      D += c[corner] * ax * ay * az;
      C += c[corner] * (bx * ay * az + ax * by * az + ax * ay * bz);
      B += c[corner] * (bx * by * az + bx * ay * bz + ax * by * bz);
      A += c[corner] * bx * by * bz;
    }
  }
  double operator()(double tau) const { return D + tau * (C + tau * (B + tau * A)); }
};

// Real roots of a x^2 + b x + c = 0 without cancellation (Numerical Recipes' q form).
int SolveQuadratic(double a, double b, double c, double roots[2])
{
  if (a == 0.0)
  {
    if (b == 0.0)
    {
      return 0;
    }
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0)
  {
    return 0;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0)
  {
    roots[0] = 0.0;
    return 1;
  }
  roots[0] = q / a;
  roots[1] = c / q;
  if (roots[0] > roots[1])
  {
    std::swap(roots[0], roots[1]);
  }
  return 2;
}

// First tau in [0, length] where inside-ness, (f(tau) >= iso - eps), differs from `inside`, the
// state the ray carries into the cell, or -1. The cubic is split at its critical points into
// monotone pieces; each piece changes state at most once, and bisection brackets that change to
// double precision. eps (1e-12 of the values' scale) absorbs the rounding of the cubic's
// coefficients, so that a surface lying exactly on a cell face (voxels equal to the isovalue) is
// found in the cell the ray leaves, whatever side of zero the rounding falls on.
double FirstStateChange(const CellCubic& f, double iso, double scale, double length, bool inside)
{
  const double threshold = iso - 1e-12 * scale;
  if ((f(0.0) >= threshold) != inside)
  {
    return 0.0;
  }
  double breaks[3];
  int count = 0;
  double roots[2];
  const int n = SolveQuadratic(3.0 * f.A, 2.0 * f.B, f.C, roots);
  for (int r = 0; r < n; ++r)
  {
    if (roots[r] > 0.0 && roots[r] < length)
    {
      breaks[count++] = roots[r];
    }
  }
  std::sort(breaks, breaks + count);
  breaks[count++] = length;
  double a = 0.0;
  for (int b = 0; b < count; ++b)
  {
    if ((f(breaks[b]) >= threshold) != inside)
    {
      // To the last bit, whatever the world's scale: an absolute width (1e-15 below a unit)
      // stopped a scan of 1e-12-unit voxels at 1e-3 voxel, near the secondary rays' offset (its
      // AO came out 0.94 against 0.99, Stability.WorldScaleAndPosition).
      double lo = a, hi = breaks[b];
      for (int it = 0; it < 200; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi))
        {
          break;
        }
        ((f(mid) >= threshold) == inside ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    a = breaks[b];
  }
  return -1.0;
}

// Amanatides-Woo traversal of the unit cells [lo, hi) that a ray crosses from parameter t0 to t1:
// each Next() gives one cell and the parameter interval the ray spends in it.
class CellWalk
{
public:
  CellWalk(const Ray& ray, double t0, double t1, const int lo[3], const int hi[3])
    : T(t0)
    , TEnd(t1)
  {
    const dvec3 start = ray.Origin + t0 * ray.Direction;
    for (int a = 0; a < 3; ++a)
    {
      this->Lo[a] = lo[a];
      this->Hi[a] = hi[a];
      this->Cell[a] = std::clamp(static_cast<int>(std::floor(start[a])), lo[a], hi[a] - 1);
      const double d = ray.Direction[a];
      this->Step[a] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
      this->NextT[a] = d > 0.0 ? (this->Cell[a] + 1 - ray.Origin[a]) / d
                               : (d < 0.0 ? (this->Cell[a] - ray.Origin[a]) / d : kInfinity);
      this->Delta[a] = d != 0.0 ? std::abs(1.0 / d) : kInfinity;
    }
  }

  // The next cell and its interval [tEnter, tExit]; false once the ray has left [lo, hi) or
  // reached t1.
  bool Next(int cell[3], double& tEnter, double& tExit)
  {
    if (this->Done || !(this->T < this->TEnd))
    {
      return false;
    }
    const int axis = this->NextT[0] < this->NextT[1] ? (this->NextT[0] < this->NextT[2] ? 0 : 2)
                                                     : (this->NextT[1] < this->NextT[2] ? 1 : 2);
    tEnter = this->T;
    tExit = std::min(std::max(this->NextT[axis], this->T), this->TEnd);
    std::copy(this->Cell, this->Cell + 3, cell);
    this->T = tExit;
    this->Cell[axis] += this->Step[axis];
    this->NextT[axis] += this->Delta[axis];
    this->Done = tExit >= this->TEnd || this->Cell[axis] < this->Lo[axis] ||
      this->Cell[axis] >= this->Hi[axis];
    return true;
  }

private:
  int Cell[3], Step[3], Lo[3], Hi[3];
  double NextT[3], Delta[3];
  double T, TEnd;
  bool Done = false;
};

} // namespace

Ray ReferenceVolume::WorldToIndexRay(const dvec3& origin, const dvec3& direction) const
{
  return Ray{ this->InverseLinear * (origin - this->Offset), this->InverseLinear * direction };
}

void ReferenceVolume::Corners(const int cell[3], double c[8]) const
{
  for (int corner = 0; corner < 8; ++corner)
  {
    c[corner] = this->Voxel(
      cell[0] + (corner & 1), cell[1] + ((corner >> 1) & 1), cell[2] + ((corner >> 2) & 1));
  }
}

double ReferenceVolume::Sample(const dvec3& p) const
{
  double f[3];
  int i0[3];
  for (int a = 0; a < 3; ++a)
  {
    const double x = std::clamp(p[a], 0.0, this->Dims[a] - 1.0);
    i0[a] = std::min(static_cast<int>(x), this->Dims[a] - 2);
    f[a] = x - i0[a];
  }
  double result = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    const double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
    result += w * this->Voxel(i0[0] + dx, i0[1] + dy, i0[2] + dz);
  }
  return result;
}

dvec3 ReferenceVolume::WorldGradient(const dvec3& p) const
{
  dvec3 g;
  for (int a = 0; a < 3; ++a)
  {
    dvec3 e(0.0);
    e[a] = 1.0;
    g[a] = 0.5 * (this->Sample(p + e) - this->Sample(p - e));
  }
  return this->GradientToWorld * g;
}

bool ReferenceVolume::ClipToBox(const Ray& ray, double& t0, double& t1) const
{
  t0 = -kInfinity;
  t1 = kInfinity;
  for (int a = 0; a < 3; ++a)
  {
    const double hi = this->Dims[a] - 1.0;
    if (ray.Direction[a] == 0.0)
    {
      if (ray.Origin[a] < 0.0 || ray.Origin[a] > hi)
      {
        return false;
      }
      continue;
    }
    double ta = (0.0 - ray.Origin[a]) / ray.Direction[a];
    double tb = (hi - ray.Origin[a]) / ray.Direction[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

bool ReferenceVolume::FirstCrossingInCells(const Ray& ray, double t0, double t1, const int lo[3],
  const int hi[3], const Isovalues& isovalues, Crossing& crossing) const
{
  if (!(t0 < t1))
  {
    return false;
  }
  // The state (inside-ness of each surface) the ray carries from cell to cell, from the start.
  bool inside[kMaxSurfaces];
  const double s0 = this->Sample(ray.Origin + t0 * ray.Direction);
  for (int k = 0; k < isovalues.Count; ++k)
  {
    inside[k] = s0 >= isovalues.Values[k];
  }
  CellWalk walk(ray, t0, t1, lo, hi);
  int cell[3];
  double t, tExit;
  while (walk.Next(cell, t, tExit))
  {
    double c[8];
    this->Corners(cell, c);
    const double cmin = *std::min_element(c, c + 8), cmax = *std::max_element(c, c + 8);
    double best = kInfinity;
    int surface = -1;
    bool cubicReady = false;
    CellCubic f;
    for (int k = 0; k < isovalues.Count; ++k)
    {
      const double iso = isovalues.Values[k];
      double tau = -1.0;
      if (cmin >= iso || cmax < iso)
      {
        // No crossing inside a cell entirely on one side; a carried state that disagrees
        // changes right at the entry.
        tau = (cmin >= iso) != inside[k] ? 0.0 : -1.0;
      }
      else if (tExit > t)
      {
        if (!cubicReady)
        {
          f = CellCubic(
            c, ray.Origin + t * ray.Direction - dvec3(cell[0], cell[1], cell[2]), ray.Direction);
          cubicReady = true;
        }
        const double scale = std::max({ std::abs(cmin), std::abs(cmax), std::abs(iso) });
        tau = FirstStateChange(f, iso, scale, tExit - t, inside[k]);
        inside[k] = f(tExit - t) >= iso - 1e-12 * scale;
      }
      if (tau >= 0.0 && tau < best)
      {
        best = tau;
        surface = k;
      }
    }
    if (surface >= 0)
    {
      crossing.T = t + best;
      crossing.Surface = surface;
      return true;
    }
  }
  return false;
}

bool ReferenceVolume::FirstCrossing(
  const Ray& ray, double t0, double t1, const Isovalues& isovalues, Crossing& crossing) const
{
  double b0, b1;
  if (!this->ClipToBox(ray, b0, b1))
  {
    return false;
  }
  const int lo[3] = { 0, 0, 0 };
  const int hi[3] = { this->Dims[0] - 1, this->Dims[1] - 1, this->Dims[2] - 1 };
  return this->FirstCrossingInCells(
    ray, std::max(t0, b0), std::min(t1, b1), lo, hi, isovalues, crossing);
}

void ReferenceVolume::SetExtinction(vtkMCVolumeRenderSettings* settings)
{
  if (settings->GetAttenuationMode() == vtkMCVolumeRenderSettings::ATTENUATION_CONSTANT)
  {
    this->SetConstantExtinction(settings->Extinction(0.0));
    return;
  }
  // The shared table, as the GPU reads it.
  const mcv::ExtinctionTable table = mcv::TabulateExtinction(settings, this->Range);
  this->SetExtinctionTable(table.Sigma, this->Range[0], this->Range[1]);
}

void ReferenceVolume::SetConstantExtinction(double sigma)
{
  this->ConstantSigma = true;
  this->Sigma = sigma;
}

void ReferenceVolume::SetExtinctionTable(
  const std::vector<double>& table, double scalarMin, double scalarMax)
{
  this->ConstantSigma = false;
  this->SigmaTable = table;
  this->SigmaMin = scalarMin;
  this->SigmaScale = scalarMax > scalarMin ? (table.size() - 1) / (scalarMax - scalarMin) : 0.0;
}

namespace
{
// Linear interpolation in a table of N values per entry, clamped at its ends.
template<int N>
glm::vec<N, double> Interpolate(
  const std::vector<double>& table, double minimum, double scale, double s)
{
  const size_t entries = table.size() / N;
  const double x = std::clamp((s - minimum) * scale, 0.0, static_cast<double>(entries - 1));
  const size_t i = std::min(static_cast<size_t>(x), entries - 2);
  const double f = x - i;
  glm::vec<N, double> v;
  for (int c = 0; c < N; ++c)
  {
    v[c] = (1.0 - f) * table[i * N + c] + f * table[(i + 1) * N + c];
  }
  return v;
}
} // namespace

double ReferenceVolume::Extinction(double s) const
{
  return this->ConstantSigma
    ? this->Sigma
    : Interpolate<1>(this->SigmaTable, this->SigmaMin, this->SigmaScale, s).x;
}

void ReferenceVolume::SetEmission(vtkMCVolumeRenderSettings* settings)
{
  this->EmissionTable =
    settings ? mcv::TabulateEmission(settings, this->Range) : mcv::EmissionTable();
}

dvec3 ReferenceVolume::Emission(double s) const
{
  const mcv::EmissionTable& e = this->EmissionTable;
  return e.Rgb.empty() ? dvec3(0.0) : Interpolate<3>(e.Rgb, e.Minimum, e.Scale, s);
}

template<typename Piece>
void ReferenceVolume::ForPieces(const Ray& ray, double t0, double t1, Piece&& piece) const
{
  double b0, b1;
  if (!this->ClipToBox(ray, b0, b1))
  {
    return;
  }
  t0 = std::max(t0, b0);
  t1 = std::min(t1, b1);
  if (!(t0 < t1))
  {
    return;
  }
  static const double nodes[3] = { -0.7745966692414834, 0.0, 0.7745966692414834 };
  static const double weights[3] = { 5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0 };
  const double indexLength = glm::length(ray.Direction);
  const int lo[3] = { 0, 0, 0 };
  const int hi[3] = { this->Dims[0] - 1, this->Dims[1] - 1, this->Dims[2] - 1 };
  CellWalk walk(ray, t0, t1, lo, hi);
  int cell[3];
  double t, tExit;
  while (walk.Next(cell, t, tExit))
  {
    if (!(tExit > t))
    {
      continue;
    }
    double c[8];
    this->Corners(cell, c);
    const dvec3 p0 = ray.Origin + t * ray.Direction - dvec3(cell[0], cell[1], cell[2]);
    const CellCubic f(c, p0, ray.Direction);
    const double length = tExit - t;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length * indexLength / 0.25)));
    const double h = length / pieces;
    for (int k = 0; k < pieces; ++k)
    {
      const double mid = (k + 0.5) * h;
      double s[3];
      for (int q = 0; q < 3; ++q)
      {
        s[q] = f(mid + 0.5 * h * nodes[q]);
      }
      piece(h, s, weights);
    }
  }
}

double ReferenceVolume::OpticalDepth(const Ray& ray, double t0, double t1) const
{
  if (this->ConstantSigma)
  {
    double b0, b1;
    return this->ClipToBox(ray, b0, b1)
      ? this->Sigma * std::max(0.0, std::min(t1, b1) - std::max(t0, b0))
      : 0.0;
  }
  // Integrate each cell segment on its exact cubic.
  double depth = 0.0;
  this->ForPieces(ray, t0, t1,
    [&](double h, const double s[3], const double w[3])
    {
      for (int q = 0; q < 3; ++q)
      {
        depth += 0.5 * h * w[q] * this->Extinction(s[q]);
      }
    });
  return depth;
}

void ReferenceVolume::AddPath(
  const Ray& ray, double t0, double t1, dvec3& emission, double& depth) const
{
  this->ForPieces(ray, t0, t1,
    [&](double h, const double s[3], const double w[3])
    {
      double sigma = 0.0;
      dvec3 epsilon(0.0);
      for (int q = 0; q < 3; ++q)
      {
        sigma += 0.5 * w[q] * this->Extinction(s[q]);
        epsilon += 0.5 * w[q] * this->Emission(s[q]);
      }
      // The piece's mean sigma and epsilon, integrated in closed form (mcvEmissionFactor, in
      // double): exact for a constant medium, sigma -> 0 included.
      const double x = sigma * h;
      const double factor = x > 0.0 ? -std::expm1(-x) / x : 1.0;
      emission += std::exp(-depth) * epsilon * h * factor;
      depth += x;
    });
}

} // namespace mcvref
