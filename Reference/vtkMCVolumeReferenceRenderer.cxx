#include "vtkMCVolumeReferenceRenderer.h"

#include "mcvAdaptiveSampling.h"
#include "mcvDirectionTable.h"
#include "mcvDistributed.h"
#include "mcvEnvironmentDistribution.h"
#include "mcvEmbreeBrickScene.h"
#include "mcvLayerStatistics.h"
#include "mcvMoments.h"
#include "mcvProgressiveSchedule.h"
#include "mcvPropertyScene.h"
#include "vtkVolumeProperty.h"
#include "mcvReferenceVolume.h"
#include "mcvSceneSnapshot.h"
#include "mcvShading.h"

#include "vtkCamera.h"
#include "vtkDataObject.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <cmath>
#include <map>
#include <sstream>

vtkStandardNewMacro(vtkMCVolumeReferenceRenderer);

namespace
{
using mcvref::dvec3;
using Clock = std::chrono::steady_clock;

mcv::vec3 ToFloat(const dvec3& v)
{
  return mcv::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}
dvec3 ToDouble(const mcv::vec3& v)
{
  return dvec3(v.x, v.y, v.z);
}

// Per-pixel running moments of an RGB estimate, in double so that long accumulations do not drift.
using Accumulator = mcv::RunningMoments<dvec3>;

bool Positive(const mcv::vec3& w)
{
  return w.x + w.y + w.z > 0.0f;
}

struct PixelHit
{
  bool Hit = false;
  int Surface = -1;
  dvec3 Position{ 0.0 };
  dvec3 RayOrigin{ 0.0 };
  dvec3 RayDirection{ 0.0 };
  mcv::vec3 Normal{ 0.0f };
  mcv::vec3 View{ 0.0f };
  float Gradient = 0.0f;
  double Depth = mcv::kMissDepth;
};
} // namespace

struct vtkMCVolumeReferenceRenderer::Internals
{
  // The scene of the render in progress: Scene, or the volume property's (SceneForProperty).
  vtkMCVolumeScene* Scene = nullptr;
  mcvref::ReferenceVolume Volume;
  mcvref::EmbreeBrickScene Embree;
  mcvref::Isovalues Isovalues;
  mcv::vec4 IsovalueVector{ 0.0f }; // as the shared model reads them
  mcv::SceneSnapshot Snap;
  vtkMTimeType VolumeTime = 0;
  vtkImageData* VolumeData = nullptr;
  std::string SceneKey;
  bool SceneValid = false;

  std::vector<PixelHit> Hits;
  std::vector<Accumulator> Diffuse, Specular, Occlusion;
  // Layered SSS: sss, sss.1, ... (mcv::SubsurfaceLayer), where the plan runs them.
  std::array<std::vector<Accumulator>, mcv::kMaxSubsurfaceLayers> Subsurface;
  std::vector<Accumulator> Bent; // mean of (direction if open, else 0)
  // The eye path's layers (deterministic: once per render), where the plan runs them.
  std::vector<dvec3> Translucency, Emission;
  std::vector<std::uint8_t> Active; // adaptive sampling: the pixels this iteration samples
  mcv::RenderPartition Partition;   // the processes sharing the render (one by default)
  // The index of a pixel's next sample: its own samples so far, so that every pixel's samples are
  // a prefix of its sequence even when adaptive sampling skipped iterations (a Sobol' prefix
  // stays stratified), numbered as one process would over a partition. The GPU's
  // mcvFirstSample().
  unsigned FirstSample(const Accumulator& moments, int perIteration) const
  {
    return this->Partition.FirstSample(moments.Count, perIteration);
  }
  // Every Monte-Carlo layer's running moments the plan keeps, in the order ranks exchange them.
  std::vector<std::vector<Accumulator>*> MomentSets();
  std::vector<float> PackMoments();
  void UnpackMoments(const std::vector<float>& records);
  mcv::EnvironmentDistribution EnvironmentSampling; // when Snap.SamplesEnvironment
  float EnvironmentRotation = 0.0f;                 // radians
  // The environment state the distribution was built from (rebuilt on any change of it).
  const vtkMCVolumeEnvironment* SampledEnvironment = nullptr;
  vtkMTimeType SampledEnvironmentTime = 0;
  bool SampledCompensated = false;
  bool PrepareEnvironmentSampling(vtkMCVolumeEnvironment* environment, std::string& why);
  vtkMCVolumeRenderStatistics* Statistics = nullptr;

  int Width = 0, Height = 0; // of the pixels this process renders
  mcv::ImageRows Rows;       // which rows of the image they are (all, or a tile split's)
  // The image row of pixel p of those this process renders.
  int ImageRow(int p) const
  {
    return mcv::mcvImageRow(p / this->Width, this->Rows.First, this->Rows.Stride);
  }
  const std::vector<mcv::vec3>* DirectionTable = nullptr; // the paper's table, when chosen
  bool UseEmbree = true;
  std::atomic<long> Reflections{ 0 };
  vtkMCVolumeReferenceRenderer* Self = nullptr;
  vtkMCVolumeEnvironment* Environment = nullptr;
  tbb::task_arena* Arena = nullptr;

  // One method per pass (DESIGN 2.4), each looping over the pixels in parallel.
  template<typename Body>
  void ForPixels(mcv::Pass pass, double progressBase, double progressSpan, Body&& body);
  bool RenderFirstHit(vtkCamera* camera, std::string& why);
  bool Runs(mcv::Step step) const { return this->Snap.Plan.Runs[step]; }
  const mcv::Material& MaterialOf(int surface) const { return this->Snap.Materials[surface]; }
  void RenderBeauty(double progressBase, double progressSpan);
  void RenderAmbientOcclusion(double progressBase, double progressSpan);
  void RenderSubsurface(double progressBase, double progressSpan);
  void RenderEyePath(double progressBase, double progressSpan);
  // The path behind a transmissive first hit: the environment it reaches (translucency) and, in
  // `emission`, the light emitted along it, both before the first surface's weight.
  dvec3 PathBehind(const PixelHit& hit, dvec3& emission) const;
  // One step of the eye path (the GPU's mcvNextPathVertex): from vertex `at` through it to the
  // next crossing, which `at` becomes; the medium attenuates `throughput` and adds its emission
  // (times the throughput) to `emission` where given. False when the path leaves the volume
  // along `leaving`.
  bool NextPathVertex(PixelHit& at, dvec3& throughput, dvec3* emission, mcv::vec3& leaving) const;
  // 1 - w of a transmissive vertex, 0 at an opaque one (mcvPathTransmission).
  double VertexTransmission(const PixelHit& vertex) const;
  // Layered SSS: vertex j >= 1 of the path behind a transmissive first hit and the weight of the
  // light scattered below it (the path above it times its 1 - w); false where the path leaves the
  // volume or meets an opaque surface first (the GPU's mcvPathVertexAt).
  bool PathVertexAt(const PixelHit& hit, int j, PixelHit& vertex, dvec3& weight) const;
  // Both draw their numbers from the dimensions of layer `layer` (MCV_DIM_LAYER).
  dvec3 SubsurfaceSample(
    int p, unsigned index, const PixelHit& hit, const mcv::vec3& axis, int layer) const;
  dvec3 SecondHitLight(
    int p, unsigned index, const dvec3& x2, const mcv::vec3& dir, int surface, int layer) const;
  dvec3 ExitThroughput(const dvec3& x, const mcv::vec3& out, dvec3 throughput) const;
  dvec3 Radiance(const mcv::vec3& direction) const;
  // The directions sample `index` of a lobe (at dimension `dim`) gathers light from under the
  // snapshot's strategy, each with its weight: the lobe's own sample (LobeOwn, its f / pdf, for a
  // part of the integrand only the lobe samples) and, under the environment and MIS strategies,
  // the environment's. The GPU's mcvGatherDirections().
  struct LightSample
  {
    mcv::vec3 LobeDirection{ 0.0f }, LobeOwn{ 0.0f }, LobeWeight{ 0.0f };
    mcv::vec3 EnvironmentDirection{ 0.0f }, EnvironmentWeight{ 0.0f };
  };
  LightSample SampleLight(const mcv::McvLobe& lobe, int p, unsigned index, unsigned dim) const;
  // weight * light under the optional firefly clamp.
  dvec3 LightTerm(const mcv::vec3& weight, const dvec3& light) const;
  // The light a lobe gathers from one sample: each direction's weight times light(direction),
  // the radiance arriving there.
  template<typename Light>
  dvec3 Gather(const mcv::McvLobe& lobe, int p, unsigned index, unsigned dim, Light&& light) const;
  // The environment's radiance reaching world point `from` along dir through the medium, or
  // nothing where a surface is crossed first.
  dvec3 EscapingLight(const dvec3& from, const mcv::vec3& dir) const;
  dvec3 EmissionOf(int p) const { return this->Emission.empty() ? dvec3(0.0) : this->Emission[p]; }
  bool Sampled(int p) const
  {
    return this->Hits[p].Hit && (this->Active.empty() || this->Active[p]);
  }
  void SelectPixels(int iteration);
  // Each pass writes its own layers of the output (the layer table's rows of its step).
  void WriteFirstHitLayers(const mcv::LayerImage& out) const;
  void WriteBeautyLayers(const mcv::LayerImage& out) const;
  void WriteAmbientOcclusionLayers(const mcv::LayerImage& out) const;
  void WriteSubsurfaceLayers(const mcv::LayerImage& out) const;
  void WriteEyePathLayers(const mcv::LayerImage& out) const;
  void WriteCompositeLayers(const mcv::LayerImage& out) const;

