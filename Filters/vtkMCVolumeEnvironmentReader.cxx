#include "vtkMCVolumeEnvironmentReader.h"

#include "mcvReaderErrors.h"

#include "vtkFloatArray.h"
#include "vtkHDRReader.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <ImfArray.h>
#include <ImfRgbaFile.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <sys/stat.h>

vtkStandardNewMacro(vtkMCVolumeEnvironmentReader);

namespace
{
std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool Exists(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// One image file as float RGB in VTK's row order, or null with `why` set.
vtkSmartPointer<vtkImageData> ReadImage(const std::string& path, std::string& why)
{
  const size_t dot = path.find_last_of('.');
  const std::string ext = Lower(dot == std::string::npos ? "" : path.substr(dot));
  if (!Exists(path))
  {
    why = "cannot open environment file '" + path + "'";
    return nullptr;
  }
  if (ext == ".hdr")
  {
    vtkNew<vtkHDRReader> reader;
    mcvfilters::ReaderErrors errors(reader);
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    if (errors.Any() || !image || image->GetNumberOfPoints() == 0)
    {
      why = "cannot read '" + path + "'" + (errors.Any() ? ": " + errors.First() : std::string());
      return nullptr;
    }
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->ShallowCopy(image);
    return copy;
  }
  if (ext == ".exr")
  {
    try
    {
      Imf::RgbaInputFile file(path.c_str());
      const Imath::Box2i dw = file.dataWindow();
      const int W = dw.max.x - dw.min.x + 1, H = dw.max.y - dw.min.y + 1;
      Imf::Array2D<Imf::Rgba> pixels(H, W);
      file.setFrameBuffer(
        &pixels[0][0] - dw.min.x - static_cast<std::ptrdiff_t>(dw.min.y) * W, 1, W);
      file.readPixels(dw.min.y, dw.max.y);
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(W, H, 1);
      vtkNew<vtkFloatArray> rgb;
      rgb->SetNumberOfComponents(3);
      rgb->SetNumberOfTuples(static_cast<vtkIdType>(W) * H);
      for (int y = 0; y < H; ++y)
      {
        for (int x = 0; x < W; ++x)
        {
          const Imf::Rgba& px = pixels[H - 1 - y][x];
          const float v[3] = { px.r, px.g, px.b };
          rgb->SetTypedTuple(static_cast<vtkIdType>(y) * W + x, v);
        }
      }
      image->GetPointData()->SetScalars(rgb);
      return image;
    }
    catch (const std::exception& e)
    {
      why = "cannot read '" + path + "': " + e.what();
      return nullptr;
    }
  }
  why = "unsupported environment format '" + ext + "' of '" + path + "' (use .hdr or .exr)";
  return nullptr;
}
} // namespace

vtkMCVolumeEnvironmentReader::~vtkMCVolumeEnvironmentReader()
{
  this->SetFileName(nullptr);
}

bool vtkMCVolumeEnvironmentReader::Load(vtkMCVolumeEnvironment* environment)
{
  this->ErrorMessage.clear();
  const std::string path = this->FileName ? this->FileName : "";
  if (!environment || path.empty())
  {
    this->ErrorMessage = "no environment or file name given";
    return false;
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
  {
    static const char* faces[6] = { "px", "nx", "py", "ny", "pz", "nz" };
    vtkSmartPointer<vtkImageData> images[6];
    vtkImageData* raw[6];
    for (int f = 0; f < 6; ++f)
    {
      std::string file = path + "/" + faces[f] + ".hdr";
      if (!Exists(file))
      {
        file = path + "/" + faces[f] + ".exr";
      }
      if (!Exists(file))
      {
        this->ErrorMessage =
          "cube map folder '" + path + "' has no face " + faces[f] + ".hdr or " + faces[f] + ".exr";
        return false;
      }
      images[f] = ReadImage(file, this->ErrorMessage);
      if (!images[f])
      {
        return false;
      }
      raw[f] = images[f];
    }
    mcvfilters::ReaderErrors errors(environment);
    if (!environment->SetCubeMap(raw))
    {
      this->ErrorMessage = "cube map '" + path + "': " + errors.First();
      return false;
    }
    return true;
  }
  vtkSmartPointer<vtkImageData> image = ReadImage(path, this->ErrorMessage);
  if (!image)
  {
    return false;
  }
  mcvfilters::ReaderErrors errors(environment);
  if (!environment->SetEquirectangularMap(image))
  {
    this->ErrorMessage = "environment '" + path + "': " + errors.First();
    return false;
  }
  return true;
}

void vtkMCVolumeEnvironmentReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
