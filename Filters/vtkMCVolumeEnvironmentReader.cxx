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

#include <openexr.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cctype>
#include <cstdint>
#include <exception>
#include <fstream>
#include <set>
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

// R, G and B when the file has them, else its luminance Y or its only channel in all three; false
// with `why` set for anything else (a layered or subsampled file).
bool ExrColourChannels(const exr_attr_chlist_t& channels, std::string names[3], std::string& why)
{
  std::string listed;
  std::set<std::string> present;
  for (int c = 0; c < channels.num_channels; ++c)
  {
    const exr_attr_chlist_entry_t& entry = channels.entries[c];
    const std::string name(entry.name.str, static_cast<size_t>(std::max(0, entry.name.length)));
    listed += (c ? ", " : "") + name;
    present.insert(name);
    if (entry.x_sampling != 1 || entry.y_sampling != 1)
    {
      why = "its channel '" + name + "' is subsampled";
      return false;
    }
  }
  if (present.count("R") && present.count("G") && present.count("B"))
  {
    names[0] = "R", names[1] = "G", names[2] = "B";
    return true;
  }
  if (!present.count("Y") && present.size() != 1)
  {
    why = "it has no R, G and B channels, nor a Y or a single one (it has " +
      (listed.empty() ? std::string("none") : listed) + ")";
    return false;
  }
  names[0] = names[1] = names[2] = present.count("Y") ? "Y" : *present.begin();
  return true;
}

// Where the Core's error handler puts its first message while an ExrFile reads (one per thread:
// the handler has no user data of its own when the library does the file I/O).
thread_local std::string* ExrErrorSink = nullptr;

// An OpenEXR Core context (the library's C API, made for untrusted files: the C++ API allocates a
// chunk at the size the file claims), closed when it goes; the library's messages are kept, not
// printed.
struct ExrFile
{
  exr_context_t Context = nullptr;
  exr_storage_t Storage = EXR_STORAGE_LAST_TYPE; // of the first part, which is read
  exr_attr_box2i_t DataWindow = {};
  std::string Error;
  ExrFile() { ExrErrorSink = &this->Error; }
  ~ExrFile()
  {
    exr_finish(&this->Context);
    ExrErrorSink = nullptr;
  }
  ExrFile(const ExrFile&) = delete;
  ExrFile& operator=(const ExrFile&) = delete;
  bool Check(exr_result_t result, std::string& why) const
  {
    if (result != EXR_ERR_SUCCESS)
    {
      why = this->Error.empty() ? exr_get_default_error_message(result) : this->Error;
    }
    return result == EXR_ERR_SUCCESS;
  }
};

// Opens the first part of an OpenEXR file and reads its data window's size.
bool OpenExr(
  const std::string& path, ExrFile& file, std::int64_t& W, std::int64_t& H, std::string& why)
{
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = [](exr_const_context_t, exr_result_t, const char* message)
  {
    if (ExrErrorSink && ExrErrorSink->empty() && message)
    {
      *ExrErrorSink = message;
    }
  };
  if (!file.Check(exr_start_read(&file.Context, path.c_str(), &init), why) ||
    !file.Check(exr_get_storage(file.Context, 0, &file.Storage), why) ||
    !file.Check(exr_get_data_window(file.Context, 0, &file.DataWindow), why))
  {
    return false;
  }
  if (file.Storage != EXR_STORAGE_SCANLINE && file.Storage != EXR_STORAGE_TILED)
  {
    why = "it holds deep data, not an image";
    return false;
  }
  W = std::int64_t(file.DataWindow.max.x) - file.DataWindow.min.x + 1;
  H = std::int64_t(file.DataWindow.max.y) - file.DataWindow.min.y + 1;
  return true;
}

