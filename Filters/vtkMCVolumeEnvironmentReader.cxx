#include "vtkMCVolumeEnvironmentReader.h"

#include "mcvRadianceHDR.h"
#include "mcvResourceLimits.h"

#include "mcvReaderErrors.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfPartType.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cctype>
#include <cstdint>
#include <exception>
#include <fstream>
#include <memory>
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

// R, G and B when the file has them, else its luminance Y or its only channel in all three; false
// with `why` set for anything else (a layered or subsampled file).
bool ExrColourChannels(const Imf::ChannelList& channels, std::string names[3], std::string& why)
{
  std::string listed;
  int count = 0;
  for (auto it = channels.begin(); it != channels.end(); ++it, ++count)
  {
    listed += (count ? ", " : "") + std::string(it.name());
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
    {
      why = "its channel '" + std::string(it.name()) + "' is subsampled";
      return false;
    }
  }
  if (channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B"))
  {
    names[0] = "R", names[1] = "G", names[2] = "B";
    return true;
  }
  const char* grey = channels.findChannel("Y") ? "Y"
    : count == 1                               ? channels.begin().name()
                                               : nullptr;
  if (!grey)
  {
    why = "it has no R, G and B channels, nor a Y or a single one (it has " +
      (listed.empty() ? std::string("none") : listed) + ")";
    return false;
  }
  names[0] = names[1] = names[2] = grey;
  return true;
}

// The file's pixels into `texels` (the data window's size, 3 floats a pixel, top row first).
bool ReadExrTexels(Imf::InputFile& file, float* texels, std::string& why)
{
  std::string channels[3];
  if (!ExrColourChannels(file.header().channels(), channels, why))
  {
    return false;
  }
  const Imath::Box2i dw = file.header().dataWindow();
  const size_t pixel = 3 * sizeof(float);
  const std::int64_t W = std::int64_t(dw.max.x) - dw.min.x + 1;
  const std::int64_t H = std::int64_t(dw.max.y) - dw.min.y + 1;
  // A frame buffer holds one slice a channel name: a grey file is read once, then copied.
  const bool grey = channels[0] == channels[1];
  Imf::FrameBuffer frame;
  for (int c = 0; c < (grey ? 1 : 3); ++c)
  {
    frame.insert(channels[c],
      Imf::Slice::Make(Imf::FLOAT, texels + c, dw, pixel, pixel * static_cast<size_t>(W)));
  }
  file.setFrameBuffer(frame);
  file.readPixels(dw.min.y, dw.max.y);
  for (std::int64_t p = 0; grey && p < W * H; ++p)
  {
    texels[3 * p + 1] = texels[3 * p + 2] = texels[3 * p];
  }
  return true;
}

// Both formats store the top row first and VTK's rows go up: flipped in place, and every value
// checked finite (the message names the pixel as the file counts it).
bool ToVtkRows(float* texels, std::int64_t W, std::int64_t H, std::string& why)
{
  for (std::int64_t i = 0; i < 3 * W * H; ++i)
  {
    if (!std::isfinite(texels[i]))
    {
      why = "pixel (" + std::to_string(i / 3 % W) + ", " + std::to_string(i / 3 / W) +
        ") is not finite";
      return false;
    }
  }
  for (std::int64_t y = 0; y < H / 2; ++y)
  {
    std::swap_ranges(texels + 3 * y * W, texels + 3 * (y + 1) * W, texels + 3 * (H - 1 - y) * W);
  }
  return true;
}

// The pixels of an .exr (through OpenEXR, after ExrHeadersFit) or an .hdr (through mcvRadianceHDR)
// as float RGB in VTK's row order, or null with `why` set. The size is weighed against the memory
// limit before a pixel is allocated, the pixels are read straight into the map's array, and
// non-finite radiance is refused.
vtkSmartPointer<vtkImageData> DecodeImage(
  const std::string& path, bool exr, std::int64_t memoryLimit, std::string& why)
{
  if (exr && !ExrHeadersFit(path, why))
  {
    return nullptr;
  }
  std::unique_ptr<Imf::InputFile> exrFile;
  std::ifstream hdrFile;
  mcv::RadianceHeader hdr;
  std::int64_t W = 0, H = 0;
  if (exr)
  {
    exrFile.reset(new Imf::InputFile(path.c_str()));
    const Imath::Box2i dw = exrFile->header().dataWindow();
    W = std::int64_t(dw.max.x) - dw.min.x + 1;
    H = std::int64_t(dw.max.y) - dw.min.y + 1;
    if (exrFile->header().hasType() && Imf::isDeepData(exrFile->header().type()))
    {
      why = "it holds deep data, not an image";
      return nullptr;
    }
  }
  else
  {
    hdrFile.open(path, std::ios::binary);
    if (!mcv::ReadRadianceHeader(hdrFile, hdr, why))
    {
      return nullptr;
    }
    W = hdr.Width, H = hdr.Height;
  }
  std::int64_t values = 0;
  if (W < 1 || H < 1 || W > INT_MAX || H > INT_MAX ||
    !mcv::CheckedProduct({ static_cast<int>(W), static_cast<int>(H), 3 }, values))
  {
    why = "it is not a 2D image (" + std::to_string(W) + "x" + std::to_string(H) + ")";
    return nullptr;
  }
  if (!mcv::WithinMemoryLimit(4.0 * values, memoryLimit,
        "its " + std::to_string(W) + "x" + std::to_string(H) + " texels",
        "raise it with SetMemoryLimit, or --memory-limit on the command line", why))
  {
    return nullptr;
  }
  vtkNew<vtkFloatArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(static_cast<vtkIdType>(W) * H);
  float* texels = rgb->GetPointer(0);
  const bool read =
    exr ? ReadExrTexels(*exrFile, texels, why) : mcv::ReadRadiancePixels(hdrFile, hdr, texels, why);
  if (!read || !ToVtkRows(texels, W, H, why))
  {
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(W), static_cast<int>(H), 1);
  image->GetPointData()->SetScalars(rgb);
  return image;
}

// One image file, or null with `why` naming the file and the problem.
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
  vtkSmartPointer<vtkImageData> image;
  try
  {
    image = DecodeImage(path, ext == ".exr", memoryLimit, why);
  }
  catch (const std::exception& e) // OpenEXR's, and an allocation the limit let through
  {
    why = e.what();
  }
  if (!image)
  {
    why = "cannot read '" + path + "': " + why;
  }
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