  // One hit pixel of the composite (DESIGN 1.8) from the running means, with the delta-method
  // variance of w (beauty ao) + (1 - w) sss for independent passes.
  struct ComposedPixel
  {
    dvec3 Beauty{ 0.0 }, BeautyVariance{ 0.0 }, Subsurface{ 0.0 }, SubsurfaceVariance{ 0.0 };
    double Occlusion = 1.0, OcclusionVariance = 0.0;
    float Fresnel = 0.0f;
    mcv::vec3 Value{ 0.0f };
    dvec3 Variance{ 0.0 };
  };
  ComposedPixel Compose(int p) const;
  // The iterations that sampled pixel p (mcv::IterationsCountedBy's layer's count).
  float IterationsOf(int p) const
  {
    const mcv::Layer counted = mcv::IterationsCountedBy(this->Snap);
    const std::vector<Accumulator>* moments = counted == mcv::Layer::BeautyDiffuse ? &this->Diffuse
      : counted == mcv::Layer::BeautySpecular                                      ? &this->Specular
      : counted == mcv::Layer::AmbientOcclusion ? &this->Occlusion
      : counted == mcv::Layer::Subsurface       ? &this->Subsurface[0]
                                                : nullptr;
    return moments ? static_cast<float>((*moments)[p].Count /
                       this->Snap.SamplesPerIteration[static_cast<int>(counted)])
                   : 0.0f;
  }

  bool Nearest(const mcvref::Ray& ray, double tNear, double tFar, mcvref::Crossing& c) const
  {
    return this->UseEmbree ? this->Embree.Intersect(ray, tNear, tFar, c)
                           : this->Volume.FirstCrossing(ray, tNear, tFar, this->Isovalues, c);
  }
  bool Occluded(const mcvref::Ray& ray, double tNear, double tFar) const
  {
    mcvref::Crossing c;
    return this->UseEmbree ? this->Embree.Occluded(ray, tNear, tFar)
                           : this->Volume.FirstCrossing(ray, tNear, tFar, this->Isovalues, c);
  }
  double Transmittance(const mcvref::Ray& ray, double t0, double t1) const
  {
    return std::exp(-this->Volume.OpticalDepth(ray, t0, t1));
  }
  // The two uniform numbers of a sampling decision: the sequence's, or the paper's table entry
  // turned back into the numbers that give it (mcvUniformSphereInverse).
  mcv::vec2 U2(int pixel, unsigned sample, unsigned dim) const
  {
    // Keyed as in the whole image, so a tile split's rows draw what one process draws there.
    const auto key =
      static_cast<unsigned>(pixel % this->Width + this->Width * this->ImageRow(pixel));
    const unsigned seed = this->Snap.Seed;
    return this->DirectionTable
      ? mcv::mcvUniformSphereInverse(
          (*this->DirectionTable)[mcv::mcvDirectionTableIndex(key, sample, dim, seed)])
      : mcv::mcvSequence2D(this->Snap.Sequence, key, sample, dim, seed);
  }
  // Shading normal at a world point, turned towards `towards` (eq 8), with the signed magnitude.
  mcv::vec3 NormalAt(const dvec3& world, const mcv::vec3& towards, float& signedGradient) const
  {
    const mcvref::Ray r = this->Volume.WorldToIndexRay(world, dvec3(0.0));
    const dvec3 g = this->Volume.WorldGradient(r.Origin);
    return mcv::mcvShadingNormal(
      ToFloat(g), towards, static_cast<float>(this->Snap.MinGradient), signedGradient);
  }
};

template<typename Body>
void vtkMCVolumeReferenceRenderer::Internals::ForPixels(
  mcv::Pass pass, double progressBase, double progressSpan, Body&& body)
{
  // Rows in chunks so that progress can be reported from this thread; pixels are independent,
  // so the result does not depend on how the work is split.
  const auto start = Clock::now();
  const int W = this->Width, H = this->Height;
  const int chunkRows = std::max(1, 8192 / W);
  for (int y0 = 0; y0 < H; y0 += chunkRows)
  {
    const int y1 = std::min(H, y0 + chunkRows);
    this->Arena->execute(
      [&]
      {
        tbb::parallel_for(tbb::blocked_range<int>(y0 * W, y1 * W, 64),
          [&](const tbb::blocked_range<int>& r)
          {
            for (int p = r.begin(); p != r.end(); ++p)
            {
              body(p);
            }
          });
      });
    this->Self->UpdateProgress(progressBase + progressSpan * y1 / H);
  }
  this->Statistics->AddPassTime(
    mcv::PassName(pass), std::chrono::duration<double>(Clock::now() - start).count());
}

dvec3 vtkMCVolumeReferenceRenderer::Internals::Radiance(const mcv::vec3& d) const
{
  double dir[3] = { d.x, d.y, d.z }, rgb[3];
  this->Environment->Radiance(dir, rgb);
  return dvec3(rgb[0], rgb[1], rgb[2]);
}

vtkMCVolumeReferenceRenderer::Internals::LightSample
vtkMCVolumeReferenceRenderer::Internals::SampleLight(
  const mcv::McvLobe& lobe, int p, unsigned index, unsigned dim) const
{
  const int strategy = this->Snap.Strategy;
  LightSample s;
  float pdf = 0.0f;
  s.LobeOwn = mcv::mcvStrategyLobeSample(strategy, this->Snap.LobeSampler, this->Snap.Estimator,
    lobe, this->U2(p, index, dim), s.LobeDirection, pdf);
  s.LobeWeight = s.LobeOwn;
  s.EnvironmentDirection = s.LobeDirection;
  if (strategy != MCV_STRATEGY_ENVIRONMENT && strategy != MCV_STRATEGY_MIS)
  {
    return s;
  }
  const float rotation = this->EnvironmentRotation;
  float envPdf = 0.0f;
  s.EnvironmentDirection =
    this->EnvironmentSampling.Sample(this->U2(p, index, dim + MCV_DIM_LIGHT), rotation, envPdf);
  const float lobeEnvPdf =
    strategy == MCV_STRATEGY_MIS ? this->EnvironmentSampling.Pdf(s.LobeDirection, rotation) : 0.0f;
  mcv::mcvStrategyWeights(strategy, this->Snap.LobeSampler, lobe, s.LobeOwn, pdf, lobeEnvPdf,
    s.EnvironmentDirection, envPdf, s.LobeWeight, s.EnvironmentWeight);
  return s;
}

