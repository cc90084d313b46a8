#include "vtkMCVolumeEXRReader.h"

#include "mcvLayerTable.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>

#include <exception>
#include <map>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMCVolumeEXRReader);

namespace
{
// Order of a channel suffix within its layer, as the writer lays them out.
int ComponentOf(const std::string& suffix)
{
  static const std::map<std::string, int> order = { { "X", 0 }, { "Y", 1 }, { "Z", 2 }, { "R", 0 },
    { "G", 1 }, { "B", 2 }, { "A", 3 } };
  auto it = order.find(suffix);
  return it == order.end() ? -1 : it->second;
}

struct Layout
{
  int Width = 0, Height = 0;
  // layer -> (component -> channel name)
  std::map<std::string, std::map<int, std::string>> Layers;
};

bool ReadLayout(const std::string& path, Layout& layout, std::string& why)
{
  try
  {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    layout.Width = dw.max.x - dw.min.x + 1;
    layout.Height = dw.max.y - dw.min.y + 1;
    const std::string composite = mcv::Name(mcv::Layer::Composite);
    bool hasComposite = false;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    {
      hasComposite |= std::string(it.name()).rfind(composite + ".", 0) == 0;
    }
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    {
      const std::string name = it.name();
      const size_t dot = name.rfind('.');
      if (dot == std::string::npos)
      {
        if (hasComposite)
        {
          continue; // the writer's plain copy of the composite
        }
        layout.Layers[composite][ComponentOf(name)] = name;
        continue;
      }
      const std::string layer = name.substr(0, dot), suffix = name.substr(dot + 1);
      const int component = ComponentOf(suffix);
      if (component < 0)
      {
        why = "channel '" + name + "' has an unknown suffix";
        return false;
      }
      // Single-channel layers are Y or Z: component 0.
      layout.Layers[layer][component] = name;
    }
    for (auto& kv : layout.Layers)
    {
      if (kv.second.size() == 1 && kv.second.begin()->first != 0)
      {
        const std::string channel = kv.second.begin()->second;
        kv.second.clear();
        kv.second[0] = channel;
      }
    }
    return true;
  }
  catch (const std::exception& e)
  {
    why = e.what();
    return false;
  }
}
} // namespace

vtkMCVolumeEXRReader::vtkMCVolumeEXRReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkMCVolumeEXRReader::~vtkMCVolumeEXRReader()
{
  this->SetFileName(nullptr);
}

int vtkMCVolumeEXRReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Layout layout;
  this->ErrorMessage.clear();
  if (!this->FileName || !ReadLayout(this->FileName, layout, this->ErrorMessage))
  {
    this->ErrorMessage = "cannot read EXR '" + std::string(this->FileName ? this->FileName : "") +
      "': " + (this->ErrorMessage.empty() ? "no file name" : this->ErrorMessage);
    vtkErrorMacro(<< this->ErrorMessage);
    return 0;
  }
  int extent[6] = { 0, layout.Width - 1, 0, layout.Height - 1, 0, 0 };
  outputVector->GetInformationObject(0)->Set(
    vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  return 1;
}

int vtkMCVolumeEXRReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector);
  Layout layout;
  if (!ReadLayout(this->FileName, layout, this->ErrorMessage))
  {
    vtkErrorMacro("cannot read EXR '" << this->FileName << "': " << this->ErrorMessage);
    return 0;
  }
  const int W = layout.Width, H = layout.Height;
  output->SetExtent(0, W - 1, 0, H - 1, 0, 0);
  try
  {
    Imf::InputFile file(this->FileName);
    const Imath::Box2i dw = file.header().dataWindow();
    std::map<std::string, std::vector<float>> planes;
    Imf::FrameBuffer frame;
    for (const auto& layer : layout.Layers)
    {
      for (const auto& channel : layer.second)
      {
        std::vector<float>& plane = planes[channel.second];
        plane.assign(static_cast<size_t>(W) * H, 0.0f);
        char* base = reinterpret_cast<char*>(plane.data()) -
          (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * W) * sizeof(float);
        frame.insert(
          channel.second, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * W));
      }
    }
    file.setFrameBuffer(frame);
    file.readPixels(dw.min.y, dw.max.y);
    for (const auto& layer : layout.Layers)
    {
      const int components = layer.second.rbegin()->first + 1;
      vtkNew<vtkFloatArray> array;
      array->SetName(layer.first.c_str());
      array->SetNumberOfComponents(components);
      array->SetNumberOfTuples(static_cast<vtkIdType>(W) * H);
      array->Fill(0.0);
      for (const auto& channel : layer.second)
      {
        const std::vector<float>& plane = planes[channel.second];
        for (int y = 0; y < H; ++y)
        {
          for (int x = 0; x < W; ++x)
          {
            array->SetComponent(static_cast<vtkIdType>(y) * W + x, channel.first,
              plane[static_cast<size_t>(H - 1 - y) * W + x]);
          }
        }
      }
      output->GetPointData()->AddArray(array);
    }
    for (auto it = file.header().begin(); it != file.header().end(); ++it)
    {
      const std::string name = it.name();
      const auto* value = dynamic_cast<const Imf::IntAttribute*>(&it.attribute());
      if (value && name.rfind("mcvolume/", 0) == 0)
      {
        vtkNew<vtkIntArray> count;
        count->SetName(name.substr(9).c_str());
        count->InsertNextValue(value->value());
        output->GetFieldData()->AddArray(count);
      }
    }
  }
  catch (const std::exception& e)
  {
    this->ErrorMessage = e.what();
    vtkErrorMacro("cannot read EXR '" << this->FileName << "': " << e.what());
    return 0;
  }
  if (output->GetPointData()->GetArray(mcv::Name(mcv::Layer::Composite)))
  {
    output->GetPointData()->SetActiveScalars(mcv::Name(mcv::Layer::Composite));
  }
  return 1;
}

void vtkMCVolumeEXRReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
