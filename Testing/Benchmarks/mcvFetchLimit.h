// mcvFetchLimit.h -- the benchmark's fetch-rate limit: a full-screen shader that does nothing but
// read a 3D texture of the volume's size and format (16-bit normalised, as the mapper stores
// CThead), along rays as a march does, texel by texel (texelFetch) and through the texture unit's
// trilinear filter, all rays parallel (coherent, the best case) and each in its own direction
// (incoherent, as scattered rays read). A pass's fraction of the limit is the time its counted
// fetches would take at these rates over the time it took. Those rates count only fetches that are
// taken, so the benchmark also measures what a branch no fragment takes costs: nothing where the
// context jumps over it (a GPU whose SIMD batch agrees), the branch's whole work where every branch
// runs under a mask (a CPU rasteriser such as llvmpipe), so that a pass's rarely needed work costs
// every step.
#ifndef mcvFetchLimit_h
#define mcvFetchLimit_h

class vtkImageData;
class vtkRenderWindow;

namespace mcvbench
{
struct FetchRates
{
  double Texel = 0.0;    // texelFetch per second, coherent rays
  double Filtered = 0.0; // trilinear fetches per second, coherent rays
  double IncoherentTexel = 0.0, IncoherentFiltered = 0.0;
  // The coherent filtered steps' time with an untaken branch of eight texel fetches in each, over
  // their time without it: 1 where the branch is jumped over.
  double UntakenBranchCost = 0.0;
};

// Measured on `window`'s context with `volume`'s dimensions and scalars (median of `repeat`).
FetchRates MeasureFetchRates(vtkRenderWindow* window, vtkImageData* volume, int repeat);
} // namespace mcvbench

#endif
