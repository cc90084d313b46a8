// Fuzz target: a scan file with its header attached (.mha or .nrrd, any bytes) through the strict
// header parser and the voxel loader, under a 64 MB memory limit. Every input must be read or
// refused with a message; nothing may crash, hang, leak or read out of bounds.
#include "mcvScanHeader.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#if MCV_FUZZ_METAIMAGE
constexpr const char* kExtension = ".mha";
#else
constexpr const char* kExtension = ".nrrd";
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string path = "/tmp/mcv-fuzz-" + std::to_string(::getpid()) + kExtension;
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcv::ScanHeader header;
  std::int64_t headerBytes = 0;
  std::string why;
#if MCV_FUZZ_METAIMAGE
  const bool parsed = mcv::ParseMetaImageHeader(text, path, header, headerBytes, why);
#else
  const bool parsed = mcv::ParseNrrdHeader(text, path, header, headerBytes, why);
#endif
  if (!parsed)
  {
    return why.empty() ? -1 : 0;
  }
  if (FILE* file = std::fopen(path.c_str(), "wb"))
  {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  std::vector<unsigned char> bytes;
  const bool read = mcv::ReadScanVoxels(header, path, std::int64_t(64) << 20, bytes, why);
  return read || !why.empty() ? 0 : -1;
}