dvec3 vtkMCVolumeReferenceRenderer::Internals::LightTerm(
  const mcv::vec3& weight, const dvec3& light) const
{
  return ToDouble(
    mcv::mcvClampContribution(ToFloat(ToDouble(weight) * light), this->Snap.FireflyClamp));
}

template<typename Light>
dvec3 vtkMCVolumeReferenceRenderer::Internals::Gather(
  const mcv::McvLobe& lobe, int p, unsigned index, unsigned dim, Light&& light) const
{
  const LightSample s = this->SampleLight(lobe, p, index, dim);
  dvec3 sum(0.0);
  if (Positive(s.LobeWeight))
  {
    sum += this->LightTerm(s.LobeWeight, light(s.LobeDirection));
  }
  if (Positive(s.EnvironmentWeight))
  {
    sum += this->LightTerm(s.EnvironmentWeight, light(s.EnvironmentDirection));
  }
  return sum;
}

bool vtkMCVolumeReferenceRenderer::Internals::PrepareEnvironmentSampling(
  vtkMCVolumeEnvironment* environment, std::string& why)
{
  this->EnvironmentRotation =
    static_cast<float>(vtkMath::RadiansFromDegrees(environment->GetRotation()));
  if (!this->Snap.SamplesEnvironment ||
    (environment == this->SampledEnvironment &&
      environment->GetMTime() == this->SampledEnvironmentTime &&
      this->Snap.CompensatedEnvironment == this->SampledCompensated))
  {
    return true;
  }
  this->SampledEnvironment = nullptr;
  if (!this->EnvironmentSampling.Build(environment, this->Snap.CompensatedEnvironment, why))
  {
    return false;
  }
  this->SampledEnvironment = environment;
  this->SampledEnvironmentTime = environment->GetMTime();
  this->SampledCompensated = this->Snap.CompensatedEnvironment;
  return true;
}

// Adaptive sampling (mcvAdaptiveSampling.h): the pixels iteration `it` samples.
void vtkMCVolumeReferenceRenderer::Internals::SelectPixels(int it)
{
  if (!this->Snap.Adaptive || mcv::AdaptiveIterationIsFull(it))
  {
    this->Active.clear();
    return;
  }
  const auto start = Clock::now();
  std::vector<float> error(this->Hits.size(), -1.0f);
  for (size_t p = 0; p < this->Hits.size(); ++p)
  {
    if (this->Hits[p].Hit)
    {
      const dvec3 v = this->Compose(static_cast<int>(p)).Variance;
      error[p] = static_cast<float>(std::sqrt(v.x + v.y + v.z));
    }
  }
  mcv::SelectAdaptivePixels(error, this->Active);
  this->Statistics->AddPassTime(
    mcv::kAdaptiveSelectionTime, std::chrono::duration<double>(Clock::now() - start).count());
}

// First hit: the exact crossing along each pixel-centre ray.
bool vtkMCVolumeReferenceRenderer::Internals::RenderFirstHit(vtkCamera* camera, std::string& why)
{
  const int W = this->Width, H = this->Height;
  mcv::CameraFrame frame;
  if (!mcv::MakeCameraFrame(camera, frame, why))
  {
    return false;
  }
  this->Hits.assign(static_cast<size_t>(W) * H, PixelHit());
  const dvec3 eye = frame.Eye, forward = frame.Forward, right = frame.Right, trueUp = frame.Up;
  const bool parallel = frame.Parallel;
  const int wholeHeight = this->Rows.Total;
  const double aspect = static_cast<double>(W) / wholeHeight;
  const double halfHeight = frame.HalfHeight;
  this->ForPixels(mcv::Pass::FirstHit, 0.0, 0.1,
    [&](int p)
    {
      const int x = p % W, y = this->ImageRow(p);
      const mcv::vec2 plane = mcv::mcvImagePlanePoint(
        mcv::vec2(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f),
        mcv::vec2(W, wholeHeight), static_cast<float>(halfHeight), static_cast<float>(aspect));
      const double sx = plane.x, sy = plane.y;
      dvec3 origin = eye, dir = forward;
      if (parallel)
      {
        origin = eye + sx * right + sy * trueUp;
      }
      else
      {
        dir = glm::normalize(forward + sx * right + sy * trueUp);
      }
      PixelHit& hit = this->Hits[p];
      hit.RayOrigin = origin;
      hit.RayDirection = dir;
      const mcvref::Ray ray = this->Volume.WorldToIndexRay(origin, dir);
      double b0, b1;
      if (!this->Volume.ClipToBox(ray, b0, b1) || b1 < 0.0)
      {
        return;
      }
      mcvref::Crossing c;
      bool found = false;
      if (b0 > 0.0)
      {
        // Entering the box from the empty exterior inside a surface: a cap.
        const double s = this->Volume.Sample(ray.Origin + b0 * ray.Direction);
        c.Surface =
          mcv::mcvEntryCap(static_cast<float>(s), this->IsovalueVector, this->Isovalues.Count);
        c.T = b0;
        found = c.Surface >= 0;
      }
      if (!found)
      {
        found = this->Nearest(ray, std::max(b0, 0.0), b1, c);
      }
      if (!found)
      {
        return;
      }
      hit.Hit = true;
      hit.Surface = c.Surface;
      hit.Position = origin + c.T * dir;
      hit.Depth = c.T * glm::dot(dir, forward);
      hit.View = ToFloat(-dir);
      hit.Normal = this->NormalAt(hit.Position, hit.View, hit.Gradient);
    });
  return true;
}

// Beauty: unshadowed environment lighting of the first hit, diffuse and specular lobes.
void vtkMCVolumeReferenceRenderer::Internals::RenderBeauty(double base, double span)
{
  this->ForPixels(mcv::Pass::Beauty, base, span,
    [&](int p)
    {
      if (!this->Sampled(p))
      {
        return;
      }
      const PixelHit& hit = this->Hits[p];
      const mcv::Material& m = this->MaterialOf(hit.Surface);
      const float s = mcv::mcvGradientScaledExponent(m.S, hit.Gradient, m.GradientScale);
      auto environment = [this](const mcv::vec3& dir) { return this->Radiance(dir); };
      // One iteration of a lobe's samples, continuing the pixel's own sequence (FirstSample).
      auto gather = [&](const mcv::McvLobe& lobe, unsigned dim, int samples, Accumulator& moments)
      {
        const unsigned first = this->FirstSample(moments, samples);
        for (int j = 0; j < samples; ++j)
        {
          moments.Add(this->Gather(lobe, p, first + static_cast<unsigned>(j), dim, environment));
        }
      };
      if (this->Runs(mcv::Step::BeautyDiffuse))
      {
        gather(mcv::mcvDiffuseLobe(hit.Normal, m.Kd), MCV_DIM_DIFFUSE, this->Snap.DiffuseSamples,
          this->Diffuse[p]);
      }
      if (this->Runs(mcv::Step::BeautySpecular))
      {
        gather(mcv::mcvSpecularLobe(hit.Normal, hit.View, m.Ks, s, this->Snap.LobeThreshold),
          MCV_DIM_SPECULAR, this->Snap.SpecularSamples, this->Specular[p]);
      }
    });
}

// Ambient occlusion: uniform hemisphere rays that cross no surface within the radius.
void vtkMCVolumeReferenceRenderer::Internals::RenderAmbientOcclusion(double base, double span)
{
  this->ForPixels(mcv::Pass::AmbientOcclusion, base, span,
    [&](int p)
    {
      if (!this->Sampled(p))
      {
        return;
      }
      const PixelHit& hit = this->Hits[p];
      const unsigned first = this->FirstSample(this->Occlusion[p], this->Snap.AORays);
      for (int j = 0; j < this->Snap.AORays; ++j)
      {
        const unsigned index = first + static_cast<unsigned>(j);
        const mcv::vec3 dir = mcv::mcvSampleOcclusionRay(
          this->Snap.Strategy, this->U2(p, index, MCV_DIM_AO), hit.Normal);
        const mcvref::Ray ray = this->Volume.WorldToIndexRay(hit.Position, ToDouble(dir));
        const bool open = !this->Occluded(ray, this->Snap.RayOffset, this->Snap.AORadius);
        this->Occlusion[p].Add(dvec3(open ? 1.0 : 0.0));
        this->Bent[p].Add(open ? ToDouble(dir) : dvec3(0.0));
      }
    });
}

