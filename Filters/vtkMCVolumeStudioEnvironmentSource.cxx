#include "vtkMCVolumeStudioEnvironmentSource.h"

#include "mcvShading.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMCVolumeStudioEnvironmentSource);

namespace
{
struct Light
{
  double Direction[3];
  double Radius;
  double Rgb[3];
};

const Light kLights[] = {
  { { -0.3, -1.0, 0.8 }, 0.35, { 9.0, 8.2, 7.0 } },
  { { 0.9, 0.6, 0.3 }, 0.25, { 3.0, 4.2, 6.0 } },
  { { 0.0, 0.0, 1.0 }, 0.6, { 0.5, 0.5, 0.55 } },
};

// Inside a disc of angular radius r about the light, with a logistic edge 0.15 r wide.
double DiscWeight(const double w[3], const Light& light)
{
  double d[3] = { light.Direction[0], light.Direction[1], light.Direction[2] };
  vtkMath::Normalize(d);
  const double angle = std::acos(std::clamp(vtkMath::Dot(w, d), -1.0, 1.0));
  return 1.0 / (1.0 + std::exp((angle - light.Radius) / (0.15 * light.Radius)));
}
} // namespace

vtkMCVolumeStudioEnvironmentSource::vtkMCVolumeStudioEnvironmentSource()
{
  this->SetNumberOfInputPorts(0);
}

void vtkMCVolumeStudioEnvironmentSource::Radiance(const double direction[3], double rgb[3])
{
  double w[3] = { direction[0], direction[1], direction[2] };
  const double z = vtkMath::Normalize(w) > 0.0 ? w[2] : 0.0;
  // Backdrop: brighter towards the horizon above it, a dim warm floor below.
  static const double sky[3] = { 0.8, 0.9, 1.0 }, floor[3] = { 1.0, 0.9, 0.8 };
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = z > 0.0 ? 0.04 + 0.10 * (1.0 - z) * sky[c] : 0.05 * floor[c] * (1.0 + z);
  }
  for (const Light& light : kLights)
  {
    const double weight = DiscWeight(w, light);
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] += weight * light.Rgb[c];
    }
  }
}

int vtkMCVolumeStudioEnvironmentSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* info = outputVector->GetInformationObject(0);
  int extent[6] = { 0, this->Width - 1, 0, this->Height - 1, 0, 0 };
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 3);
  return 1;
}

int vtkMCVolumeStudioEnvironmentSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector);
  output->SetDimensions(this->Width, this->Height, 1);
  vtkNew<vtkFloatArray> radiance;
  radiance->SetName("radiance");
  radiance->SetNumberOfComponents(3);
  radiance->SetNumberOfTuples(static_cast<vtkIdType>(this->Width) * this->Height);
  for (int y = 0; y < this->Height; ++y)
  {
    for (int x = 0; x < this->Width; ++x)
    {
      // The environment's own parameterisation at rotation 0; row 0 is the bottom of a VTK image,
      // v = 0 the top row.
      const mcv::vec3 d = mcv::mcvEquirectToDirection(
        mcv::vec2(static_cast<float>((x + 0.5) / this->Width),
          static_cast<float>((this->Height - 1 - y + 0.5) / this->Height)),
        0.0f);
      const double w[3] = { d.x, d.y, d.z };
      double rgb[3];
      Radiance(w, rgb);
      radiance->SetTuple(static_cast<vtkIdType>(y) * this->Width + x, rgb);
    }
  }
  output->GetPointData()->SetScalars(radiance);
  return 1;
}

void vtkMCVolumeStudioEnvironmentSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Width: " << this->Width << "\n";
  os << indent << "Height: " << this->Height << "\n";
}
