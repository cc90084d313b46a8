#include "vtkMCVolumeReferenceRenderer.h"

#include "mcvDirectionTable.h"
#include "mcvEmbreeBrickScene.h"
#include "mcvLayerStatistics.h"
#include "mcvProgressiveSchedule.h"
#include "mcvReferenceVolume.h"
#include "mcvSceneCheck.h"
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
#include "vtkMatrix4x4.h"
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

// Depth written where a pixel hits nothing (finite, as compositors expect; Blender's convention).
constexpr double kMissDepth = 1e10;
// Secondary rays start this far (in units of the smallest spacing) from the point they leave, so
// that the root they start on is not found again.
constexpr double kRayOffsetVoxels = 1e-3;
// A subsurface exit path that crosses more surfaces than this is taken as absorbed.
constexpr int kMaxExitCrossings = 64;


mcv::vec3 ToFloat(const dvec3& v)
{
  return mcv::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}
dvec3 ToDouble(const mcv::vec3& v)
{
  return dvec3(v.x, v.y, v.z);
}

// Running mean and M2 of an RGB estimate (Welford), in double so that long accumulations do not
// drift.
struct Accumulator
{
  double Count = 0.0;
  dvec3 Mean{ 0.0 };
  dvec3 M2{ 0.0 };
  void Add(const dvec3& x)
  {
    this->Count += 1.0;
    const dvec3 d = x - this->Mean;
    this->Mean += d / this->Count;
    this->M2 += d * (x - this->Mean);
  }
  // Variance of the mean, per channel.
  dvec3 VarianceOfMean() const
  {
    return this->Count > 1.0 ? this->M2 / (this->Count * (this->Count - 1.0)) : dvec3(0.0);
  }
};

struct SurfaceModel
{
  mcv::vec3 Kd, Ks, Kt;
  float S, Q, Ior, F0, Opacity, GradientScale;
  bool Transmissive;
};

struct PixelHit
{
  bool Hit = false;
  int Surface = -1;
  dvec3 Position{ 0.0 };
  dvec3 RayDirection{ 0.0 };
  mcv::vec3 Normal{ 0.0f };
  mcv::vec3 View{ 0.0f };
  float Gradient = 0.0f;
  double Depth = kMissDepth;
};
} // namespace

struct vtkMCVolumeReferenceRenderer::Internals
{
  mcvref::ReferenceVolume Volume;
  mcvref::EmbreeBrickScene Embree;
  mcvref::Isovalues Isovalues;
  std::vector<SurfaceModel> Surfaces;
  vtkMTimeType VolumeTime = 0;
  vtkImageData* VolumeData = nullptr;
  std::string SceneKey;
  bool SceneValid = false;

  std::vector<PixelHit> Hits;
  std::vector<Accumulator> Diffuse, Specular, Occlusion, Subsurface;
  std::vector<Accumulator> Bent; // mean of (direction if open, else 0)
  std::map<std::string, double> PassTimes;

  int Width = 0, Height = 0;
  unsigned Seed = 0;
  const std::vector<mcv::vec3>* DirectionTable = nullptr; // the paper's table, when chosen
  int Estimator = MCV_ESTIMATOR_UNBIASED;
  float LobeThreshold = 0.1f;
  double RayOffset = 1e-3;
  bool UseEmbree = true;
  bool RunDiffuse = false, RunSpecular = false, RunAO = false, RunSSS = false;
  int Nd = 0, Ns = 0, Nao = 0, Np = 0, Nsec = 1;
  double AORadius = 0.0;
  bool FastSSS = false;
  std::atomic<long> Reflections{ 0 };
  vtkMCVolumeReferenceRenderer* Self = nullptr;
  vtkMCVolumeEnvironment* Environment = nullptr;
  tbb::task_arena* Arena = nullptr;

