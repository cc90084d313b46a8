// mcvEnvironmentDistribution.h -- importance sampling of the environment by its radiance
// (issue 9): a piecewise-constant 2D distribution over the equirectangular parameterisation of
// mcvDirectionToEquirect (pbrt-v4's PiecewiseConstant2D with the sin(theta) Jacobian), built once
// per environment and shared by both renderers -- the reference samples these float tables, the
// GPU mapper the same numbers in one texture, by the same search. Internal; not wrapped.
#ifndef mcvEnvironmentDistribution_h
#define mcvEnvironmentDistribution_h

#include "MCVolumeRenderingCoreModule.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkMCVolumeEnvironment;

namespace mcv
{
// A cell's density never falls below this fraction of the mean radiance (in solid angle), so the
// environment strategy alone stays unbiased where the lookup is brighter than its cell's average
// (a cube map's own faces, a bilinear edge). The compensated distribution has no floor.
constexpr float kEnvironmentDensityFloor = 1e-3f;
// The analytic sky is tabulated at this many cells (its sun spans about 20 of them).
constexpr int kSkyTableWidth = 256;

class MCVOLUMERENDERINGCORE_EXPORT EnvironmentDistribution
{
public:
  // Builds from an environment; `compensate` subtracts the mean radiance first (pbrt-v4's MIS
  // compensation: only directions brighter than average are sampled; valid only where another
  // strategy covers the rest, so MIS). False with the reason when the environment has no image.
  bool Build(vtkMCVolumeEnvironment* environment, bool compensate, std::string& why);
  // From RGB texels, rows top to bottom (mcvDirectionToEquirect's v = 0 first).
  void Build(int width, int height, const std::vector<float>& rgb, bool compensate);

  // A direction drawn with density Pdf(), for u in [0, 1)^2; rotation in radians about +Z.
  glm::vec3 Sample(glm::vec2 u, float rotation, float& pdf) const;
  // Density in solid angle of Sample() at unit direction w.
  float Pdf(glm::vec3 w, float rotation) const;

  int Width() const { return this->W; }
  int Height() const { return this->H; }
  // The GPU texture: (TableWidth() x Height() + 1) RG pairs, row j < H the conditional cdf of row
  // j (R, W + 1 entries) and the cells' (u, v) density (G, W entries), row H the marginal cdf (R).
  int TableWidth() const { return (this->W > this->H ? this->W : this->H) + 1; }
  std::vector<float> Texels() const;

private:
  int W = 0, H = 0;
  std::vector<float> Conditional; // H rows of W + 1 cdf entries
  std::vector<float> Marginal;    // H + 1 entries
  std::vector<float> Density;     // W x H cells, density over [0, 1]^2
};
} // namespace mcv

#endif
