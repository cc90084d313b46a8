#include "vtkMCVolumeLayerTable.h"

#include "mcvLayerTable.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkMCVolumeLayerTable);

static_assert(vtkMCVolumeLayerTable::NUMBER_OF_LAYERS == mcv::kLayerCount &&
    vtkMCVolumeLayerTable::COMPOSITE == static_cast<int>(mcv::Layer::Composite) &&
    vtkMCVolumeLayerTable::ALBEDO == static_cast<int>(mcv::Layer::Albedo),
  "the wrapped layer indices follow the table");

int vtkMCVolumeLayerTable::GetNumberOfLayers()
{
  return mcv::kLayerCount;
}

std::string vtkMCVolumeLayerTable::GetLayerName(int i)
{
  return i >= 0 && i < mcv::kLayerCount ? mcv::Layers()[i].Name : "";
}

std::string vtkMCVolumeLayerTable::GetChannels(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info ? info->Channels : "";
}

bool vtkMCVolumeLayerTable::IsMonteCarlo(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info && info->MonteCarlo;
}

bool vtkMCVolumeLayerTable::HasSampleCount(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info && info->CountsSamples;
}

std::string vtkMCVolumeLayerTable::GetVarianceName(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info && info->MonteCarlo ? mcv::VarianceName(info->Id) : "";
}

std::string vtkMCVolumeLayerTable::GetStep(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info ? mcv::StepName(info->WrittenBy) : "";
}

std::string vtkMCVolumeLayerTable::GetMeaning(const std::string& layer)
{
  const mcv::LayerInfo* info = mcv::Find(layer);
  return info ? info->Meaning : "";
}

void vtkMCVolumeLayerTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  for (const mcv::LayerInfo& info : mcv::Layers())
  {
    os << indent << info.Name << " (" << info.Channels << ", " << mcv::StepName(info.WrittenBy)
       << (info.MonteCarlo ? ", Monte-Carlo" : "") << ")\n";
  }
}