  // One method per pass (DESIGN 2.4), each looping over the pixels in parallel.
  template <typename Body>
  void ForPixels(const char* pass, double progressBase, double progressSpan, Body&& body);
  bool RenderFirstHit(vtkCamera* camera, std::string& why);
  void RenderBeauty(int iteration, double progressBase, double progressSpan);
  void RenderAmbientOcclusion(int iteration, double progressBase, double progressSpan);
  void RenderSubsurface(int iteration, double progressBase, double progressSpan);
  dvec3 Radiance(const mcv::vec3& direction) const;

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
  bool OpacityWeight = false;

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
  // The uniform direction r_S every sampler starts from: hashed, or from the paper's table.
  mcv::vec3 Direction(int pixel, unsigned sample, unsigned dim) const
  {
    const auto key = static_cast<unsigned>(pixel);
    return this->DirectionTable ? (*this->DirectionTable)[mcv::mcvDirectionTableIndex(key, sample, dim, this->Seed)]
                                : mcv::mcvRandomDirection(key, sample, dim, this->Seed);
  }
  // Shading normal at a world point, turned towards `towards` (eq 8), with the signed magnitude.
  mcv::vec3 NormalAt(const dvec3& world, const mcv::vec3& towards, float& signedGradient) const
  {
    const mcvref::Ray r = this->Volume.WorldToIndexRay(world, dvec3(0.0));
    const dvec3 g = this->Volume.WorldGradient(r.Origin);
    // Threshold relative to the data: a gradient 1e-9 of the range per voxel is numerically flat.
    const double range = this->Volume.DataRange()[1] - this->Volume.DataRange()[0];
    const float minGradient =
      static_cast<float>(1e-9 * range / this->Volume.MinimumSpacing());
    return mcv::mcvShadingNormal(ToFloat(g), towards, minGradient, signedGradient);
  }
};

template <typename Body>
void vtkMCVolumeReferenceRenderer::Internals::ForPixels(
  const char* pass, double progressBase, double progressSpan, Body&& body)
{
  // Rows in chunks so that progress can be reported from this thread; pixels are independent,
  // so the result does not depend on how the work is split.
  const auto start = Clock::now();
  const int W = this->Width, H = this->Height;
  const int chunkRows = std::max(1, 8192 / W);
  for (int y0 = 0; y0 < H; y0 += chunkRows)
  {
    const int y1 = std::min(H, y0 + chunkRows);
    this->Arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(y0 * W, y1 * W, 64),
        [&](const tbb::blocked_range<int>& r) {
          for (int p = r.begin(); p != r.end(); ++p)
          {
            body(p);
          }
        });
    });
    this->Self->UpdateProgress(progressBase + progressSpan * y1 / H);
  }
  this->PassTimes[pass] += std::chrono::duration<double>(Clock::now() - start).count();
}

