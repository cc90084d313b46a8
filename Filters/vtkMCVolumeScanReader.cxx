#include "vtkMCVolumeScanReader.h"

#include "mcvReaderErrors.h"

#include "vtkImageData.h"
#include "vtkImageReader2.h"
#include "vtkMetaImageReader.h"
#include "vtkNrrdReader.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkXMLImageDataReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>

vtkStandardNewMacro(vtkMCVolumeScanReader);

vtkMCVolumeScanReader::~vtkMCVolumeScanReader()
{
  this->SetFileName(nullptr);
}

vtkImageData* vtkMCVolumeScanReader::GetOutput()
{
  return this->Output;
}

bool vtkMCVolumeScanReader::Read()
{
  this->Output = nullptr;
  this->ErrorMessage.clear();
  const std::string path = this->FileName ? this->FileName : "";
  if (path.empty())
  {
    this->ErrorMessage = "no volume file name given";
    return false;
  }
  if (!std::ifstream(path).good())
  {
    this->ErrorMessage = "cannot open volume file '" + path + "'";
    return false;
  }
  std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  vtkSmartPointer<vtkAlgorithm> reader;
  if (ext == ".mhd" || ext == ".mha")
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (ext == ".nrrd" || ext == ".nhdr")
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (ext == ".vti")
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else
  {
    this->ErrorMessage = "unsupported volume format '" + ext + "' of '" + path +
      "' (use .mhd, .mha, .nrrd, .nhdr or .vti)";
    return false;
  }
  mcvfilters::ReaderErrors errors(reader);
  reader->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (errors.Any() || !image || !image->GetPointData()->GetScalars() ||
    image->GetNumberOfPoints() == 0)
  {
    this->ErrorMessage = "cannot read volume '" + path + "'" +
      (errors.Any() ? ": " + errors.First() : std::string(": no voxels in the file"));
    return false;
  }
  this->Output = vtkSmartPointer<vtkImageData>::New();
  this->Output->ShallowCopy(image);
  return true;
}

void vtkMCVolumeScanReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