// Subsurface scattering (paper 6.3): transmit in the f_t lobe, attenuate to the next crossing,
// bounce diffusely there, and leave the volume (accurate), or square the attenuation to the
// second hit and light it from the environment directly (fast). Layered (6.4): the same below
// each further transmissive crossing of the eye path, weighted by the path above it.
void vtkMCVolumeReferenceRenderer::Internals::RenderSubsurface(double base, double span)
{
  const int layers = this->Snap.Plan.Runs.SubsurfaceLayers();
  for (int layer = 0; layer < layers; ++layer)
  {
    this->ForPixels(mcv::Pass::Subsurface, base + span * layer / layers, span / layers,
      [&](int p)
      {
        const PixelHit& hit = this->Hits[p];
        if (!this->Sampled(p) || !this->MaterialOf(hit.Surface).Transmissive)
        {
          return;
        }
        PixelHit vertex = hit;
        dvec3 weight(1.0);
        if (layer > 0 && !this->PathVertexAt(hit, layer, vertex, weight))
        {
          return;
        }
        mcv::vec3 axis;
        if (!mcv::mcvTransmissionAxis(vertex.View, vertex.Normal, vertex.Gradient,
              this->MaterialOf(vertex.Surface).Ior, axis) &&
          layer == 0)
        {
          ++this->Reflections;
        }
        Accumulator& moments = this->Subsurface[layer][p];
        const unsigned first = this->FirstSample(moments, this->Snap.SubsurfacePrimary);
        for (int j = 0; j < this->Snap.SubsurfacePrimary; ++j)
        {
          const unsigned index = first + static_cast<unsigned>(j);
          moments.Add(weight * this->SubsurfaceSample(p, index, vertex, axis, layer));
        }
      });
  }
}

// One transmitted ray of a pixel: through the medium to the next crossing and the light
// scattered back from there, or straight through to the environment when nothing is crossed.
dvec3 vtkMCVolumeReferenceRenderer::Internals::SubsurfaceSample(
  int p, unsigned index, const PixelHit& hit, const mcv::vec3& axis, int layer) const
{
  const unsigned dims = static_cast<unsigned>(layer) * MCV_DIM_LAYER;
  const mcv::Material& m = this->MaterialOf(hit.Surface);
  // The transmitted light splits in two: what escapes the volume straight to the environment (an
  // integrand of environment light, sampled by the strategy: MIS against a probe's windows), and
  // what reaches another crossing and scatters back (sampled by the lobe alone).
  const LightSample s =
    this->SampleLight(mcv::mcvTransmissionLobe(axis, m.Kt, m.Q, this->Snap.LobeThreshold), p, index,
      MCV_DIM_SSS_LOBE + dims);
  dvec3 value(0.0);
  if (Positive(s.EnvironmentWeight))
  {
    value += this->LightTerm(
      s.EnvironmentWeight, this->EscapingLight(hit.Position, s.EnvironmentDirection));
  }
  if (!Positive(s.LobeOwn))
  {
    return value;
  }
  constexpr double kFar = std::numeric_limits<double>::infinity();
  const mcv::vec3& dir = s.LobeDirection;
  const mcvref::Ray ray = this->Volume.WorldToIndexRay(hit.Position, ToDouble(dir));
  mcvref::Crossing second;
  if (!this->Nearest(ray, this->Snap.RayOffset, kFar, second))
  {
    return Positive(s.LobeWeight) ? value +
        this->LightTerm(s.LobeWeight, this->Transmittance(ray, 0.0, kFar) * this->Radiance(dir))
                                  : value;
  }
  const double t1 = this->Transmittance(ray, 0.0, second.T);
  const dvec3 x2 = hit.Position + second.T * ToDouble(dir);
  const dvec3 back = this->Snap.FastSubsurface
    ? ToDouble(mcv::mcvFastSubsurfaceReturn(static_cast<float>(t1), m.Kt))
    : dvec3(1.0);
  return value +
    ToDouble(s.LobeOwn) * t1 * back *
    this->SecondHitLight(p, index, x2, dir, second.Surface, layer);
}

dvec3 vtkMCVolumeReferenceRenderer::Internals::EscapingLight(
  const dvec3& from, const mcv::vec3& dir) const
{
  constexpr double kFar = std::numeric_limits<double>::infinity();
  const mcvref::Ray ray = this->Volume.WorldToIndexRay(from, ToDouble(dir));
  mcvref::Crossing crossing;
  return this->Nearest(ray, this->Snap.RayOffset, kFar, crossing)
    ? dvec3(0.0)
    : this->Transmittance(ray, 0.0, kFar) * this->Radiance(dir);
}

// The mean light of the secondary samples at the second crossing x2 reached along dir: a
// diffuse bounce that leaves the volume (accurate), or the diffuse and specular lobes lit
// directly (fast).
dvec3 vtkMCVolumeReferenceRenderer::Internals::SecondHitLight(
  int p, unsigned index, const dvec3& x2, const mcv::vec3& dir, int surface, int layer) const
{
  const unsigned dims = static_cast<unsigned>(layer) * MCV_DIM_LAYER;
  const mcv::Material& m2 = this->MaterialOf(surface);
  float g2;
  const mcv::vec3 n2 = this->NormalAt(x2, -dir, g2);
  const int secondary = this->Snap.SubsurfaceSecondary;
  dvec3 sum(0.0);
  const mcv::McvLobe diffuse = mcv::mcvDiffuseLobe(n2, m2.Kd);
  auto environment = [this](const mcv::vec3& out) { return this->Radiance(out); };
  // Accurate: the bounce leaves the volume without turning, attenuated on its way.
  auto leaving = [&](const mcv::vec3& out)
  {
    const dvec3 throughput = this->ExitThroughput(x2, out, dvec3(1.0));
    return throughput.x + throughput.y + throughput.z > 0.0 ? throughput * this->Radiance(out)
                                                            : dvec3(0.0);
  };
  for (int k = 0; k < secondary; ++k)
  {
    const unsigned sub = index * static_cast<unsigned>(secondary) + static_cast<unsigned>(k);
    if (this->Snap.FastSubsurface)
    {
      sum += this->Gather(diffuse, p, sub, MCV_DIM_SSS_DIFFUSE + dims, environment);
      sum += this->Gather(mcv::mcvSpecularLobe(n2, -dir, m2.Ks, m2.S, this->Snap.LobeThreshold), p,
        sub, MCV_DIM_SSS_SPECULAR + dims, environment);
    }
    else
    {
      sum += this->Gather(diffuse, p, sub, MCV_DIM_SSS_DIFFUSE + dims, leaving);
    }
  }
  return sum / static_cast<double>(secondary);
}

// Leaves the volume from x along out without turning: the medium attenuates, and each surface
// crossed filters by its kt; a path of more than MCV_MAX_EXIT_CROSSINGS crossings is absorbed.
dvec3 vtkMCVolumeReferenceRenderer::Internals::ExitThroughput(
  const dvec3& x, const mcv::vec3& out, dvec3 throughput) const
{
  constexpr double kFar = std::numeric_limits<double>::infinity();
  const mcvref::Ray exitRay = this->Volume.WorldToIndexRay(x, ToDouble(out));
  double t = 0.0;
  for (int crossings = 0; crossings < MCV_MAX_EXIT_CROSSINGS; ++crossings)
  {
    mcvref::Crossing c;
    if (!this->Nearest(exitRay, t + this->Snap.RayOffset, kFar, c))
    {
      return throughput * this->Transmittance(exitRay, t, kFar);
    }
    throughput *= this->Transmittance(exitRay, t, c.T) * ToDouble(this->MaterialOf(c.Surface).Kt);
    t = c.T;
    if (throughput.x + throughput.y + throughput.z <= 0.0)
    {
      return dvec3(0.0);
    }
  }
  return dvec3(0.0);
}

