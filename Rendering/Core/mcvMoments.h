// mcvMoments.h -- the double-precision twin of the shared model's running moments
// (Rendering/Shading/mcvMoments.glsl: mcvWelford, mcvMergeMoments, mcvVarianceOfMean) for the
// reference's long accumulations, where float would drift; a test holds the two together.
// Header-only; internal.
#ifndef mcvMoments_h
#define mcvMoments_h

namespace mcv
{
// Running mean and M2 of an estimate of type V (double or a glm double vector), by Welford.
template<typename V>
struct RunningMoments
{
  double Count = 0.0;
  V Mean{ 0.0 };
  V M2{ 0.0 };
  void Add(const V& x)
  {
    this->Count += 1.0;
    const V d = x - this->Mean;
    this->Mean += d / this->Count;
    this->M2 += d * (x - this->Mean);
  }
  // Chan et al. (the shared model's mcvMergeMoments): these moments and another set's as one,
  // n = na + nb, mean = mean_a + delta nb / n, M2 = M2_a + M2_b + delta^2 na nb / n, where
  // delta = mean_b - mean_a; exact whichever way the samples were split.
  void Merge(const RunningMoments& other)
  {
    if (other.Count <= 0.0)
    {
      return;
    }
    const double n = this->Count + other.Count;
    const V delta = other.Mean - this->Mean;
    this->Mean += delta * (other.Count / n);
    this->M2 += other.M2 + delta * delta * (this->Count * other.Count / n);
    this->Count = n;
  }
  // The variance of the mean, M2 / (n (n - 1)); 0 below two samples.
  V VarianceOfMean() const
  {
    return this->Count > 1.0 ? this->M2 / (this->Count * (this->Count - 1.0)) : V(0.0);
  }
};
} // namespace mcv

#endif
