#include "vtkMCVolumeScanReader.h"

#include "mcvReaderErrors.h"

#include "mcvScanHeader.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkXMLImageDataReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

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
  this->DataFile = this->FileName ? this->FileName : "";
  const std::string path = this->FileName ? this->FileName : "";
  if (path.empty())
  {
    this->ErrorMessage = "no volume file name given";
    return false;
  }
  struct stat info;
  if (!std::ifstream(path).good() || ::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode))
  {
    this->ErrorMessage = "cannot open volume file '" + path + "'";
    return false;
  }
  std::string ext =
    path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::string why;
  const bool ok = ext == ".vti" ? this->ReadXML(path, why)
    : (ext == ".mhd" || ext == ".mha" || ext == ".nrrd" || ext == ".nhdr")
    ? this->ReadHeaderAndVoxels(path, ext == ".mhd" || ext == ".mha", why)
    : (why = "unsupported volume format '" + ext + "' (use .mhd, .mha, .nrrd, .nhdr or .vti)",
        false);
  if (!ok)
  {
    this->ErrorMessage = "cannot read volume '" + path + "': " + why;
    this->Output = nullptr;
  }
  return ok;
}

// MetaImage and NRRD by the project's own strict parsers (mcvScanHeader.h): no VTK reader sees
// an unchecked header.
bool vtkMCVolumeScanReader::ReadHeaderAndVoxels(
  const std::string& path, bool metaImage, std::string& why)
{
  constexpr std::streamsize kMaxHeader = 1 << 20;
  std::ifstream file(path, std::ios::binary);
  std::string text(static_cast<size_t>(kMaxHeader), '\0');
  file.read(&text[0], kMaxHeader);
  text.resize(static_cast<size_t>(file.gcount()));
  mcv::ScanHeader header;
  std::int64_t headerBytes = 0;
  if (!(metaImage ? mcv::ParseMetaImageHeader(text, path, header, headerBytes, why)
                  : mcv::ParseNrrdHeader(text, path, header, headerBytes, why)))
  {
    return false;
  }
  std::vector<unsigned char> bytes;
  if (!mcv::ReadScanVoxels(header, path, this->MemoryLimit, bytes, why))
  {
    return false;
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(header.Dims);
  image->SetSpacing(header.Spacing);
  image->SetOrigin(header.Origin);
  image->SetDirectionMatrix(header.Direction);
  image->AllocateScalars(header.ScalarType, 1);
  this->DataFile = header.DataFile;
  std::copy(bytes.begin(), bytes.end(), static_cast<unsigned char*>(image->GetScalarPointer()));
  this->Output = image;
  return true;
}

// VTK XML images through VTK's reader; its errors are collected, not printed.
bool vtkMCVolumeScanReader::ReadXML(const std::string& path, std::string& why)
{
  auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
  reader->SetFileName(path.c_str());
  mcvfilters::ReaderErrors errors(reader);
  reader->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (errors.Any() || !image || !image->GetPointData()->GetScalars() ||
    image->GetNumberOfPoints() == 0)
  {
    why = errors.Any() ? errors.First() : std::string("no voxels in the file");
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
  os << indent << "MemoryLimit: " << this->MemoryLimit << "\n";
}