// The eye path (section 7): backlit translucency, the eye ray continued through every transmissive
// surface behind the first hit, and the volume's emission reaching the eye in front of the first
// hit (the whole ray on a miss) and, weighted by 1 - w of the first surface, behind it. The GPU's
// mcvEyePathFS.glsl; exact crossings and per-cell quadrature instead of marching.
void vtkMCVolumeReferenceRenderer::Internals::RenderEyePath(double base, double span)
{
  const bool translucency = this->Runs(mcv::Step::Translucency);
  const bool emission = this->Runs(mcv::Step::Emission);
  this->Translucency.assign(translucency ? this->Hits.size() : 0, dvec3(0.0));
  this->Emission.assign(emission ? this->Hits.size() : 0, dvec3(0.0));
  this->ForPixels(mcv::Pass::EyePath, base, span,
    [&](int p)
    {
      const PixelHit& hit = this->Hits[p];
      dvec3 light(0.0);
      double depth = 0.0;
      if (emission)
      {
        const mcvref::Ray ray = this->Volume.WorldToIndexRay(hit.RayOrigin, hit.RayDirection);
        const double tEnd = hit.Hit ? glm::dot(hit.Position - hit.RayOrigin, hit.RayDirection)
                                    : std::numeric_limits<double>::infinity();
        this->Volume.AddPath(ray, 0.0, tEnd, light, depth);
      }
      if (!hit.Hit || !this->MaterialOf(hit.Surface).Transmissive)
      {
        if (emission)
        {
          this->Emission[p] = light;
        }
        return;
      }
      dvec3 behind(0.0);
      const dvec3 through = this->PathBehind(hit, behind);
      if (translucency)
      {
        this->Translucency[p] = through;
      }
      if (emission)
      {
        this->Emission[p] = light + this->VertexTransmission(hit) * behind; // the first's 1 - w
      }
    });
}

bool vtkMCVolumeReferenceRenderer::Internals::NextPathVertex(
  PixelHit& at, dvec3& throughput, dvec3* emission, mcv::vec3& leaving) const
{
  constexpr double kFar = std::numeric_limits<double>::infinity();
  mcv::mcvTransmissionAxis(
    at.View, at.Normal, at.Gradient, this->MaterialOf(at.Surface).Ior, leaving); // TIR turns it
  const mcvref::Ray ray = this->Volume.WorldToIndexRay(at.Position, ToDouble(leaving));
  mcvref::Crossing c;
  const bool found = this->Nearest(ray, this->Snap.RayOffset, kFar, c);
  dvec3 light(0.0);
  double depth = 0.0;
  if (emission)
  {
    this->Volume.AddPath(ray, 0.0, found ? c.T : kFar, light, depth);
    *emission += throughput * light;
  }
  else
  {
    depth = this->Volume.OpticalDepth(ray, 0.0, found ? c.T : kFar);
  }
  throughput *= std::exp(-depth);
  if (!found)
  {
    return false;
  }
  at.Position += c.T * ToDouble(leaving);
  at.View = -leaving;
  at.Normal = this->NormalAt(at.Position, at.View, at.Gradient);
  at.Surface = c.Surface;
  return true;
}

double vtkMCVolumeReferenceRenderer::Internals::VertexTransmission(const PixelHit& v) const
{
  const mcv::Material& m = this->MaterialOf(v.Surface);
  return m.Transmissive
    ? mcv::mcvPathTransmission(v.Normal, v.View, m.Ior, m.F0, this->Snap.OpacityWeight, m.Opacity)
    : 0.0;
}

dvec3 vtkMCVolumeReferenceRenderer::Internals::PathBehind(
  const PixelHit& hit, dvec3& emission) const
{
  dvec3 throughput = ToDouble(this->MaterialOf(hit.Surface).Kt);
  PixelHit at = hit;
  dvec3* light = this->Runs(mcv::Step::Emission) ? &emission : nullptr;
  for (int crossings = 0; crossings < MCV_MAX_EXIT_CROSSINGS; ++crossings)
  {
    mcv::vec3 leaving;
    if (!this->NextPathVertex(at, throughput, light, leaving))
    {
      return throughput * this->Radiance(leaving);
    }
    throughput *= this->VertexTransmission(at) * ToDouble(this->MaterialOf(at.Surface).Kt);
    if (throughput.x + throughput.y + throughput.z <= 0.0)
    {
      return dvec3(0.0);
    }
  }
  return dvec3(0.0); // a path of more crossings is absorbed, as exit paths are
}

bool vtkMCVolumeReferenceRenderer::Internals::PathVertexAt(
  const PixelHit& hit, int j, PixelHit& vertex, dvec3& weight) const
{
  weight = ToDouble(this->MaterialOf(hit.Surface).Kt);
  vertex = hit;
  for (int i = 1; i <= j; ++i)
  {
    mcv::vec3 leaving;
    if (!this->NextPathVertex(vertex, weight, nullptr, leaving) ||
      !this->MaterialOf(vertex.Surface).Transmissive)
    {
      return false;
    }
    weight *= this->VertexTransmission(vertex) *
      (i < j ? ToDouble(this->MaterialOf(vertex.Surface).Kt) : dvec3(1.0));
  }
  return true;
}

vtkMCVolumeReferenceRenderer::vtkMCVolumeReferenceRenderer()
  : Scene(vtkSmartPointer<vtkMCVolumeScene>::New())
  , Statistics(vtkSmartPointer<vtkMCVolumeRenderStatistics>::New())
  , Impl(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
}

vtkMCVolumeReferenceRenderer::~vtkMCVolumeReferenceRenderer() = default;

void vtkMCVolumeReferenceRenderer::SetScene(vtkMCVolumeScene* scene)
{
  if (this->Scene != scene)
  {
    this->Scene = scene;
    this->Modified();
  }
}
vtkMCVolumeScene* vtkMCVolumeReferenceRenderer::GetScene()
{
  return this->Scene;
}
void vtkMCVolumeReferenceRenderer::SetController(vtkMultiProcessController* controller)
{
  if (this->Controller != controller)
  {
    this->Controller = controller;
    this->Modified();
  }
}
vtkMultiProcessController* vtkMCVolumeReferenceRenderer::GetController()
{
  return this->Controller;
}
void vtkMCVolumeReferenceRenderer::SetVolumeProperty(vtkVolumeProperty* property)
{
  if (this->VolumeProperty != property)
  {
    this->VolumeProperty = property;
    this->Modified();
  }
}
vtkVolumeProperty* vtkMCVolumeReferenceRenderer::GetVolumeProperty()
{
  return this->VolumeProperty;
}
void vtkMCVolumeReferenceRenderer::SetVolumeMatrix(vtkMatrix4x4* matrix)
{
  if (this->VolumeMatrix != matrix)
  {
    this->VolumeMatrix = matrix;
    this->Modified();
  }
}
vtkMatrix4x4* vtkMCVolumeReferenceRenderer::GetVolumeMatrix()
{
  return this->VolumeMatrix;
}

vtkMTimeType vtkMCVolumeReferenceRenderer::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  for (vtkObject* o :
    std::initializer_list<vtkObject*>{ this->Scene, this->VolumeMatrix, this->VolumeProperty })
  {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  }
  return t;
}

vtkMCVolumeRenderStatistics* vtkMCVolumeReferenceRenderer::GetStatistics()
{
  return this->Statistics;
}

int vtkMCVolumeReferenceRenderer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkMCVolumeReferenceRenderer::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  const int* size = this->Scene ? this->Scene->GetImageSize() : nullptr;
  const int w = size ? std::clamp(size[0], 1, 16384) : 1;
  const int h = size ? std::clamp(size[1], 1, 16384) : 1;
  int extent[6] = { 0, w - 1, 0, h - 1, 0, 0 };
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

// The output is an image of the camera, unrelated to the input's extent: ask for the whole volume.
int vtkMCVolumeReferenceRenderer::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  return 1;
}