dvec3 vtkMCVolumeReferenceRenderer::Internals::Radiance(const mcv::vec3& d) const
{
  double dir[3] = { d.x, d.y, d.z }, rgb[3];
  this->Environment->Radiance(dir, rgb);
  return dvec3(rgb[0], rgb[1], rgb[2]);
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
  const double aspect = static_cast<double>(W) / H;
  const double halfHeight = frame.HalfHeight;
  this->ForPixels("first-hit", 0.0, 0.1, [&](int p) {
    const int x = p % W, y = p / W;
    const double sx = (2.0 * (x + 0.5) / W - 1.0) * halfHeight * aspect;
    const double sy = (2.0 * (y + 0.5) / H - 1.0) * halfHeight;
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
      // Entering the box from the empty exterior: inside a surface already means a cap there
      // (the lowest such isovalue is the outermost surface).
      const double s = this->Volume.Sample(ray.Origin + b0 * ray.Direction);
      for (int k = 0; k < this->Isovalues.Count; ++k)
      {
        if (s >= this->Isovalues.Values[k] && (!found || this->Isovalues.Values[k] < this->Isovalues.Values[c.Surface]))
        {
          c.T = b0;
          c.Surface = k;
          found = true;
        }
      }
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
void vtkMCVolumeReferenceRenderer::Internals::RenderBeauty(int it, double base, double span)
{
  this->ForPixels("beauty", base, span, [&](int p) {
    const PixelHit& hit = this->Hits[p];
    if (!hit.Hit)
    {
      return;
    }
    const SurfaceModel& m = this->Surfaces[hit.Surface];
    for (int j = 0; this->RunDiffuse && j < this->Nd; ++j)
    {
      const unsigned index = static_cast<unsigned>(it * this->Nd + j);
      mcv::vec3 dir;
      const mcv::vec3 w = mcv::mcvSampleDiffuse(hit.Normal, m.Kd, this->Direction(p, index, MCV_DIM_DIFFUSE), this->Estimator, dir);
      this->Diffuse[p].Add(w.x + w.y + w.z > 0.0f ? ToDouble(w) * this->Radiance(dir) : dvec3(0.0));
    }
    const float s = m.GradientScale > 0.0f ? m.S * std::abs(hit.Gradient) * m.GradientScale : m.S;
    for (int j = 0; this->RunSpecular && j < this->Ns; ++j)
    {
      const unsigned index = static_cast<unsigned>(it * this->Ns + j);
      mcv::vec3 dir;
      const mcv::vec3 w = mcv::mcvSampleSpecular(hit.Normal, hit.View, m.Ks, s, this->LobeThreshold,
        this->Direction(p, index, MCV_DIM_SPECULAR), this->Estimator, dir);
      this->Specular[p].Add(w.x + w.y + w.z > 0.0f ? ToDouble(w) * this->Radiance(dir) : dvec3(0.0));
    }
  });
}

// Ambient occlusion: uniform hemisphere rays that cross no surface within the radius.
void vtkMCVolumeReferenceRenderer::Internals::RenderAmbientOcclusion(int it, double base, double span)
{
  this->ForPixels("ao", base, span, [&](int p) {
    const PixelHit& hit = this->Hits[p];
    if (!hit.Hit)
    {
      return;
    }
    for (int j = 0; j < this->Nao; ++j)
    {
      const unsigned index = static_cast<unsigned>(it * this->Nao + j);
      const mcv::vec3 dir = mcv::mcvFlipToHemisphere(
        this->Direction(p, index, MCV_DIM_AO),
        hit.Normal);
      const mcvref::Ray ray = this->Volume.WorldToIndexRay(hit.Position, ToDouble(dir));
      const bool open = !this->Occluded(ray, this->RayOffset, this->AORadius);
      this->Occlusion[p].Add(dvec3(open ? 1.0 : 0.0));
      this->Bent[p].Add(open ? ToDouble(dir) : dvec3(0.0));
    }
  });
}

// Subsurface scattering (paper 6.3): transmit in the f_t lobe, attenuate to the next crossing,
// bounce diffusely there, and leave the volume (accurate), or square the attenuation to the
// second hit and light it from the environment directly (fast).
void vtkMCVolumeReferenceRenderer::Internals::RenderSubsurface(int it, double base, double span)
{
  this->ForPixels("sss", base, span, [&](int p) {
    const PixelHit& hit = this->Hits[p];
    if (!hit.Hit || !this->Surfaces[hit.Surface].Transmissive)
    {
      return;
    }
    const SurfaceModel& m = this->Surfaces[hit.Surface];
    // Transmission axis: -v, or Snell's refraction (entering when the gradient was turned).
    mcv::vec3 axis = -hit.View;
    if (m.Ior != 1.0f && hit.Gradient != 0.0f)
    {
      const float etaRatio = hit.Gradient < 0.0f ? 1.0f / m.Ior : m.Ior;
      if (!mcv::mcvRefract(hit.View, hit.Normal, etaRatio, axis))
      {
        ++this->Reflections;
      }
    }
    for (int j = 0; j < this->Np; ++j)
    {
      const unsigned index = static_cast<unsigned>(it * this->Np + j);
      mcv::vec3 dir;
      const mcv::vec3 lobe = mcv::mcvSampleTransmission(axis, m.Kt, m.Q, this->LobeThreshold,
        this->Direction(p, index, MCV_DIM_SSS_LOBE), this->Estimator, dir);
      dvec3 value(0.0);
      if (lobe.x + lobe.y + lobe.z > 0.0f)
      {
        const mcvref::Ray ray = this->Volume.WorldToIndexRay(hit.Position, ToDouble(dir));
        mcvref::Crossing second;
        if (!this->Nearest(ray, this->RayOffset, std::numeric_limits<double>::infinity(), second))
        {
          // Nothing more to scatter from: the light shines straight through.
          value = ToDouble(lobe) * this->Transmittance(ray, 0.0, std::numeric_limits<double>::infinity()) *
            this->Radiance(dir);
        }
        else
        {
          const double t1 = this->Transmittance(ray, 0.0, second.T);
          const dvec3 x2 = hit.Position + second.T * ToDouble(dir);
          const SurfaceModel& m2 = this->Surfaces[second.Surface];
          float g2;
          const mcv::vec3 n2 = this->NormalAt(x2, -dir, g2);
          dvec3 sum(0.0);
          for (int k = 0; k < this->Nsec; ++k)
          {
            const unsigned sub = index * static_cast<unsigned>(this->Nsec) + static_cast<unsigned>(k);
            mcv::vec3 out;
            const mcv::vec3 wd = mcv::mcvSampleDiffuse(n2, m2.Kd, this->Direction(p, sub, MCV_DIM_SSS_DIFFUSE), this->Estimator, out);
            if (this->FastSSS)
            {
              sum += ToDouble(wd) * this->Radiance(out);
              mcv::vec3 spec;
              const mcv::vec3 ws = mcv::mcvSampleSpecular(n2, -dir, m2.Ks, m2.S, this->LobeThreshold,
                this->Direction(p, sub, MCV_DIM_SSS_SPECULAR),
                this->Estimator, spec);
              if (ws.x + ws.y + ws.z > 0.0f)
              {
                sum += ToDouble(ws) * this->Radiance(spec);
              }
              continue;
            }
            if (wd.x + wd.y + wd.z <= 0.0f)
            {
              continue;
            }
            // Leave the volume without turning; crossed surfaces filter by their kt.
            const mcvref::Ray exitRay = this->Volume.WorldToIndexRay(x2, ToDouble(out));
            dvec3 throughput = ToDouble(wd);
            double t = 0.0;
            int crossings = 0;
            for (;; ++crossings)
            {
              mcvref::Crossing c;
              if (crossings >= kMaxExitCrossings)
              {
                throughput = dvec3(0.0);
                break;
              }
              if (!this->Nearest(exitRay, t + this->RayOffset, std::numeric_limits<double>::infinity(), c))
              {
                throughput *= this->Transmittance(exitRay, t, std::numeric_limits<double>::infinity());
                break;
              }
              throughput *= this->Transmittance(exitRay, t, c.T) * ToDouble(this->Surfaces[c.Surface].Kt);
              t = c.T;
              if (throughput.x + throughput.y + throughput.z <= 0.0)
              {
                break;
              }
            }
            if (throughput.x + throughput.y + throughput.z > 0.0)
            {
              sum += throughput * this->Radiance(out);
            }
          }
          // Fast: the way back is taken to cost what the way in did, the medium's attenuation
          // and the first surface's kt once more (the paper squares the accumulated attenuation).
          const dvec3 back = this->FastSSS ? t1 * ToDouble(m.Kt) : dvec3(1.0);
          value = ToDouble(lobe) * t1 * back * sum / static_cast<double>(this->Nsec);
        }
      }
      this->Subsurface[p].Add(value);
    }
  });
}

vtkMCVolumeReferenceRenderer::vtkMCVolumeReferenceRenderer()
  : Settings(vtkSmartPointer<vtkMCVolumeRenderSettings>::New())
  , Environment(vtkSmartPointer<vtkMCVolumeEnvironment>::New())
  , Impl(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
}

vtkMCVolumeReferenceRenderer::~vtkMCVolumeReferenceRenderer() = default;

void vtkMCVolumeReferenceRenderer::SetCamera(vtkCamera* camera)
{
  if (this->Camera != camera)
  {
    this->Camera = camera;
    this->Modified();
  }
}
vtkCamera* vtkMCVolumeReferenceRenderer::GetCamera()
{
  return this->Camera;
}
void vtkMCVolumeReferenceRenderer::SetSettings(vtkMCVolumeRenderSettings* settings)
{
  if (this->Settings != settings)
  {
    this->Settings = settings;
    this->Modified();
  }
}
vtkMCVolumeRenderSettings* vtkMCVolumeReferenceRenderer::GetSettings()
{
  return this->Settings;
}
void vtkMCVolumeReferenceRenderer::SetEnvironment(vtkMCVolumeEnvironment* environment)
{
  if (this->Environment != environment)
  {
    this->Environment = environment;
    this->Modified();
  }
}
vtkMCVolumeEnvironment* vtkMCVolumeReferenceRenderer::GetEnvironment()
{
  return this->Environment;
}
void vtkMCVolumeReferenceRenderer::AddIsosurface(vtkMCVolumeIsosurface* surface)
{
  if (surface)
  {
    this->Isosurfaces.emplace_back(surface);
    this->Modified();
  }
}
void vtkMCVolumeReferenceRenderer::RemoveAllIsosurfaces()
{
  this->Isosurfaces.clear();
  this->Modified();
}
int vtkMCVolumeReferenceRenderer::GetNumberOfIsosurfaces()
{
  return static_cast<int>(this->Isosurfaces.size());
}
vtkMCVolumeIsosurface* vtkMCVolumeReferenceRenderer::GetIsosurface(int k)
{
  return k >= 0 && k < this->GetNumberOfIsosurfaces() ? this->Isosurfaces[k].GetPointer() : nullptr;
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
  for (vtkObject* o : std::initializer_list<vtkObject*>{ this->Camera, this->Settings,
         this->Environment, this->VolumeMatrix })
  {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  }
  for (auto& s : this->Isosurfaces)
  {
    t = std::max(t, s->GetMTime());
  }
  return t;
}

double vtkMCVolumeReferenceRenderer::GetPassTime(const char* pass)
{
  auto it = this->Impl->PassTimes.find(pass ? pass : "");
  return it == this->Impl->PassTimes.end() ? 0.0 : it->second;
}

double vtkMCVolumeReferenceRenderer::GetEstimatedRMSError(const char* layer)
{
  return mcv::EstimatedRMSError(this->GetOutput(), layer);
}

int vtkMCVolumeReferenceRenderer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkMCVolumeReferenceRenderer::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  const int w = std::clamp(this->ImageSize[0], 1, 16384);
  const int h = std::clamp(this->ImageSize[1], 1, 16384);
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
  vtkMCVolumeRenderSettings* s = this->Settings;
  if (!s->Validate(why))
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

bool vtkMCVolumeReferenceRenderer::Prepare(vtkImageData* input)
{
  Internals& I = *this->Impl;
  vtkMCVolumeRenderSettings* settings = this->Settings;
  // ---- validate everything before any work -------------------------------------------------
  std::string why;
  if (!this->Camera)
  {
    vtkErrorMacro("No camera: call SetCamera() before rendering.");
    return false;
  }
  if (!mcv::CheckScene(this->Isosurfaces, settings, this->Environment, nullptr, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  mcv::CameraFrame frame;
  if (!mcv::MakeCameraFrame(this->Camera, frame, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  const vtkMTimeType inputTime = input ? input->GetMTime() : 0;
  if (input != I.VolumeData || inputTime != I.VolumeTime ||
    (this->VolumeMatrix && this->VolumeMatrix->GetMTime() > I.VolumeTime))
  {
    I.VolumeData = nullptr;
    I.SceneValid = false;
    if (!I.Volume.Prepare(input, this->VolumeMatrix, why))
    {
      vtkErrorMacro("Input volume: " << why);
      return false;
    }
    I.VolumeData = input;
    I.VolumeTime = std::max(inputTime, this->VolumeMatrix ? this->VolumeMatrix->GetMTime() : 0);
  }
  const double* range = I.Volume.DataRange();
  if (!mcv::CheckScene(this->Isosurfaces, settings, this->Environment, range, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  I.Surfaces.clear();
  I.Isovalues.Count = static_cast<int>(this->Isosurfaces.size());
  std::ostringstream key;
  for (size_t k = 0; k < this->Isosurfaces.size(); ++k)
  {
    vtkMCVolumeIsosurface* s = this->Isosurfaces[k];
    const double c = s->GetValue();
    I.Isovalues.Values[k] = c;
    key << c << ";";
    const double* kd = s->GetDiffuse();
    const double* ks = s->GetSpecular();
    const double* kt = s->GetTransmission();
    // Exponents beyond float range are mirror (delta) lobes in the float model.
    auto exponent = [](double e) {
      return e > std::numeric_limits<float>::max() ? std::numeric_limits<float>::infinity()
                                                   : static_cast<float>(e);
    };
    I.Surfaces.push_back({ mcv::vec3(kd[0], kd[1], kd[2]), mcv::vec3(ks[0], ks[1], ks[2]),
      mcv::vec3(kt[0], kt[1], kt[2]), exponent(s->GetSpecularExponent()),
      exponent(s->GetTransmissionExponent()), static_cast<float>(s->GetIndexOfRefraction()),
      static_cast<float>(s->GetFresnelF0()), static_cast<float>(s->GetOpacity()),
      static_cast<float>(s->GetSpecularExponentGradientScale()), s->IsTransmissive() });
  }
  if (!I.SceneValid || key.str() != I.SceneKey)
  {
    if (!I.Embree.Build(I.Volume, I.Isovalues, why))
    {
      vtkErrorMacro(<< why);
      return false;
    }
    I.SceneKey = key.str();
    I.SceneValid = true;
  }
  this->ActiveBricks = I.Embree.GetActiveBrickCount();
  this->TotalBricks = I.Embree.GetBrickCount();
  I.Volume.SetExtinction(settings);

  I.Seed = settings->GetSeed();
  I.DirectionTable = settings->GetRandomDirections() == vtkMCVolumeRenderSettings::DIRECTIONS_TABLE
    ? &mcv::DirectionTable()
    : nullptr;
  I.Estimator = settings->GetEstimator() == vtkMCVolumeRenderSettings::PAPER
    ? MCV_ESTIMATOR_PAPER
    : MCV_ESTIMATOR_UNBIASED;
  I.LobeThreshold = static_cast<float>(settings->GetLobeThreshold());
  I.RayOffset = kRayOffsetVoxels * I.Volume.MinimumSpacing();
  I.UseEmbree = this->UseEmbree;
  I.Reflections = 0;

  // ---- the plan (DESIGN 1.9) ----------------------------------------------------------------
  const mcv::PassPlan plan = mcv::PlanPasses(this->Isosurfaces, settings,
    std::to_string(I.Isovalues.Count) + " surface(s), " +
      (this->UseEmbree ? "Embree brick grid (" + std::to_string(this->ActiveBricks) + " of " +
            std::to_string(this->TotalBricks) + " bricks active)"
                       : std::string("plain cell marching")),
    this->FirstHitOnly);
  I.RunDiffuse = plan.Diffuse;
  I.RunSpecular = plan.Specular;
  I.RunAO = plan.AO;
  I.RunSSS = plan.SSS;
  this->PlanDescription = plan.Text();
  this->PlanJSON = plan.JSON();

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
  if (!this->Prepare(vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0))))
  {
    this->PlanDescription.clear();
  }
  return this->PlanDescription.c_str();
}

vtkMCVolumeReferenceRenderer::Internals::ComposedPixel vtkMCVolumeReferenceRenderer::Internals::Compose(
  int p) const
{
  ComposedPixel c;
  const PixelHit& hit = this->Hits[p];
  const SurfaceModel& m = this->Surfaces[hit.Surface];
  c.Fresnel = mcv::mcvFresnelSchlick(mcv::dot(hit.Normal, hit.View), mcv::mcvFresnelF0(m.Ior, m.F0));
  if (this->RunDiffuse)
  {
    c.Beauty += this->Diffuse[p].Mean;
    c.BeautyVariance += this->Diffuse[p].VarianceOfMean();
  }
  if (this->RunSpecular)
  {
    c.Beauty += this->Specular[p].Mean;
    c.BeautyVariance += this->Specular[p].VarianceOfMean();
  }
  if (this->RunAO)
  {
    c.Occlusion = this->Occlusion[p].Mean.x;
    c.OcclusionVariance = this->Occlusion[p].VarianceOfMean().x;
  }
  if (this->RunSSS)
  {
    c.Subsurface = this->Subsurface[p].Mean;
    c.SubsurfaceVariance = this->Subsurface[p].VarianceOfMean();
  }
  const double w = m.Transmissive ? (this->OpacityWeight ? m.Opacity : c.Fresnel) : 1.0;
  c.Value = mcv::mcvComposite(ToFloat(c.Beauty), static_cast<float>(c.Occlusion), ToFloat(c.Subsurface),
    static_cast<float>(w));
  c.Variance = w * w * (c.Occlusion * c.Occlusion * c.BeautyVariance + c.Beauty * c.Beauty * c.OcclusionVariance) +
    (1.0 - w) * (1.0 - w) * c.SubsurfaceVariance;
  return c;
}

// Composite (paper 6.4) and every layer of the plan written to the output image.
void vtkMCVolumeReferenceRenderer::RenderComposite(vtkImageData* output)
{
  Internals& I = *this->Impl;
  vtkMCVolumeRenderSettings* settings = this->Settings;
  const int W = I.Width, H = I.Height, pixels = W * H;
  const bool runDiffuse = I.RunDiffuse, runSpecular = I.RunSpecular, runAO = I.RunAO,
             runSSS = I.RunSSS;
  const int nd = I.Nd, ns = I.Ns, nao = I.Nao, np = I.Np;
  const bool anyMC = runDiffuse || runSpecular || runAO || runSSS;
  auto radiance = [&I](const mcv::vec3& d) { return I.Radiance(d); };
  const auto compositeStart = Clock::now();
  output->SetExtent(0, W - 1, 0, H - 1, 0, 0);
  output->SetOrigin(0, 0, 0);
  output->SetSpacing(1, 1, 1);
  vtkPointData* pd = output->GetPointData();
  pd->Initialize();
  output->GetFieldData()->Initialize();
  auto addArray = [&](const char* name, int components) {
    vtkNew<vtkFloatArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(pixels);
    a->Fill(0.0);
    pd->AddArray(a);
    return a.GetPointer();
  };
  auto addCount = [&](const char* name, int perIteration) {
    vtkNew<vtkIntArray> a;
    a->SetName(name);
    a->InsertNextValue(perIteration * this->IterationsRendered);
    output->GetFieldData()->AddArray(a);
  };
  vtkFloatArray* position = addArray("hit.position", 3);
  vtkFloatArray* normal = addArray("hit.normal", 3);
  vtkFloatArray* gradient = addArray("hit.gradient", 1);
  vtkFloatArray* depth = addArray("hit.depth", 1);
  vtkFloatArray* surface = addArray("hit.surface", 1);
  vtkFloatArray *diffuse = nullptr, *diffuseVar = nullptr, *specular = nullptr,
                *specularVar = nullptr, *fresnel = nullptr, *ao = nullptr, *aoVar = nullptr,
                *bent = nullptr, *bentVar = nullptr, *sss = nullptr, *sssVar = nullptr;
  if (runDiffuse)
  {
    diffuse = addArray("beauty.diffuse", 3);
    diffuseVar = addArray("beauty.diffuse.var", 3);
    addCount("beauty.diffuse.samples", nd);
  }
  if (runSpecular)
  {
    specular = addArray("beauty.specular", 3);
    specularVar = addArray("beauty.specular.var", 3);
    addCount("beauty.specular.samples", ns);
  }
  if (!this->FirstHitOnly)
  {
    fresnel = addArray("beauty.fresnel", 1);
  }
  if (runAO)
  {
    ao = addArray("ao", 1);
    aoVar = addArray("ao.var", 1);
    bent = addArray("ao.bent", 3);
    bentVar = addArray("ao.bent.var", 3);
    addCount("ao.samples", nao);
  }
  if (runSSS)
  {
    sss = addArray("sss", 3);
    sssVar = addArray("sss.var", 3);
    addCount("sss.samples", np);
  }
  vtkFloatArray* composite = addArray("composite", 4);
  vtkFloatArray* compositeVar = anyMC ? addArray("composite.var", 3) : nullptr;
  pd->SetActiveScalars("composite");

  const bool showBackground = settings->GetShowBackground();
  auto put3 = [](vtkFloatArray* a, int p, const dvec3& v) {
    if (a)
    {
      a->SetTypedTuple(p, std::array<float, 3>{ static_cast<float>(v.x), static_cast<float>(v.y),
                            static_cast<float>(v.z) }.data());
    }
  };
  for (int p = 0; p < pixels; ++p)
  {
    const PixelHit& hit = I.Hits[p];
    if (!hit.Hit)
    {
      depth->SetValue(p, static_cast<float>(kMissDepth));
      surface->SetValue(p, -1.0f);
      dvec3 background(0.0);
      if (showBackground)
      {
        background = radiance(ToFloat(hit.RayDirection));
      }
      const float rgba[4] = { static_cast<float>(background.x), static_cast<float>(background.y),
        static_cast<float>(background.z), showBackground ? 1.0f : 0.0f };
      composite->SetTypedTuple(p, rgba);
      if (ao)
      {
        ao->SetValue(p, 1.0f);
      }
      continue;
    }
    put3(position, p, hit.Position);
    put3(normal, p, ToDouble(hit.Normal));
    gradient->SetValue(p, hit.Gradient);
    depth->SetValue(p, static_cast<float>(hit.Depth));
    surface->SetValue(p, static_cast<float>(hit.Surface));
    const Internals::ComposedPixel c = I.Compose(p);
    if (fresnel)
    {
      fresnel->SetValue(p, c.Fresnel);
    }
    if (runDiffuse)
    {
      put3(diffuse, p, I.Diffuse[p].Mean);
      put3(diffuseVar, p, I.Diffuse[p].VarianceOfMean());
    }
    if (runSpecular)
    {
      put3(specular, p, I.Specular[p].Mean);
      put3(specularVar, p, I.Specular[p].VarianceOfMean());
    }
    if (runAO)
    {
      ao->SetValue(p, static_cast<float>(c.Occlusion));
      aoVar->SetValue(p, static_cast<float>(c.OcclusionVariance));
      // The bent normal is the normalised mean; its variance, to first order, the mean's over
      // its squared length.
      const double len = glm::length(I.Bent[p].Mean);
      put3(bent, p, len > 0.0 ? I.Bent[p].Mean / len : ToDouble(hit.Normal));
      put3(bentVar, p, len > 0.0 ? I.Bent[p].VarianceOfMean() / (len * len) : dvec3(0.0));
    }
    if (runSSS)
    {
      put3(sss, p, c.Subsurface);
      put3(sssVar, p, c.SubsurfaceVariance);
    }
    const float rgba[4] = { c.Value.x, c.Value.y, c.Value.z, 1.0f };
    composite->SetTypedTuple(p, rgba);
    put3(compositeVar, p, c.Variance);
  }
  I.PassTimes["composite"] = std::chrono::duration<double>(Clock::now() - compositeStart).count();
}

int vtkMCVolumeReferenceRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const auto renderStart = Clock::now();
  Internals& I = *this->Impl;
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  vtkMCVolumeRenderSettings* settings = this->Settings;
  I.PassTimes.clear();
  this->IterationsRendered = 0;

  if (!this->Prepare(input))
  {
    return 0;
  }
  const int W = std::clamp(this->ImageSize[0], 1, 16384);
  const int H = std::clamp(this->ImageSize[1], 1, 16384);
  const int pixels = W * H;
  I.Width = W;
  I.Height = H;
  const bool runDiffuse = I.RunDiffuse, runSpecular = I.RunSpecular, runAO = I.RunAO,
             runSSS = I.RunSSS;
  const bool fastSSS = settings->GetSubsurfaceMode() == vtkMCVolumeRenderSettings::SUBSURFACE_FAST;

  // ---- passes --------------------------------------------------------------------------------
  this->UpdateProgress(0.0);
  I.Self = this;
  I.Environment = this->Environment;
  const int threads = settings->GetNumberOfThreads();
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  I.Arena = &arena;
  std::string why;
  if (!I.RenderFirstHit(this->Camera, why))
  {
    vtkErrorMacro(<< why);
    return 0;
  }
  this->HitPixels = 0;
  this->FlaggedPixels = 0;
  for (const PixelHit& h : I.Hits)
  {
    this->HitPixels += h.Hit;
    this->FlaggedPixels += h.Hit && h.Gradient == 0.0f;
  }

  auto resetIf = [&](bool on, std::vector<Accumulator>& acc) {
    acc.assign(on ? pixels : 0, Accumulator());
  };
  resetIf(runDiffuse, I.Diffuse);
  resetIf(runSpecular, I.Specular);
  resetIf(runAO, I.Occlusion);
  resetIf(runSSS, I.Subsurface);
  resetIf(runAO, I.Bent);

  I.Nd = settings->GetDiffuseSamples();
  I.Ns = settings->GetSpecularSamples();
  I.Nao = settings->GetAmbientOcclusionRays();
  I.Np = settings->GetSubsurfacePrimarySamples();
  I.Nsec = settings->GetSubsurfaceSecondarySamples();
  I.AORadius = settings->GetAmbientOcclusionSteps() * settings->GetAmbientOcclusionStepSize() *
    I.Volume.MinimumSpacing();
  I.FastSSS = fastSSS;

  // ---- progressive iterations ----------------------------------------------------------------
  I.OpacityWeight = settings->GetCompositeWeight() == vtkMCVolumeRenderSettings::WEIGHT_OPACITY;
  const bool anyMC = runDiffuse || runSpecular || runAO || runSSS;
  mcv::ProgressiveSchedule schedule(settings);
  const double budget = settings->GetTimeBudget();
  const int planned = budget > 0.0 || settings->GetTargetError() > 0.0 ? 0 : settings->GetIterations();
  const auto mcStart = Clock::now();
  double estimate = -1.0;
  int it = 0;
  for (int batch = schedule.NextBatch(0, 0.0, 0.0, -1.0); anyMC && batch > 0;)
  {
    for (const int end = it + batch; it < end; ++it)
    {
      // Progress runs by iteration when their number is known, by time under a budget.
      const double base = planned > 0 ? 0.1 + 0.85 * it / planned : 0.1;
      const double span = planned > 0 ? 0.85 / planned : 0.0;
      if (runDiffuse || runSpecular)
      {
        I.RenderBeauty(it, base, span / 3);
      }
      if (runAO)
      {
        I.RenderAmbientOcclusion(it, base + span / 3, span / 3);
      }
      if (runSSS)
      {
        I.RenderSubsurface(it, base + 2 * span / 3, span / 3);
      }
      this->IterationsRendered = it + 1;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - renderStart).count();
    const double perIteration = std::chrono::duration<double>(Clock::now() - mcStart).count() / it;
    if (budget > 0.0)
    {
      this->UpdateProgress(std::min(0.95, 0.1 + 0.85 * elapsed / budget));
    }
    if (schedule.WantsError())
    {
      // The estimate the user gets afterwards, from the layers themselves.
      this->RenderComposite(output);
      estimate = mcv::EstimatedRMSError(output, "composite");
    }
    batch = schedule.NextBatch(it, elapsed, perIteration, estimate);
  }
  this->StopReason = anyMC ? schedule.StopReason() : "no Monte-Carlo pass";
  this->TotalInternalReflections = I.Reflections;

  this->RenderComposite(output);
  this->RenderTime = std::chrono::duration<double>(Clock::now() - renderStart).count();
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMCVolumeReferenceRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Camera: " << this->Camera.GetPointer() << "\n";
  os << indent << "Settings: " << this->Settings.GetPointer() << "\n";
  os << indent << "Environment: " << this->Environment.GetPointer() << "\n";
  os << indent << "Isosurfaces: " << this->Isosurfaces.size() << "\n";
  os << indent << "VolumeMatrix: " << this->VolumeMatrix.GetPointer() << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "UseEmbree: " << this->UseEmbree << "\n";
  os << indent << "FirstHitOnly: " << this->FirstHitOnly << "\n";
  os << indent << "IterationsRendered: " << this->IterationsRendered << "\n";
  os << indent << "RenderTime: " << this->RenderTime << "\n";
}
