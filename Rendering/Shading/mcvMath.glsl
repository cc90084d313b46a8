// mcvMath.glsl -- constants and numerically careful elementary functions (C++/GLSL common subset).
#ifndef MCV_MATH_GLSL
#define MCV_MATH_GLSL

#define MCV_PI 3.14159265358979323846f
#define MCV_TWO_PI 6.28318530717958647692f
#define MCV_INV_PI 0.31830988618379067154f
#define MCV_INV_TWO_PI 0.15915494309189533577f
#define MCV_INV_FOUR_PI 0.07957747154594766788f

// exp(x) - 1 without cancellation near 0. The series branch keeps full float precision on any
// hardware (GLSL's exp() has only a few ulp of guaranteed accuracy); its truncation error
// x^7 / 5040 is below 2e-10 relative for |x| < 0.1. Beyond, exp(x) - 1 loses at most ~1e-6.
MCV_FN float mcvExpm1(float x)
{
  if (abs(x) < 0.1f)
  {
    return x * (1.0f + x * (0.5f + x * (1.0f / 6.0f + x * (1.0f / 24.0f +
      x * (1.0f / 120.0f + x * (1.0f / 720.0f))))));
  }
  return exp(x) - 1.0f;
}

// log(1 + x) without cancellation near 0: 2 atanh(y), y = x / (2 + x), by its odd series
// (|y| < 0.053 for |x| < 0.1, truncation y^11 / 11 below 1e-14). Beyond, log(1 + x).
MCV_FN float mcvLog1p(float x)
{
  if (abs(x) < 0.1f)
  {
    float y = x / (2.0f + x);
    float y2 = y * y;
    return 2.0f * y * (1.0f + y2 * (1.0f / 3.0f + y2 * (0.2f + y2 * (1.0f / 7.0f +
      y2 * (1.0f / 9.0f)))));
  }
  return log(1.0f + x);
}

// Largest finite float; used as "no limit" since GLSL has no infinity literal.
#define MCV_FLOAT_MAX 3.402823466e+38f

// (a.b)^s for unit vectors, accurate when a.b is close to 1 and s is huge: 1 - a.b = |a - b|^2 / 2
// exactly, so (a.b)^s = exp(s * log1p(-|a - b|^2 / 2)). Zero where a.b <= 0 (for s > 0).
MCV_FN float mcvPowCos(vec3 a, vec3 b, float s)
{
  if (s <= 0.0f)
  {
    return 1.0f;
  }
  if (dot(a, b) <= 0.0f)
  {
    return 0.0f;
  }
  vec3 d = a - b;
  float oneMinusCos = min(0.5f * dot(d, d), 1.0f);
  if (oneMinusCos >= 1.0f)
  {
    return 0.0f;
  }
  return exp(s * mcvLog1p(-oneMinusCos));
}

#endif