double vtkMCVolumeReferenceRenderer::ComputeOpticalDepth(const double a[3], const double b[3])
{
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  std::string why;
  if (!this->Impl->Volume.Prepare(input, this->VolumeMatrix, why))
  {
    vtkErrorMacro("Cannot compute optical depth: " << why);
    return -1.0;
  }
  this->Impl->VolumeData = nullptr; // prepared outside a render: force a rebuild next time
  vtkMCVolumeRenderSettings* s = this->Scene ? this->Scene->GetSettings() : nullptr;
  if (!s || !s->Validate(why))
  {
    vtkErrorMacro(<< why);
    return -1.0;
  }
  auto& volume = this->Impl->Volume;
  volume.SetExtinction(s);
  const dvec3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]);
  const double length = glm::length(pb - pa);
  if (!(length > 0.0))
  {
    return 0.0;
  }
  const mcvref::Ray ray = volume.WorldToIndexRay(pa, (pb - pa) / length);
  return volume.OpticalDepth(ray, 0.0, length);
}

bool vtkMCVolumeReferenceRenderer::Prepare(vtkImageData* input, std::string& why)
{
  Internals& I = *this->Impl;
  if (!this->PropertyScene)
  {
    this->PropertyScene = vtkSmartPointer<vtkMCVolumeScene>::New();
  }
  I.Scene = mcv::SceneForProperty(this->Scene, this->VolumeProperty, this->PropertyScene);
  // ---- validate everything before any work -------------------------------------------------
  mcv::CameraFrame frame;
  if (!mcv::CheckScene(I.Scene, nullptr, why) ||
    !mcv::MakeCameraFrame(I.Scene->GetCamera(), frame, why))
  {
    return false;
  }
  if (!this->PrepareVolume(input, why))
  {
    return false;
  }
  const std::string firstHit = std::to_string(I.Scene->GetNumberOfIsosurfaces()) + " surface(s), " +
    (this->UseEmbree ? "Embree brick grid" : "plain cell marching");
  if (!mcv::MakeSnapshot(I.Scene, I.Volume.DataRange(), I.Volume.MinimumSpacing(), firstHit,
        this->FirstHitOnly, I.Snap, why))
  {
    return false;
  }
  I.Isovalues.Count = I.Snap.SurfaceCount;
  std::ostringstream key;
  for (int k = 0; k < I.Snap.SurfaceCount; ++k)
  {
    I.Isovalues.Values[k] = I.Snap.Isovalues[k];
    I.IsovalueVector[k] = static_cast<float>(I.Snap.Isovalues[k]);
    key << I.Snap.Isovalues[k] << ";";
  }
  if (!I.SceneValid || key.str() != I.SceneKey)
  {
    if (!I.Embree.Build(I.Volume, I.Isovalues, why))
    {
      return false;
    }
    I.SceneKey = key.str();
    I.SceneValid = true;
  }
  this->ActiveBricks = I.Embree.GetActiveBrickCount();
  this->TotalBricks = I.Embree.GetBrickCount();
  if (this->UseEmbree)
  {
    // The plan names how much of the grid Embree visits.
    I.Snap.Plan.Decisions.front().Reason += " (" + std::to_string(this->ActiveBricks) + " of " +
      std::to_string(this->TotalBricks) + " bricks active)";
  }
  if (!I.PrepareEnvironmentSampling(I.Scene->GetEnvironment(), why))
  {
    return false;
  }
  I.Volume.SetExtinction(I.Scene->GetSettings());
  // The emission table only where the plan integrates emission.
  I.Volume.SetEmission(I.Runs(mcv::Step::Emission) ? I.Scene->GetSettings() : nullptr);
  I.DirectionTable = I.Snap.DirectionTable ? &mcv::DirectionTable() : nullptr;
  I.UseEmbree = this->UseEmbree;
  I.Reflections = 0;
  this->PlanDescription = I.Snap.Plan.Text();
  this->Statistics->SetPlanDescription(this->PlanDescription);
  this->Statistics->SetPlanJSON(I.Snap.Plan.JSON());
  return true;
}

bool vtkMCVolumeReferenceRenderer::PrepareVolume(vtkImageData* input, std::string& why)
{
  Internals& I = *this->Impl;
  const vtkMTimeType inputTime = input ? input->GetMTime() : 0;
  const vtkMTimeType matrixTime = this->VolumeMatrix ? this->VolumeMatrix->GetMTime() : 0;
  if (input == I.VolumeData && inputTime == I.VolumeTime && matrixTime <= I.VolumeTime)
  {
    return true;
  }
  I.VolumeData = nullptr;
  I.SceneValid = false;
  if (!I.Volume.Prepare(input, this->VolumeMatrix, why))
  {
    why = "Input volume: " + why;
    return false;
  }
  I.VolumeData = input;
  I.VolumeTime = std::max(inputTime, matrixTime);
  return true;
}

const char* vtkMCVolumeReferenceRenderer::ExplainPlan()
{
  this->PlanDescription.clear();
  if (this->GetNumberOfInputConnections(0) == 0)
  {
    vtkErrorMacro("No input volume.");
    return this->PlanDescription.c_str();
  }
  this->GetInputAlgorithm(0, 0)->Update();
  std::string why;
  if (!this->Prepare(vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0)), why))
  {
    vtkErrorMacro(<< why);
    this->PlanDescription.clear();
  }
  return this->PlanDescription.c_str();
}

vtkMCVolumeReferenceRenderer::Internals::ComposedPixel
vtkMCVolumeReferenceRenderer::Internals::Compose(int p) const
{
  ComposedPixel c;
  const PixelHit& hit = this->Hits[p];
  const mcv::Material& m = this->MaterialOf(hit.Surface);
  c.Fresnel =
    mcv::mcvFresnelSchlick(mcv::dot(hit.Normal, hit.View), mcv::mcvFresnelF0(m.Ior, m.F0));
  if (this->Runs(mcv::Step::BeautyDiffuse))
  {
    c.Beauty += this->Diffuse[p].Mean;
    c.BeautyVariance += this->Diffuse[p].VarianceOfMean();
  }
  if (this->Runs(mcv::Step::BeautySpecular))
  {
    c.Beauty += this->Specular[p].Mean;
    c.BeautyVariance += this->Specular[p].VarianceOfMean();
  }
  if (this->Runs(mcv::Step::AmbientOcclusion))
  {
    c.Occlusion = this->Occlusion[p].Mean.x;
    c.OcclusionVariance = this->Occlusion[p].VarianceOfMean().x;
  }
  // Layered SSS composited back to front: each layer already carries the path above it.
  for (int j = 0; j < this->Snap.Plan.Runs.SubsurfaceLayers(); ++j)
  {
    c.Subsurface += this->Subsurface[j][p].Mean;
    c.SubsurfaceVariance += this->Subsurface[j][p].VarianceOfMean();
  }
  const float w =
    mcv::mcvCompositeWeight(m.Transmissive, this->Snap.OpacityWeight, m.Opacity, c.Fresnel);
  const float ao = static_cast<float>(c.Occlusion);
  const dvec3 below =
    c.Subsurface + (this->Translucency.empty() ? dvec3(0.0) : this->Translucency[p]);
  c.Value =
    mcv::mcvComposite(ToFloat(c.Beauty), ao, ToFloat(below), w, ToFloat(this->EmissionOf(p)));
  c.Variance = ToDouble(mcv::mcvCompositeVariance(ToFloat(c.Beauty), ToFloat(c.BeautyVariance), ao,
    static_cast<float>(c.OcclusionVariance), ToFloat(c.SubsurfaceVariance), w));
  return c;
}

namespace
{
void Put(vtkFloatArray* a, int p, const dvec3& v)
{
  const float t[3] = { static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z) };
  a->SetTypedTuple(p, t);
}

// A Monte-Carlo RGB layer: the running means and the variances of the means.
void PutMoments(const mcv::LayerImage& out, mcv::Layer layer, const std::vector<Accumulator>& acc,
  const std::vector<PixelHit>& hits)
{
  for (size_t p = 0; p < hits.size(); ++p)
  {
    if (hits[p].Hit)
    {
      Put(out[layer], static_cast<int>(p), acc[p].Mean);
      Put(out.VarianceOf(layer), static_cast<int>(p), acc[p].VarianceOfMean());
    }
  }
}
} // namespace

