#include "vtkMCVolumeEXRWriter.h"

#include "mcvLayerTable.h"

#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cstdio>
#include <exception>
#include <string>
#include <unistd.h>

vtkStandardNewMacro(vtkMCVolumeEXRWriter);

vtkMCVolumeEXRWriter::~vtkMCVolumeEXRWriter()
{
  this->SetFileName(nullptr);
}

void vtkMCVolumeEXRWriter::AddHeaderString(const char* key, const char* value)
{
  if (key && value)
  {
    this->HeaderStrings.emplace_back(key, value);
    this->Modified();
  }
}

void vtkMCVolumeEXRWriter::ClearHeaderStrings()
{
  this->HeaderStrings.clear();
  this->Modified();
}

int vtkMCVolumeEXRWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

std::string vtkMCVolumeEXRWriter::ChannelSuffixes(const char* arrayName, int components)
{
  // The table's channels; a variance layer has its layer's (the composite's without alpha).
  bool variance = false;
  const mcv::LayerInfo* info = mcv::Find(arrayName ? arrayName : "", &variance);
  if (info)
  {
    const std::string channels = info->Channels;
    const size_t count = variance ? static_cast<size_t>(info->VarianceComponents) : channels.size();
    return static_cast<size_t>(components) == count ? channels.substr(0, count) : "";
  }
  // An array outside the table: by its component count.
  switch (components)
  {
    case 1:
      return "Y";
    case 3:
      return "RGB";
    case 4:
      return "RGBA";
    default:
      return "";
  }
}

namespace
{
// Every channel of every layer as its own top-to-bottom float plane (the composite twice: as its
// layer and as plain R G B A, so that any viewer shows the picture).
using Planes = std::vector<std::pair<std::string, std::vector<float>>>;

Planes ChannelPlanes(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  const int W = dims[0], H = dims[1];
  Planes planes;
  auto addPlanes = [&](vtkDataArray* a, const std::string& prefix, const std::string& suffixes)
  {
    for (size_t c = 0; c < suffixes.size(); ++c)
    {
      std::vector<float> plane(static_cast<size_t>(W) * H);
      for (int y = 0; y < H; ++y)
      {
        for (int x = 0; x < W; ++x)
        {
          plane[static_cast<size_t>(H - 1 - y) * W + x] = static_cast<float>(
            a->GetComponent(static_cast<vtkIdType>(y) * W + x, static_cast<int>(c)));
        }
      }
      planes.emplace_back(prefix + suffixes[c], std::move(plane));
    }
  };
  vtkPointData* pd = image->GetPointData();
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = pd->GetArray(i);
    const std::string suffixes = a && a->GetName()
      ? vtkMCVolumeEXRWriter::ChannelSuffixes(a->GetName(), a->GetNumberOfComponents())
      : std::string();
    if (suffixes.empty())
    {
      continue;
    }
    addPlanes(a, std::string(a->GetName()) + ".", suffixes);
    if (std::string(a->GetName()) == mcv::Name(mcv::Layer::Composite))
    {
      addPlanes(a, "", suffixes);
    }
  }
  return planes;
}
} // namespace

void vtkMCVolumeEXRWriter::WriteData()
{
  vtkImageData* image = vtkImageData::SafeDownCast(this->GetInput());
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No file name given for the EXR output.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  if (!image)
  {
    vtkErrorMacro("No layer image to write.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  int dims[3];
  image->GetDimensions(dims);
  const int W = dims[0], H = dims[1];
  if (W < 1 || H < 1 || dims[2] != 1)
  {
    vtkErrorMacro("The layer image must be a non-empty 2D image.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  Planes planes = ChannelPlanes(image);
  if (planes.empty())
  {
    vtkErrorMacro("The layer image has no layers to write.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  this->WritePlanes(planes, W, H, image->GetFieldData());
}

void vtkMCVolumeEXRWriter::WritePlanes(Planes& planes, int W, int H, vtkFieldData* fd)
{
  const std::string target = this->FileName;
  const std::string temporary = target + ".partial-" + std::to_string(::getpid());
  try
  {
    Imf::Header header(W, H);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& plane : planes)
    {
      header.channels().insert(plane.first, Imf::Channel(Imf::FLOAT));
    }
    for (int i = 0; fd && i < fd->GetNumberOfArrays(); ++i)
    {
      vtkIntArray* counts = vtkIntArray::SafeDownCast(fd->GetAbstractArray(i));
      if (counts && counts->GetName() && counts->GetNumberOfValues() > 0)
      {
        header.insert(
          std::string("mcvolume/") + counts->GetName(), Imf::IntAttribute(counts->GetValue(0)));
      }
    }
    for (const auto& kv : this->HeaderStrings)
    {
      header.insert("mcvolume/" + kv.first, Imf::StringAttribute(kv.second));
    }
    Imf::FrameBuffer frame;
    for (auto& plane : planes)
    {
      frame.insert(plane.first,
        Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.second.data()), sizeof(float),
          sizeof(float) * W));
    }
    {
      Imf::OutputFile file(temporary.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(H);
    }
    if (std::rename(temporary.c_str(), target.c_str()) != 0)
    {
      std::remove(temporary.c_str());
      vtkErrorMacro("Cannot write " << target << ": renaming the finished file failed.");
      this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    }
  }
  catch (const std::exception& e)
  {
    std::remove(temporary.c_str());
    vtkErrorMacro("Cannot write " << target << ": " << e.what());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
}

void vtkMCVolumeEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "HeaderStrings: " << this->HeaderStrings.size() << "\n";
}
