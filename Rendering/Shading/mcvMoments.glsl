// mcvMoments.glsl -- running moments of a Monte-Carlo estimate: Welford's update of one sample,
// Chan's merge of a batch into the running moments, and the variance of the mean. The GPU's
// passes keep them per pixel in float; the reference's long accumulations use the double twin
// in Rendering/Core/mcvMoments.h, held to these by the parity test.
#ifndef MCV_MOMENTS_GLSL
#define MCV_MOMENTS_GLSL

// Welford: count += 1, mean += (x - mean) / count, M2 += (x - mean_old)(x - mean_new).
MCV_FN void mcvWelford(vec3 x, MCV_INOUT(float) count, MCV_INOUT(vec3) mean, MCV_INOUT(vec3) m2)
{
  count += 1.0f;
  vec3 d = x - mean;
  mean += d / count;
  m2 += d * (x - mean);
}

// Chan et al.: the running moments (mean in xyz, count in w; M2) merged with a batch of nb
// samples (its mean and M2): n = na + nb, mean = mean_a + delta nb / n,
// M2 = M2_a + M2_b + delta^2 na nb / n.
MCV_FN void mcvMergeMoments(vec4 prevMean, vec3 prevM2, vec3 batchMean, vec3 batchM2, float nb,
  MCV_OUT(vec4) mean, MCV_OUT(vec3) m2)
{
  float na = prevMean.w;
  float n = na + nb;
  vec3 previous = vec3(prevMean);
  vec3 delta = batchMean - previous;
  mean = vec4(previous + delta * (nb / max(n, 1.0f)), n);
  m2 = prevM2 + batchM2 + delta * delta * (na * nb / max(n, 1.0f));
}

// The variance of the mean of n samples from their M2: M2 / (n (n - 1)); 0 below two samples.
MCV_FN vec3 mcvVarianceOfMean(vec3 m2, float n)
{
  return n > 1.0f ? m2 / (n * (n - 1.0f)) : vec3(0.0f);
}

#endif