void vtkMCVolumeReferenceRenderer::Internals::WriteFirstHitLayers(const mcv::LayerImage& out) const
{
  for (int p = 0; p < static_cast<int>(this->Hits.size()); ++p)
  {
    const PixelHit& hit = this->Hits[p];
    if (!hit.Hit)
    {
      continue;
    }
    const mcv::Material& m = this->MaterialOf(hit.Surface);
    Put(out[mcv::Layer::HitPosition], p, hit.Position);
    Put(out[mcv::Layer::HitNormal], p, ToDouble(hit.Normal));
    out[mcv::Layer::HitGradient]->SetValue(p, hit.Gradient);
    out[mcv::Layer::HitDepth]->SetValue(p, static_cast<float>(hit.Depth));
    out[mcv::Layer::HitSurface]->SetValue(p, static_cast<float>(hit.Surface));
    Put(out[mcv::Layer::Albedo], p, ToDouble(m.Kd + m.Ks));
  }
}

void vtkMCVolumeReferenceRenderer::Internals::WriteBeautyLayers(const mcv::LayerImage& out) const
{
  if (this->Runs(mcv::Step::BeautyDiffuse))
  {
    PutMoments(out, mcv::Layer::BeautyDiffuse, this->Diffuse, this->Hits);
  }
  if (this->Runs(mcv::Step::BeautySpecular))
  {
    PutMoments(out, mcv::Layer::BeautySpecular, this->Specular, this->Hits);
  }
}

void vtkMCVolumeReferenceRenderer::Internals::WriteAmbientOcclusionLayers(
  const mcv::LayerImage& out) const
{
  if (!this->Runs(mcv::Step::AmbientOcclusion))
  {
    return;
  }
  for (int p = 0; p < static_cast<int>(this->Hits.size()); ++p)
  {
    if (!this->Hits[p].Hit)
    {
      continue;
    }
    out[mcv::Layer::AmbientOcclusion]->SetValue(p, static_cast<float>(this->Occlusion[p].Mean.x));
    out.VarianceOf(mcv::Layer::AmbientOcclusion)
      ->SetValue(p, static_cast<float>(this->Occlusion[p].VarianceOfMean().x));
    // The bent normal is the normalised mean; its variance, to first order, the mean's over its
    // squared length.
    const Accumulator& bent = this->Bent[p];
    const double len = glm::length(bent.Mean);
    Put(
      out[mcv::Layer::BentNormal], p, len > 0.0 ? bent.Mean / len : ToDouble(this->Hits[p].Normal));
    Put(out.VarianceOf(mcv::Layer::BentNormal), p,
      len > 0.0 ? bent.VarianceOfMean() / (len * len) : dvec3(0.0));
  }
}

void vtkMCVolumeReferenceRenderer::Internals::WriteSubsurfaceLayers(
  const mcv::LayerImage& out) const
{
  for (int j = 0; j < this->Snap.Plan.Runs.SubsurfaceLayers(); ++j)
  {
    PutMoments(out, mcv::SubsurfaceLayer(j), this->Subsurface[j], this->Hits);
  }
}

void vtkMCVolumeReferenceRenderer::Internals::WriteEyePathLayers(const mcv::LayerImage& out) const
{
  for (int p = 0; p < static_cast<int>(this->Translucency.size()); ++p)
  {
    Put(out[mcv::Layer::Translucency], p, this->Translucency[p]);
  }
  for (int p = 0; p < static_cast<int>(this->Emission.size()); ++p)
  {
    Put(out[mcv::Layer::Emission], p, this->Emission[p]);
  }
}

// Composite (paper 6.4) with its variance and the Fresnel layer; misses show the environment.
void vtkMCVolumeReferenceRenderer::Internals::WriteCompositeLayers(const mcv::LayerImage& out) const
{
  vtkFloatArray* variance = out.VarianceOf(mcv::Layer::Composite);
  for (int p = 0; p < static_cast<int>(this->Hits.size()); ++p)
  {
    const PixelHit& hit = this->Hits[p];
    if (!hit.Hit)
    {
      const dvec3 background = this->EmissionOf(p) +
        (this->Snap.ShowBackground ? this->Radiance(ToFloat(hit.RayDirection)) : dvec3(0.0));
      const float rgba[4] = { static_cast<float>(background.x), static_cast<float>(background.y),
        static_cast<float>(background.z), this->Snap.ShowBackground ? 1.0f : 0.0f };
      out[mcv::Layer::Composite]->SetTypedTuple(p, rgba);
      continue;
    }
    out[mcv::Layer::Iterations]->SetValue(p, this->IterationsOf(p));
    const ComposedPixel c = this->Compose(p);
    out[mcv::Layer::BeautyFresnel]->SetValue(p, c.Fresnel);
    const float rgba[4] = { c.Value.x, c.Value.y, c.Value.z, 1.0f };
    out[mcv::Layer::Composite]->SetTypedTuple(p, rgba);
    if (variance)
    {
      Put(variance, p, c.Variance);
    }
  }
}

void vtkMCVolumeReferenceRenderer::WriteLayers(vtkImageData* output)
{
  Internals& I = *this->Impl;
  const auto start = Clock::now();
  const mcv::LayerImage out = mcv::MakeLayerImage(output, I.Width, I.Height, I.Snap.Plan.Runs,
    I.Snap.SamplesPerIteration, this->Statistics->GetIterations());
  I.WriteFirstHitLayers(out);
  I.WriteBeautyLayers(out);
  I.WriteAmbientOcclusionLayers(out);
  I.WriteSubsurfaceLayers(out);
  I.WriteEyePathLayers(out);
  I.WriteCompositeLayers(out);
  this->Statistics->AddPassTime(mcv::PassName(mcv::Pass::Composite),
    std::chrono::duration<double>(Clock::now() - start).count());
}

std::vector<std::vector<Accumulator>*> vtkMCVolumeReferenceRenderer::Internals::MomentSets()
{
  std::vector<std::vector<Accumulator>*> sets = { &this->Diffuse, &this->Specular, &this->Occlusion,
    &this->Bent };
  for (std::vector<Accumulator>& layer : this->Subsurface)
  {
    sets.push_back(&layer);
  }
  sets.erase(std::remove_if(sets.begin(), sets.end(),
               [](const std::vector<Accumulator>* set) { return set->empty(); }),
    sets.end());
  return sets;
}

std::vector<float> vtkMCVolumeReferenceRenderer::Internals::PackMoments()
{
  std::vector<float> records;
  for (const std::vector<Accumulator>* set : this->MomentSets())
  {
    records.resize(records.size() + mcv::kMomentRecord * set->size());
    float* r = records.data() + records.size() - mcv::kMomentRecord * set->size();
    for (const Accumulator& m : *set)
    {
      mcv::WriteMomentRecord(m, r);
      r += mcv::kMomentRecord;
    }
  }
  return records;
}

void vtkMCVolumeReferenceRenderer::Internals::UnpackMoments(const std::vector<float>& records)
{
  const float* r = records.data();
  for (std::vector<Accumulator>* set : this->MomentSets())
  {
    for (Accumulator& m : *set)
    {
      m = mcv::ReadMomentRecord(r);
      r += mcv::kMomentRecord;
    }
  }
}

double vtkMCVolumeReferenceRenderer::MergeRanks(vtkImageData* output, bool keep)
{
  Internals& I = *this->Impl;
  const auto start = Clock::now();
  double error = -1.0;
  if (I.Partition.SplitsTiles())
  {
    // The ranks' rows, put together on the root: the render's output, or the image to estimate
    // on.
    this->WriteLayers(output);
    vtkNew<vtkImageData> whole;
    this->Statistics->AddMerge(mcv::GatherImageRows(I.Partition, output, I.Rows.Total, whole));
    if (I.Partition.IsRoot() && keep)
    {
      output->ShallowCopy(whole);
    }
    else if (I.Partition.IsRoot())
    {
      error = mcv::ErrorOverTarget(whole, I.Scene->GetSettings());
    }
  }
  else
  {
    error = this->MergeMoments(output, keep);
  }
  this->Statistics->AddPassTime(
    mcv::kMergeTime, std::chrono::duration<double>(Clock::now() - start).count());
  return error;
}

