// mcvStatistics.h -- statistics shared by the tests: the chi-square goodness-of-fit test of a
// direction sampler against its pdf (as Mitsuba's and pbrt's sampler tests do) and a mean with
// its standard error.
#ifndef mcvStatistics_h
#define mcvStatistics_h

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mcvtest
{

// Regularised upper incomplete gamma Q(a, x) (series for x < a + 1, Lentz continued fraction
// otherwise); the p-value of a chi-square statistic x2 with k degrees of freedom is Q(k/2, x2/2).
inline double RegularizedGammaQ(double a, double x)
{
  if (x <= 0.0)
  {
    return 1.0;
  }
  const double lnPrefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0)
  {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000 && std::abs(term) > std::abs(sum) * 1e-15; ++n)
    {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(lnPrefix);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i)
  {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15)
    {
      break;
    }
  }
  return std::exp(lnPrefix) * h;
}

struct ChiSquareResult
{
  double Statistic = 0.0;
  int DegreesOfFreedom = 0;
  double PValue = 0.0;
  double PdfIntegral = 0.0; // integral of the pdf over the binned domain (should be 1)
  long SamplesOutside = 0;  // samples where the expected count is zero
  std::string Describe() const
  {
    return "chi2=" + std::to_string(Statistic) + " dof=" + std::to_string(DegreesOfFreedom) +
      " p=" + std::to_string(PValue) + " pdf integral=" + std::to_string(PdfIntegral) +
      " samples outside support=" + std::to_string(SamplesOutside);
  }
};

// Pearson's chi-square of observed against expected counts per bin. Bins with an expected count
// below 5 are pooled, as the test requires; samples in bins of (numerically) zero expectation are
// counted as outside the support.
inline ChiSquareResult ChiSquareCounts(
  const std::vector<double>& observed, const std::vector<double>& expected)
{
  ChiSquareResult result;
  double n = 0.0;
  for (const double o : observed)
  {
    n += o;
  }
  const int cells = static_cast<int>(observed.size());
  double pooledObserved = 0.0, pooledExpected = 0.0;
  for (int c = 0; c < cells; ++c)
  {
    if (expected[c] < 1e-9 * n && observed[c] > 0 && c == cells - 1)
    {
      result.SamplesOutside += static_cast<long>(observed[c]);
    }
    if (expected[c] < 5.0)
    {
      pooledObserved += observed[c];
      pooledExpected += expected[c];
      continue;
    }
    const double diff = observed[c] - expected[c];
    result.Statistic += diff * diff / expected[c];
    ++result.DegreesOfFreedom;
  }
  if (pooledExpected >= 5.0)
  {
    const double diff = pooledObserved - pooledExpected;
    result.Statistic += diff * diff / pooledExpected;
    ++result.DegreesOfFreedom;
  }
  else if (pooledObserved > 0.0 && pooledExpected < 1e-6)
  {
    result.SamplesOutside += static_cast<long>(pooledObserved);
  }
  result.DegreesOfFreedom -= 1;
  result.PValue = RegularizedGammaQ(0.5 * result.DegreesOfFreedom, 0.5 * result.Statistic);
  return result;
}

// Chi-square test of samples of directions, binned in (theta, phi) about the z axis of a frame,
// with theta in [0, thetaMax] (directions beyond thetaMax fall into one extra bin whose expected
// count is integrated too). The pdf is integrated per bin by a midpoint rule on a fine sub-grid
// in x = 1 - sqrt(1 - theta / thetaMax), which clusters nodes at the rim of the domain, where
// focused lobes have an inverse-square-root-like peak that a uniform grid under-integrates.
// Bins with an expected count below 5 are pooled, as the test requires.
inline ChiSquareResult ChiSquareDirections(const std::vector<double>& cosTheta, // of each sample
  const std::vector<double>& phi, const std::function<double(double, double)>& pdfThetaPhi,
  double thetaMax, int thetaBins, int phiBins)
{
  const double pi = 3.14159265358979323846;
  const int cells = thetaBins * phiBins + 1; // + one bin for theta > thetaMax
  std::vector<double> observed(cells, 0.0), expected(cells, 0.0);
  const double n = static_cast<double>(cosTheta.size());
  for (size_t i = 0; i < cosTheta.size(); ++i)
  {
    double theta = std::acos(std::clamp(cosTheta[i], -1.0, 1.0));
    double p = phi[i];
    p = p < 0 ? p + 2 * pi : p;
    // A float direction on the rim of a narrow cone can round to just outside it.
    if (theta > thetaMax && theta < thetaMax * (1.0 + 1e-4) + 1e-6)
    {
      theta = thetaMax;
    }
    if (theta > thetaMax)
    {
      observed[cells - 1] += 1;
      continue;
    }
    const int ti = std::min(thetaBins - 1, static_cast<int>(theta / thetaMax * thetaBins));
    const int pj = std::min(phiBins - 1, static_cast<int>(p / (2 * pi) * phiBins));
    observed[ti * phiBins + pj] += 1;
  }
  const int sub = 32;
  ChiSquareResult result;
  double integralInside = 0.0;
  for (int ti = 0; ti < thetaBins; ++ti)
  {
    for (int pj = 0; pj < phiBins; ++pj)
    {
      double integral = 0.0;
      const double dp = 2 * pi / phiBins / sub;
      auto toX = [&](double theta) { return 1.0 - std::sqrt(1.0 - theta / thetaMax); };
      const double x0 = toX(thetaMax * ti / thetaBins), x1 = toX(thetaMax * (ti + 1) / thetaBins);
      const double dx = (x1 - x0) / sub;
      for (int a = 0; a < sub; ++a)
      {
        const double x = x0 + (a + 0.5) * dx;
        const double theta = thetaMax * (1.0 - (1.0 - x) * (1.0 - x));
        const double dThetaDx = 2.0 * thetaMax * (1.0 - x);
        for (int b = 0; b < sub; ++b)
        {
          const double p = (pj * sub + b + 0.5) * dp;
          integral += pdfThetaPhi(theta, p) * std::sin(theta) * dThetaDx * dx * dp;
        }
      }
      expected[ti * phiBins + pj] = integral * n;
      integralInside += integral;
    }
  }
  result.PdfIntegral = integralInside;
  expected[cells - 1] = std::max(0.0, 1.0 - integralInside) * n;
  ChiSquareResult counted = ChiSquareCounts(observed, expected);
  counted.PdfIntegral = result.PdfIntegral;
  return counted;
}

// Running mean and variance (Welford) of a stream of values.
struct RunningMean
{
  double Count = 0.0, Mean = 0.0, M2 = 0.0;
  void Add(double x)
  {
    Count += 1.0;
    const double d = x - Mean;
    Mean += d / Count;
    M2 += d * (x - Mean);
  }
  double StandardError() const { return Count > 1 ? std::sqrt(M2 / (Count - 1) / Count) : 0.0; }
};

} // namespace mcvtest

#endif
