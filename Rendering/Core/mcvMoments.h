// mcvMoments.h -- the double-precision twin of the shared model's running moments
// (Rendering/Shading/mcvMoments.glsl: mcvWelford, mcvVarianceOfMean) for the reference's long
// accumulations, where float would drift; a test holds the two together. Header-only; internal.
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
  // The variance of the mean, M2 / (n (n - 1)); 0 below two samples.
  V VarianceOfMean() const
  {
    return this->Count > 1.0 ? this->M2 / (this->Count * (this->Count - 1.0)) : V(0.0);
  }
};
} // namespace mcv

#endif
