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
#include <sstream>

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
  std::string ext =
    path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  vtkSmartPointer<vtkAlgorithm> reader;
  if ((ext == ".mhd" || ext == ".mha") && !this->CheckMetaImageHeader(path))
  {
    return false;
  }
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

// VTK's MetaImage reader accepts element types the model does not (and crashes on some, such as
// MET_LONG_LONG, in VTK 9.1): check the header's type and spacing before handing the file over.
bool vtkMCVolumeScanReader::CheckMetaImageHeader(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  std::string line;
  static const char* supported[] = { "MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT", "MET_INT",
    "MET_FLOAT", "MET_DOUBLE" };
  for (int lines = 0; lines < 200 && std::getline(file, line); ++lines)
  {
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
    {
      continue;
    }
    auto trim = [](const std::string& s)
    {
      const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key == "ElementType" &&
      std::none_of(
        std::begin(supported), std::end(supported), [&](const char* t) { return value == t; }))
    {
      std::ostringstream message;
      message << "cannot read volume '" << path << "': unsupported scalar type " << value
              << " (uint8, int8, uint16, int16, int32, float or double)";
      this->ErrorMessage = message.str();
      return false;
    }
    if (key == "ElementSpacing" || key == "ElementSize")
    {
      std::istringstream values(value);
      double s;
      while (values >> s)
      {
        if (!(s > 0.0))
        {
          std::ostringstream message;
          message << "cannot read volume '" << path
                  << "': the volume's spacing must be positive and finite (" << key << " = "
                  << value << ")";
          this->ErrorMessage = message.str();
          return false;
        }
      }
    }
    if (key == "ElementDataFile")
    {
      break;
    }
  }
  return true;
}

void vtkMCVolumeScanReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