// The file's level-0 pixels into `texels` (its data window, W x H as OpenExr gave them, 3 floats
// a pixel, top row first), chunk by chunk (scanline blocks or tiles) through the Core's decoder,
// converted to float.
bool ReadExrTexels(ExrFile& file, std::int64_t W, std::int64_t H, float* texels, std::string& why)
{
  const exr_attr_chlist_t* channels = nullptr;
  std::string names[3];
  if (!file.Check(exr_get_channels(file.Context, 0, &channels), why) ||
    !ExrColourChannels(*channels, names, why))
  {
    return false;
  }
  const bool tiled = file.Storage == EXR_STORAGE_TILED;
  int32_t blockW = static_cast<int32_t>(W), blockH = 1;
  if (!file.Check(tiled ? exr_get_tile_sizes(file.Context, 0, 0, 0, &blockW, &blockH)
                        : exr_get_scanlines_per_chunk(file.Context, 0, &blockH),
        why))
  {
    return false;
  }
  const std::int64_t columns = (W + blockW - 1) / blockW, rows = (H + blockH - 1) / blockH;
  exr_decode_pipeline_t decoder = EXR_DECODE_PIPELINE_INITIALIZER;
  // Where the channels the map does not use go (allocated only when a file has one). OpenEXR
  // 3.1's half-to-float routines for three and four channels write every channel, a null
  // destination included, so none has one.
  std::vector<float> unused;
  bool ok = true;
  for (std::int64_t block = 0; ok && block < columns * rows; ++block)
  {
    const std::int64_t x0 = block % columns * blockW, y0 = block / columns * blockH;
    exr_chunk_info_t chunk;
    ok = file.Check(tiled
        ? exr_read_tile_chunk_info(file.Context, 0, static_cast<int>(block % columns),
            static_cast<int>(block / columns), 0, 0, &chunk)
        : exr_read_scanline_chunk_info(
            file.Context, 0, static_cast<int>(file.DataWindow.min.y + y0), &chunk),
      why);
    ok = ok &&
      file.Check(block == 0 ? exr_decoding_initialize(file.Context, 0, &chunk, &decoder)
                            : exr_decoding_update(file.Context, 0, &chunk, &decoder),
        why);
    if (ok && (chunk.width > W - x0 || chunk.height > H - y0))
    {
      why = "a block of pixels lies outside the data window";
      ok = false;
    }
    for (int c = 0; ok && c < decoder.channel_count; ++c)
    {
      exr_coding_channel_info_t& channel = decoder.channels[c];
      const int rgb = names[0] == channel.channel_name ? 0
        : names[1] == channel.channel_name             ? 1
        : names[2] == channel.channel_name             ? 2
                                                       : -1;
      // Used channels interleave into the texels; the others share one plane (a different
      // stride, so that the decoder cannot take them for part of the interleaved pixels).
      if (rgb < 0) // one size for every unused channel of the block: they share the plane
      {
        unused.resize(std::max<size_t>(1, size_t(chunk.width) * size_t(chunk.height)));
      }
      channel.decode_to_ptr =
        reinterpret_cast<uint8_t*>(rgb < 0 ? unused.data() : texels + 3 * (y0 * W + x0) + rgb);
      channel.user_pixel_stride = rgb < 0 ? sizeof(float) : 3 * sizeof(float);
      channel.user_line_stride =
        static_cast<int32_t>(rgb < 0 ? sizeof(float) * chunk.width : 3 * sizeof(float) * W);
      channel.user_data_type = EXR_PIXEL_FLOAT;
      channel.user_bytes_per_element = sizeof(float);
    }
    ok = ok &&
      (block > 0 ||
        file.Check(exr_decoding_choose_default_routines(file.Context, 0, &decoder), why)) &&
      file.Check(exr_decoding_run(file.Context, 0, &decoder), why);
  }
  exr_decoding_destroy(file.Context, &decoder);
  // A grey file read its one channel into red.
  for (std::int64_t p = 0; ok && names[0] == names[1] && p < W * H; ++p)
  {
    texels[3 * p + 1] = texels[3 * p + 2] = texels[3 * p];
  }
  return ok;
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

// The pixels of an .exr (through OpenEXR's Core) or an .hdr (through mcvRadianceHDR)
// as float RGB in VTK's row order, or null with `why` set. The size is weighed against the memory
// limit before a pixel is allocated, the pixels are read straight into the map's array, and
// non-finite radiance is refused.
vtkSmartPointer<vtkImageData> DecodeImage(
  const std::string& path, bool exr, std::int64_t memoryLimit, std::string& why)
{
  ExrFile exrFile;
  std::ifstream hdrFile;
  mcv::RadianceHeader hdr;
  std::int64_t W = 0, H = 0;
  if (exr)
  {
    if (!OpenExr(path, exrFile, W, H, why))
    {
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
  const bool read = exr ? ReadExrTexels(exrFile, W, H, texels, why)
                        : mcv::ReadRadiancePixels(hdrFile, hdr, texels, why);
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
  catch (const std::exception& e) // an allocation that the memory limit let through and failed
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
