#include "mcvLayerTable.h"

#include "mcvShading.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <cstring>

namespace mcv
{
static_assert(kMissDepth == MCV_MISS_DEPTH, "one miss depth");

namespace
{
const char* const kPassNames[] = { "first-hit", "beauty", "ao", "sss", "eye-path", "composite" };
const char* const kStepNames[] = { "first-hit", "beauty.diffuse", "beauty.specular", "ao", "sss",
  "sss.1", "sss.2", "sss.3", "translucency", "emission", "composite" };
static_assert(sizeof(kPassNames) / sizeof(*kPassNames) == kPassCount, "a name per pass");
static_assert(
  sizeof(kStepNames) / sizeof(*kStepNames) == static_cast<int>(Step::Count), "a name per step");

const std::array<LayerInfo, kLayerCount> kLayers = { {
  { Layer::HitPosition, "hit.position", "XYZ", 0.0f, false, false, 0, Step::FirstHit,
    "world position of the first hit; 0 on a miss" },
  { Layer::HitNormal, "hit.normal", "XYZ", 0.0f, false, false, 0, Step::FirstHit,
    "shading normal g/|g| turned towards the viewer (eq 8)" },
  { Layer::HitGradient, "hit.gradient", "Y", 0.0f, false, false, 0, Step::FirstHit,
    "signed |g| (data units per world unit), negative when turned; 0 flags a zero gradient" },
  { Layer::HitDepth, "hit.depth", "Z", kMissDepth, false, false, 0, Step::FirstHit,
    "camera-space depth; 1e10 on a miss" },
  { Layer::HitSurface, "hit.surface", "Y", -1.0f, false, false, 0, Step::FirstHit,
    "surface index k, -1 on a miss" },
  { Layer::Albedo, "albedo", "RGB", 0.0f, false, false, 0, Step::FirstHit,
    "kd + ks of the first surface hit (a denoiser's guide); 0 on a miss" },
  { Layer::BeautyDiffuse, "beauty.diffuse", "RGB", 0.0f, true, true, 3, Step::BeautyDiffuse,
    "unshadowed diffuse environment lighting of the first hit" },
  { Layer::BeautySpecular, "beauty.specular", "RGB", 0.0f, true, true, 3, Step::BeautySpecular,
    "unshadowed specular environment lighting of the first hit" },
  { Layer::BeautyFresnel, "beauty.fresnel", "Y", 0.0f, false, false, 0, Step::Composite,
    "Schlick Fresnel of the first hit" },
  { Layer::AmbientOcclusion, "ao", "Y", 1.0f, true, true, 1, Step::AmbientOcclusion,
    "fraction of hemisphere rays that cross no surface within R; 1 on a miss" },
  { Layer::BentNormal, "ao.bent", "XYZ", 0.0f, true, false, 3, Step::AmbientOcclusion,
    "bent normal (normalised mean of the open directions)" },
  { Layer::Subsurface, "sss", "RGB", 0.0f, true, true, 3, Step::Subsurface,
    "subsurface scattering (accurate or fast variant) below the first hit" },
  { Layer::Subsurface1, "sss.1", "RGB", 0.0f, true, true, 3, Step::Subsurface1,
    "subsurface scattering below the eye path's 2nd transmissive crossing, times the path above "
    "it and 1 - w there (layered SSS: composited with sss by adding)" },
  { Layer::Subsurface2, "sss.2", "RGB", 0.0f, true, true, 3, Step::Subsurface2,
    "the same below the 3rd transmissive crossing" },
  { Layer::Subsurface3, "sss.3", "RGB", 0.0f, true, true, 3, Step::Subsurface3,
    "the same below the 4th transmissive crossing" },
  { Layer::Translucency, "translucency", "RGB", 0.0f, false, false, 0, Step::Translucency,
    "environment seen through every transmissive surface behind the first hit (each filtering "
    "by its kt and weight, refracting where eta != 1) and the medium" },
  { Layer::Emission, "emission", "RGB", 0.0f, false, false, 0, Step::Emission,
    "light the volume emits (epsilon(s)) that reaches the eye through the medium, in front of "
    "the first hit (the whole ray on a miss) and along the path through transmissive surfaces" },
  { Layer::Composite, "composite", "RGBA", 0.0f, true, false, 3, Step::Composite,
    "w beauty ao + (1 - w) (sss + sss.1 + ... + translucency) + emission; misses show the "
    "environment" },
  { Layer::Iterations, "iterations", "Y", 0.0f, false, false, 0, Step::Composite,
    "progressive iterations that sampled the pixel (adaptive sampling skips pixels whose error "
    "is already small); each adds a layer's samples per iteration" },
} };
constexpr const char* kVarianceSuffix = ".var";
} // namespace

const char* PassName(Pass pass)
{
  return kPassNames[static_cast<int>(pass)];
}

const char* StepName(Step step)
{
  return kStepNames[static_cast<int>(step)];
}

const std::array<LayerInfo, kLayerCount>& Layers()
{
  return kLayers;
}

const LayerInfo& Info(Layer layer)
{
  return kLayers[static_cast<int>(layer)];
}

std::string VarianceName(Layer layer)
{
  return std::string(Name(layer)) + kVarianceSuffix;
}

std::string SamplesName(Layer layer)
{
  return std::string(Name(layer)) + ".samples";
}

Layer SubsurfaceLayer(int j)
{
  return static_cast<Layer>(static_cast<int>(Layer::Subsurface) + j);
}

Step SubsurfaceStep(int j)
{
  return static_cast<Step>(static_cast<int>(Step::Subsurface) + j);
}

const LayerInfo* Find(const std::string& arrayName, bool* isVariance)
{
  for (const LayerInfo& info : kLayers)
  {
    const bool variance = info.MonteCarlo && arrayName == std::string(info.Name) + kVarianceSuffix;
    if (arrayName == info.Name || variance)
    {
      if (isVariance)
      {
        *isVariance = variance;
      }
      return &info;
    }
  }
  return nullptr;
}

bool Written(Layer layer, const StepSet& steps)
{
  // The composite's variance exists only when some Monte-Carlo step ran; its value always.
  return steps[Info(layer).WrittenBy];
}

LayerImage MakeLayerImage(vtkImageData* image, int width, int height, const StepSet& steps,
  const std::array<int, kLayerCount>& samplesPerIteration, int iterations)
{
  LayerImage out;
  out.Image = image;
  image->Initialize();
  image->SetExtent(0, width - 1, 0, height - 1, 0, 0);
  const vtkIdType pixels = static_cast<vtkIdType>(width) * height;
  vtkPointData* pd = image->GetPointData();
  auto add = [&](const std::string& name, int components, float fill)
  {
    vtkNew<vtkFloatArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(pixels);
    a->Fill(fill);
    pd->AddArray(a);
    return a.GetPointer();
  };
  for (const LayerInfo& info : kLayers)
  {
    const int i = static_cast<int>(info.Id);
    if (!Written(info.Id, steps))
    {
      continue;
    }
    out.Value[i] = add(info.Name, Components(info.Id), info.Miss);
    if (info.MonteCarlo && (info.Id != Layer::Composite || steps.AnyMonteCarlo()))
    {
      out.Variance[i] = add(VarianceName(info.Id), info.VarianceComponents, 0.0f);
    }
    if (info.CountsSamples)
    {
      vtkNew<vtkIntArray> count;
      count->SetName(SamplesName(info.Id).c_str());
      count->InsertNextValue(samplesPerIteration[i] * iterations);
      image->GetFieldData()->AddArray(count);
    }
  }
  pd->SetActiveScalars(Name(Layer::Composite));
  return out;
}
} // namespace mcv