double vtkMCVolumeReferenceRenderer::MergeMoments(vtkImageData* output, bool keep)
{
  Internals& I = *this->Impl;
  double error = -1.0;
  std::vector<float> records = I.PackMoments();
  this->Statistics->AddMerge(mcv::ReduceMomentsToRoot(I.Partition, records));
  if (keep)
  {
    if (I.Partition.IsRoot())
    {
      I.UnpackMoments(records);
    }
    this->WriteLayers(output);
  }
  else if (I.Partition.IsRoot())
  {
    // The estimate from the merged moments; the root goes on from its own, kept in double.
    std::vector<std::vector<Accumulator>> own;
    for (const std::vector<Accumulator>* set : I.MomentSets())
    {
      own.push_back(*set);
    }
    I.UnpackMoments(records);
    this->WriteLayers(output);
    error = mcv::ErrorOverTarget(output, I.Scene->GetSettings());
    size_t k = 0;
    for (std::vector<Accumulator>* set : I.MomentSets())
    {
      *set = std::move(own[k++]);
    }
  }
  return error;
}

void vtkMCVolumeReferenceRenderer::RenderIterations(vtkImageData* output, double secondsBefore)
{
  Internals& I = *this->Impl;
  vtkMCVolumeRenderSettings* settings = I.Scene->GetSettings();
  const double budget = settings->GetTimeBudget();
  const int planned =
    budget > 0.0 || settings->GetTargetError() > 0.0 || settings->GetTargetRelativeError() > 0.0
    ? 0
    : settings->GetIterations();
  const auto start = Clock::now();
  auto elapsed = [&]
  { return secondsBefore + std::chrono::duration<double>(Clock::now() - start).count(); };
  // Global iterations per own iteration: by samples the ranks share them, by tiles each runs all.
  const int ranks = I.Partition.SampleRanks();
  auto iterate = [&](int it)
  {
    // Progress runs by iteration when their number is known, by time under a budget.
    const double base = planned > 0 ? 0.1 + 0.85 * it * ranks / planned : 0.1;
    const double span = planned > 0 ? 0.85 * ranks / planned : 0.0;
    // Adaptive sampling's full iterations are the single process's (same work in all).
    I.SelectPixels(I.Partition.GlobalIteration(it));
    if (I.Runs(mcv::Step::BeautyDiffuse) || I.Runs(mcv::Step::BeautySpecular))
    {
      I.RenderBeauty(base, span / 3);
    }
    if (I.Runs(mcv::Step::AmbientOcclusion))
    {
      I.RenderAmbientOcclusion(base + span / 3, span / 3);
    }
    if (I.Runs(mcv::Step::Subsurface))
    {
      I.RenderSubsurface(base + 2 * span / 3, span / 3);
    }
    this->Statistics->SetIterations((it + 1) * ranks);
    if (budget > 0.0)
    {
      this->UpdateProgress(std::min(0.95, 0.1 + 0.85 * elapsed() / budget));
    }
  };
  auto estimate = [&]
  {
    if (I.Partition.Distributed())
    {
      return this->MergeRanks(output, false);
    }
    this->WriteLayers(output);
    return mcv::ErrorOverTarget(output, settings);
  };
  std::string reason;
  const int iterations = mcv::RunProgressive(
    settings, 0, I.Snap.Plan.Runs.AnyMonteCarlo(), iterate, estimate, elapsed, reason, I.Partition);
  this->Statistics->SetIterations(iterations);
  this->Statistics->SetStopReason(reason);
  double samples = 0.0;
  for (const std::vector<Accumulator>* set : I.MomentSets())
  {
    for (size_t p = 0; set != &I.Bent && p < set->size(); ++p)
    {
      samples += (*set)[p].Count; // the bent normal's samples are AO's
    }
  }
  this->Statistics->SetSamplesPerRank(mcv::GatherFromEveryRank(I.Partition, samples));
}

bool vtkMCVolumeReferenceRenderer::PrepareRender(vtkImageData* input, std::string& why)
{
  Internals& I = *this->Impl;
  if (!this->Prepare(input, why))
  {
    return false;
  }
  const int* size = I.Scene->GetImageSize();
  I.Width = std::clamp(size[0], 1, 16384);
  I.Rows = I.Partition.RowsOf(std::clamp(size[1], 1, 16384));
  I.Height = I.Rows.Count;
  if (!mcv::CheckTileRows(I.Partition, I.Rows, why) ||
    !mcv::CheckImageMemory(I.Scene->GetSettings(), I.Width, I.Height, why))
  {
    return false;
  }
  this->UpdateProgress(0.0);
  I.Self = this;
  I.Environment = I.Scene->GetEnvironment();
  const int threads = I.Scene->GetSettings()->GetNumberOfThreads();
  I.Arena->initialize(threads > 0 ? threads : tbb::task_arena::automatic);
  return I.RenderFirstHit(I.Scene->GetCamera(), why);
}

int vtkMCVolumeReferenceRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const auto renderStart = Clock::now();
  Internals& I = *this->Impl;
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  this->Statistics->Reset();
  this->Statistics->SetRenderer("reference");
  I.Statistics = this->Statistics;
  I.Partition =
    mcv::RenderPartition::Of(this->Controller, this->Scene ? this->Scene->GetSettings() : nullptr);
  std::string why;
  tbb::task_arena arena; // sized by PrepareRender from the scene's settings
  I.Arena = &arena;
  // Every process learns whether any failed before the first collective step, so a missing file
  // on one node stops all of them with its message instead of leaving the others waiting.
  const bool prepared = this->PrepareRender(input, why);
  why = mcv::FirstFailure(I.Partition, prepared ? std::string() : why);
  if (!why.empty())
  {
    vtkErrorMacro(<< why);
    return 0;
  }
  const size_t pixels = static_cast<size_t>(I.Width) * I.Height;
  auto resetIf = [&](bool on, std::vector<Accumulator>& acc)
  { acc.assign(on ? pixels : 0, Accumulator()); };
  resetIf(I.Runs(mcv::Step::BeautyDiffuse), I.Diffuse);
  resetIf(I.Runs(mcv::Step::BeautySpecular), I.Specular);
  resetIf(I.Runs(mcv::Step::AmbientOcclusion), I.Occlusion);
  resetIf(I.Runs(mcv::Step::AmbientOcclusion), I.Bent);
  for (int j = 0; j < mcv::kMaxSubsurfaceLayers; ++j)
  {
    resetIf(I.Runs(mcv::SubsurfaceStep(j)), I.Subsurface[j]);
  }
  I.Active.clear();
  I.Translucency.clear();
  I.Emission.clear();
  if (I.Runs(mcv::Step::Translucency) || I.Runs(mcv::Step::Emission))
  {
    I.RenderEyePath(0.1, 0.0);
  }

  this->RenderIterations(output, std::chrono::duration<double>(Clock::now() - renderStart).count());
  this->Statistics->SetTotalInternalReflectionCount(I.Reflections);
  if (I.Partition.Distributed())
  {
    this->MergeRanks(output, true);
  }
  else
  {
    this->WriteLayers(output);
  }
  this->Statistics->MeasureLayers(output);
  this->Statistics->SetRenderTime(
    std::chrono::duration<double>(Clock::now() - renderStart).count());
  this->UpdateProgress(1.0);
  if (!this->Statistics->CheckFiniteLayers(why))
  {
    vtkErrorMacro(<< why);
    return 0;
  }
  return 1;
}

void vtkMCVolumeReferenceRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->Scene.GetPointer() << "\n";
  os << indent << "VolumeMatrix: " << this->VolumeMatrix.GetPointer() << "\n";
  os << indent << "UseEmbree: " << this->UseEmbree << "\n";
  os << indent << "Controller: " << this->Controller.GetPointer() << "\n";
  os << indent << "FirstHitOnly: " << this->FirstHitOnly << "\n";
  os << indent << "Statistics:\n";
  this->Statistics->PrintSelf(os, indent.GetNextIndent());
}
