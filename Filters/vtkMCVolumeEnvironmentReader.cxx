#include "vtkMCVolumeEnvironmentReader.h"

#include "mcvResourceLimits.h"

#include "mcvReaderErrors.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdint>
#include <exception>
#include <fstream>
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

// OpenEXR 3.1 allocates an attribute's value at the size the file claims before checking it against
// the file (a fuzzed 1.9 GB string attribute exhausted the memory): walk the headers' attributes
// first and refuse one that claims more bytes than the file holds.
bool ExrHeadersFit(const std::string& path, std::string& why)
{
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::int64_t size = static_cast<std::int64_t>(in.tellg());
  in.seekg(0);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), 8);
  if (!in || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 || head[3] != 0x01)
  {
    why = "not an OpenEXR file";
    return false;
  }
  const bool multipart = (head[5] & 0x10) != 0;
  auto text = [&in](std::string& out)
  {
    out.clear();
    for (int c = in.get(); in && c != 0; c = in.get())
    {
      if (out.size() >= 255)
      {
        return false;
      }
      out.push_back(static_cast<char>(c));
    }
    return static_cast<bool>(in);
  };
  for (int header = 0; header < 1024; ++header)
  {
    std::string name, type;
    for (int attribute = 0; attribute < 100000; ++attribute)
    {
      if (!text(name))
      {
        why = "a truncated OpenEXR header";
        return false;
      }
      if (name.empty())
      {
        break;
      }
      unsigned char length[4];
      if (!text(type) || !in.read(reinterpret_cast<char*>(length), 4))
      {
        why = "a truncated OpenEXR header";
        return false;
      }
      const std::int64_t bytes =
        length[0] | (length[1] << 8) | (length[2] << 16) | (std::int64_t(length[3]) << 24);
      if (bytes < 0 || bytes > size - static_cast<std::int64_t>(in.tellg()))
      {
        why = "the OpenEXR attribute '" + name + "' claims " + std::to_string(bytes) +
          " bytes; the file has " + std::to_string(size);
        return false;
      }
      in.seekg(bytes, std::ios::cur);
    }
    if (!multipart || in.peek() == 0)
    {
      return true;
    }
  }
  why = "too many OpenEXR headers";
  return false;
}

// One image file as float RGB in VTK's row order, or null with `why` set. Read by OpenImageIO,
// which is built for untrusted images (VTK 9.1's HDR reader crashes on malformed headers); the
// size is checked against the memory limit before any pixel is read, and non-finite radiance is
// refused.
vtkSmartPointer<vtkImageData> ReadImage(
  const std::string& path, std::int64_t memoryLimit, std::string& why)
{
  const size_t dot = path.find_last_of('.');
  const std::string ext = Lower(dot == std::string::npos ? "" : path.substr(dot));
  if (!Exists(path))
  {
    why = "cannot open environment file '" + path + "'";
    return nullptr;
  }
  if (ext != ".hdr" && ext != ".exr")
  {
    why = "unsupported environment format '" + ext + "' of '" + path + "' (use .hdr or .exr)";
    return nullptr;
  }
  if (ext == ".exr" && !ExrHeadersFit(path, why))
  {
    why = "cannot read '" + path + "': " + why;
    return nullptr;
  }
  // The format by the extension, not by probing every plugin OpenImageIO has.
  auto in = OIIO::ImageInput::create(ext == ".hdr" ? "hdr" : "openexr");
  OIIO::ImageSpec spec;
  if (!in || !in->open(path, spec))
  {
    why = "cannot read '" + path + "': " + (in ? in->geterror() : OIIO::geterror());
    return nullptr;
  }
  const int W = spec.width, H = spec.height, channels = spec.nchannels;
  std::int64_t values = 0;
  if (W < 1 || H < 1 || spec.depth > 1 || channels < 1 ||
    !mcv::CheckedProduct({ W, H, std::max(channels, 3) }, values))
  {
    why = "cannot read '" + path + "': it is not a 2D image (" + std::to_string(W) + "x" +
      std::to_string(H) + ")";
    return nullptr;
  }
  // The file's pixels and the map's RGB copy, in float.
  if (!mcv::WithinMemoryLimit(4.0 * (values + 3.0 * W * H), memoryLimit,
        "the environment map '" + path + "' (" + std::to_string(W) + "x" + std::to_string(H) + ")",
        "raise it with SetMemoryLimit, or --memory-limit on the command line", why))
  {
    return nullptr;
  }
  std::vector<float> pixels(static_cast<size_t>(W) * H * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data()))
  {
    why = "cannot read '" + path + "': " + in->geterror();
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(W, H, 1);
  vtkNew<vtkFloatArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(static_cast<vtkIdType>(W) * H);
  for (int y = 0; y < H; ++y)
  {
    for (int x = 0; x < W; ++x)
    {
      const float* px = &pixels[(static_cast<size_t>(H - 1 - y) * W + x) * channels];
      const float v[3] = { px[0], px[std::min(1, channels - 1)], px[std::min(2, channels - 1)] };
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      {
        why = "cannot read '" + path + "': pixel (" + std::to_string(x) + ", " +
          std::to_string(H - 1 - y) + ") is not finite";
        return nullptr;
      }
      rgb->SetTypedTuple(static_cast<vtkIdType>(y) * W + x, v);
    }
  }
  image->GetPointData()->SetScalars(rgb);
  return image;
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
      images[f] = ReadImage(file, this->MemoryLimit, this->ErrorMessage);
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
  vtkSmartPointer<vtkImageData> image = ReadImage(path, this->MemoryLimit, this->ErrorMessage);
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
