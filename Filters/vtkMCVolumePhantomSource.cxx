#include "vtkMCVolumePhantomSource.h"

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
#include <cstring>
#include <new>

vtkStandardNewMacro(vtkMCVolumePhantomSource);

namespace
{
const char* const kNames[] = { "sphere", "skin-and-bone", "trilinear", "plane", "corner", "uniform",
  "trabecular" };

double Logistic(double x)
{
  return 1.0 / (1.0 + std::exp(-x));
}
} // namespace

vtkMCVolumePhantomSource::vtkMCVolumePhantomSource()
{
  this->SetNumberOfInputPorts(0);
}

bool vtkMCVolumePhantomSource::SetPhantomByName(const char* name)
{
  for (int i = SPHERE; i <= TRABECULAR; ++i)
  {
    if (name && std::strcmp(name, kNames[i]) == 0)
    {
      this->SetPhantom(i);
      return true;
    }
  }
  return false;
}

const char* vtkMCVolumePhantomSource::GetPhantomName(int phantom)
{
  return phantom >= SPHERE && phantom <= TRABECULAR ? kNames[phantom] : "unknown";
}

double vtkMCVolumePhantomSource::GetRadius()
{
  double extent = VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    extent = std::min(extent, (this->Dimensions[a] - 1) * this->Spacing[a]);
  }
  return 0.4 * extent;
}

double vtkMCVolumePhantomSource::Evaluate(double x, double y, double z)
{
  const double R = this->GetRadius();
  switch (this->Phantom)
  {
    case SPHERE:
      return 1000.0 * (1.0 - (x * x + y * y + z * z) / (R * R));
    case TRILINEAR:
      return x * y / R + z;
    case PLANE:
      return -z;
    case CORNER:
      return std::max(-x, -z);
    case UNIFORM:
      return 1.0;
    case TRABECULAR:
    {
      const double u = x / R, v = y / R, w = z / R;
      const double k = 2.0 * vtkMath::Pi() * 1.6;
      const double gyroid = std::sin(k * u) * std::cos(k * v) + std::sin(k * v) * std::cos(k * w) +
        std::sin(k * w) * std::cos(k * u);
      const double r = std::sqrt(u * u + v * v + w * w);
      const double lumps =
        std::sin(3.1 * u + 1.3) * std::sin(2.7 * v + 0.4) * std::sin(3.3 * w + 2.1);
      const double skin = Logistic((0.95 - r * (1.0 + 0.03 * lumps)) / 0.015);
      const double bone = Logistic((0.38 - std::abs(gyroid)) / 0.06) * Logistic((0.8 - r) / 0.015);
      // Where the tissue is cut away the bare bone rises to 2000 on its own, so it still crosses
      // both isovalues.
      const double cut = Logistic((-0.25 - u) / 0.02);
      return (1.0 - cut) * (1000.0 * skin + 1000.0 * bone) + cut * 2000.0 * bone;
    }
    default:
    {
      // A head-like scan (face towards -y, top +z): an ellipsoidal skin with a nose and a few
      // percent of lumpy noise at rho = 0.9, a skull shell between rho = 0.7 and 0.8 with two eye
      // sockets cut through it, soft tissue (1000) inside, bone 2000, air 0.
      const double u = x / R, v = y / R, w = z / R;
      const double lumps =
        std::sin(3.1 * u + 1.3) * std::sin(2.7 * v + 0.4) * std::sin(3.3 * w + 2.1) +
        0.35 * std::sin(11.3 * u + 0.5) * std::sin(9.1 * v + 1.0) * std::sin(10.7 * w + 0.3);
      const double nose =
        0.09 * std::exp(-(u * u / 0.006 + (w + 0.05) * (w + 0.05) / 0.02)) * Logistic(-v / 0.05);
      const double rhoSkin =
        std::sqrt(u * u + v * v / 0.85 + w * w / 1.25) * (1.0 + 0.025 * lumps) - nose;
      const double skin = Logistic((0.9 - rhoSkin) / 0.012);
      const double rhoBone = std::sqrt(u * u + v * v / 0.81 + w * w / 1.21) * (1.0 + 0.01 * lumps);
      double bone = Logistic((0.8 - rhoBone) / 0.012) - Logistic((0.7 - rhoBone) / 0.012);
      for (double side : { -1.0, 1.0 })
      {
        const double du = u - side * 0.27, dv = v + 0.66, dw = w - 0.1;
        bone *= Logistic((std::sqrt(du * du + dv * dv + dw * dw) / 0.17 - 1.0) / 0.08);
      }
      return 1000.0 * skin + 1000.0 * bone;
    }
  }
}

int vtkMCVolumePhantomSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  for (int a = 0; a < 3; ++a)
  {
    if (this->Dimensions[a] < 2 || !(this->Spacing[a] > 0.0))
    {
      vtkErrorMacro("Phantom dimensions must be >= 2 and spacing > 0 along every axis.");
      return 0;
    }
  }
  vtkInformation* info = outputVector->GetInformationObject(0);
  int extent[6] = { 0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0,
    this->Dimensions[2] - 1 };
  double origin[3];
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = -0.5 * (this->Dimensions[a] - 1) * this->Spacing[a];
  }
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  info->Set(vtkDataObject::SPACING(), this->Spacing, 3);
  info->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
  return 1;
}

int vtkMCVolumePhantomSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector);
  const int* d = this->Dimensions;
  output->SetDimensions(d[0], d[1], d[2]);
  output->SetSpacing(this->Spacing);
  double origin[3];
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = -0.5 * (d[a] - 1) * this->Spacing[a];
  }
  output->SetOrigin(origin);
  vtkNew<vtkFloatArray> values;
  values->SetName("density");
  // Allocated here, where a failure is an error: VTK's arrays abort on a size they cannot hold.
  const double voxels = static_cast<double>(d[0]) * d[1] * d[2];
  float* data = voxels * sizeof(float) < 0x1p62
    ? new (std::nothrow) float[static_cast<size_t>(voxels)]
    : nullptr;
  if (!data)
  {
    vtkErrorMacro("Could not allocate the phantom's " << d[0] << "x" << d[1] << "x" << d[2]
                                                      << " voxels (" << 4e-9 * voxels << " GB).");
    return 0;
  }
  values->SetArray(
    data, static_cast<vtkIdType>(voxels), 0, vtkAbstractArray::VTK_DATA_ARRAY_DELETE);
  float* out = values->GetPointer(0);
  for (int k = 0; k < d[2]; ++k)
  {
    for (int j = 0; j < d[1]; ++j)
    {
      for (int i = 0; i < d[0]; ++i)
      {
        *out++ = static_cast<float>(this->Evaluate(origin[0] + i * this->Spacing[0],
          origin[1] + j * this->Spacing[1], origin[2] + k * this->Spacing[2]));
      }
    }
  }
  output->GetPointData()->SetScalars(values);
  return 1;
}

void vtkMCVolumePhantomSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Phantom: " << GetPhantomName(this->Phantom) << "\n";
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Spacing: " << this->Spacing[0] << " " << this->Spacing[1] << " "
     << this->Spacing[2] << "\n";
}
