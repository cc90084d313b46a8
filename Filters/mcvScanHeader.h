// mcvScanHeader.h -- strict parsers of the scan headers MCVolume reads (MetaImage .mhd/.mha and
// NRRD .nrrd/.nhdr) and the loader of their voxels. Every field that decides what is read is
// checked before a byte is allocated: three axes of 1 to 2^31 - 1 voxels, one component of a
// supported type, positive finite spacing, a finite origin and direction, a known encoding, a data
// file that is not the header and is long enough for what the header promises, and a size below
// the memory limit. No VTK reader sees an unchecked file (VTK 9.1's crash or hang on malformed
// headers). The parsers take the header's text only, so the fuzz targets drive them directly.
// Internal; not wrapped.
#ifndef mcvScanHeader_h
#define mcvScanHeader_h

#include "MCVolumeFiltersModule.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mcv
{
struct ScanHeader
{
  enum class Encoding
  {
    Raw,
    Zlib, // MetaImage CompressedData
    Gzip  // NRRD gzip
  };
  int Dims[3] = { 0, 0, 0 };
  double Spacing[3] = { 1.0, 1.0, 1.0 };
  double Origin[3] = { 0.0, 0.0, 0.0 };
  double Direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; // row-major; columns are the axes
  int ScalarType = 0;                                  // a VTK type id
  int ScalarSize = 0;                                  // bytes of one voxel
  bool BigEndian = false;
  Encoding DataEncoding = Encoding::Raw;
  std::string DataFile;            // the file holding the voxels (the header itself when attached)
  std::int64_t DataStart = 0;      // where its data begins: after an attached header, else 0
  std::int64_t LineSkip = 0;       // NRRD: lines to skip after DataStart
  std::int64_t DataOffset = 0;     // bytes to skip after those lines; -1: the voxels end it (raw)
  std::int64_t CompressedSize = 0; // MetaImage CompressedDataSize, 0 when not given

  std::int64_t VoxelCount() const;
  std::int64_t VoxelBytes() const;
};

// Parses the text of a header (for an attached header, the bytes up to and including its last
// line; `headerBytes` returns how many that is). `headerPath` resolves a detached data file.
// False with the reason, naming the field and its value as written.
MCVOLUMEFILTERS_EXPORT bool ParseMetaImageHeader(const std::string& text,
  const std::string& headerPath, ScanHeader& header, std::int64_t& headerBytes, std::string& why);
MCVOLUMEFILTERS_EXPORT bool ParseNrrdHeader(const std::string& text, const std::string& headerPath,
  ScanHeader& header, std::int64_t& headerBytes, std::string& why);

// Reads the voxels the header describes into `bytes` (native byte order), refusing more than
// `memoryLimit` bytes, a data file shorter than the header promises (naming both sizes), a
// compressed stream that does not inflate to exactly the voxels, and a data file that is the
// header itself when the header says it is detached.
MCVOLUMEFILTERS_EXPORT bool ReadScanVoxels(const ScanHeader& header, const std::string& headerPath,
  std::int64_t memoryLimit, std::vector<unsigned char>& bytes, std::string& why);
} // namespace mcv

#endif
