#include "mcvScanHeader.h"

#include "mcvResourceLimits.h"

#include "vtkType.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <sys/stat.h>

namespace mcv
{
namespace
{
constexpr std::int64_t kMaxAxis = 2147483647;

std::string Trim(const std::string& s)
{
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Whitespace-separated tokens (NRRD's vectors "(a,b,c)" are split on the punctuation too).
std::vector<std::string> Tokens(const std::string& text, const char* separators = " \t")
{
  std::vector<std::string> out;
  size_t i = 0;
  while (i < text.size())
  {
    const size_t a = text.find_first_not_of(separators, i);
    if (a == std::string::npos)
    {
      break;
    }
    const size_t b = text.find_first_of(separators, a);
    out.push_back(text.substr(a, b == std::string::npos ? std::string::npos : b - a));
    i = b == std::string::npos ? text.size() : b;
  }
  return out;
}

// A whole token as a finite number, or an integer in [lo, hi]; nothing trailing.
bool ToDouble(const std::string& token, double& value)
{
  if (token.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(token.c_str(), &end);
  return end && *end == '\0' && errno == 0 && std::isfinite(value);
}

bool ToInteger(const std::string& token, std::int64_t lo, std::int64_t hi, std::int64_t& value)
{
  if (token.empty() ||
    !(std::isdigit(static_cast<unsigned char>(token[0])) || token[0] == '-' || token[0] == '+'))
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(token.c_str(), &end, 10);
  if (!end || *end != '\0' || errno != 0 || v < lo || v > hi)
  {
    return false;
  }
  value = v;
  return true;
}

// The line of `text` that starts at `at` (without its newline); `at` moves past it.
std::string NextLine(const std::string& text, size_t& at)
{
  const size_t eol = text.find('\n', at);
  std::string line = text.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
  at = eol == std::string::npos ? text.size() : eol + 1;
  return line;
}

struct Field
{
  std::string Name, Value;
};

bool Fail(
  std::string& why, const std::string& name, const std::string& value, const std::string& what)
{
  why = "'" + name + " = " + value + "': " + what;
  return false;
}

bool Numbers(const Field& f, size_t count, double* out, std::string& why, bool positive = false)
{
  const std::vector<std::string> t = Tokens(f.Value, " \t,()");
  if (t.size() != count)
  {
    return Fail(why, f.Name, f.Value, std::to_string(count) + " numbers are needed");
  }
  for (size_t i = 0; i < count; ++i)
  {
    if (!ToDouble(t[i], out[i]) || (positive && !(out[i] > 0.0)))
    {
      return Fail(why, f.Name, f.Value,
        "'" + t[i] + "' is not a " + std::string(positive ? "positive " : "") + "finite number");
    }
  }
  return true;
}

bool Sizes(const Field& f, size_t count, std::int64_t* out, std::string& why)
{
  const std::vector<std::string> t = Tokens(f.Value);
  if (t.size() != count)
  {
    return Fail(why, f.Name, f.Value, std::to_string(count) + " sizes are needed");
  }
  for (size_t i = 0; i < count; ++i)
  {
    if (!ToInteger(t[i], 1, kMaxAxis, out[i]))
    {
      return Fail(
        why, f.Name, f.Value, "'" + t[i] + "' is not a whole number of voxels in [1, 2147483647]");
    }
  }
  return true;
}

// The folder of a header, to resolve a detached data file against.
std::string Resolve(const std::string& headerPath, const std::string& file)
{
  if (!file.empty() && file[0] == '/')
  {
    return file;
  }
  const size_t slash = headerPath.find_last_of('/');
  return slash == std::string::npos ? file : headerPath.substr(0, slash + 1) + file;
}

bool SameFile(const std::string& a, const std::string& b)
{
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
    sa.st_ino == sb.st_ino;
}

bool SetType(int vtkType, int size, ScanHeader& h)
{
  h.ScalarType = vtkType;
  h.ScalarSize = size;
  return true;
}

bool CheckDataFile(const Field& f, std::string& why)
{
  if (f.Value.empty() || Lower(f.Value) == "list" || f.Value.find('%') != std::string::npos ||
    Tokens(f.Value).size() != 1)
  {
    return Fail(
      why, f.Name, f.Value, "one data file is needed (lists and file patterns are not supported)");
  }
  return true;
}

// ---- MetaImage -------------------------------------------------------------------------------

bool MetaImageType(const Field& f, ScanHeader& h, std::string& why)
{
  static const std::map<std::string, std::pair<int, int>> types = { { "MET_UCHAR",
                                                                      { VTK_UNSIGNED_CHAR, 1 } },
    { "MET_CHAR", { VTK_SIGNED_CHAR, 1 } }, { "MET_USHORT", { VTK_UNSIGNED_SHORT, 2 } },
    { "MET_SHORT", { VTK_SHORT, 2 } }, { "MET_INT", { VTK_INT, 4 } },
    { "MET_FLOAT", { VTK_FLOAT, 4 } }, { "MET_DOUBLE", { VTK_DOUBLE, 8 } } };
  auto it = types.find(f.Value);
  if (it == types.end())
  {
    why = "unsupported scalar type " + f.Value +
      " (uint8, int8, uint16, int16, int32, float or double)";
    return false;
  }
  return SetType(it->second.first, it->second.second, h);
}

bool Boolean(const Field& f, bool& value, std::string& why)
{
  const std::string v = Lower(f.Value);
  if (v == "true" || v == "1")
  {
    value = true;
    return true;
  }
  if (v == "false" || v == "0")
  {
    value = false;
    return true;
  }
  return Fail(why, f.Name, f.Value, "True or False is needed");
}

// The geometry fields: dimensions, sizes, spacing, origin, direction. `handled` says whether the
// field was one of them.
bool MetaImageGeometry(const Field& f, const std::string& key, ScanHeader& h, std::string& why,
  bool& hasDims, bool& handled)
{
  std::int64_t n = 0;
  handled = true;
  if (key == "ndims")
  {
    return ToInteger(f.Value, 0, kMaxAxis, n) && n == 3
      ? true
      : Fail(why, f.Name, f.Value, "3 dimensions are needed");
  }
  if (key == "dimsize")
  {
    std::int64_t d[3];
    hasDims = Sizes(f, 3, d, why);
    std::copy(d, d + 3, h.Dims);
    return hasDims;
  }
  if (key == "elementspacing" || key == "elementsize")
  {
    if (Numbers(f, 3, h.Spacing, why, true))
    {
      return true;
    }
    why = "the volume's spacing must be positive and finite (" + why + ")";
    return false;
  }
  if (key == "offset" || key == "origin" || key == "position")
  {
    return Numbers(f, 3, h.Origin, why);
  }
  if (key == "transformmatrix" || key == "rotation" || key == "orientation")
  {
    double m[9];
    if (!Numbers(f, 9, m, why))
    {
      return false;
    }
    // MetaImage writes the matrix column by column: each axis's direction in turn.
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        h.Direction[3 * r + c] = m[3 * c + r];
      }
    }
    return true;
  }
  handled = false;
  return true;
}

bool MetaImageField(const Field& f, ScanHeader& h, std::string& why, bool& hasDims, bool& hasType)
{
  const std::string key = Lower(f.Name);
  bool handled = false;
  const bool geometry = MetaImageGeometry(f, key, h, why, hasDims, handled);
  if (handled)
  {
    return geometry;
  }
  std::int64_t n = 0;
  bool flag = false;
  if (key == "elementtype")
  {
    hasType = MetaImageType(f, h, why);
    return hasType;
  }
  if (key == "elementnumberofchannels")
  {
    if (ToInteger(f.Value, 0, kMaxAxis, n) && n == 1)
    {
      return true;
    }
    why = "the volume has " + f.Value + " components; one is needed";
    return false;
  }
  if (key == "binarydata")
  {
    return Boolean(f, flag, why) &&
      (flag || Fail(why, f.Name, f.Value, "ASCII voxels are not supported"));
  }
  if (key == "binarydatabyteordermsb" || key == "elementbyteordermsb")
  {
    return Boolean(f, h.BigEndian, why);
  }
  if (key == "compresseddata")
  {
    if (!Boolean(f, flag, why))
    {
      return false;
    }
    h.DataEncoding = flag ? ScanHeader::Encoding::Zlib : ScanHeader::Encoding::Raw;
    return true;
  }
  if (key == "compresseddatasize")
  {
    return ToInteger(f.Value, 1, std::int64_t(1) << 62, h.CompressedSize) ||
      Fail(why, f.Name, f.Value, "a positive number of bytes is needed");
  }
  if (key == "headersize")
  {
    return ToInteger(f.Value, -1, std::int64_t(1) << 62, h.DataOffset) ||
      Fail(why, f.Name, f.Value, "a number of bytes (or -1) is needed");
  }
  return true; // other MetaImage fields (ObjectType, AnatomicalOrientation, ...) do not decide what
               // is read
}
} // namespace

std::int64_t ScanHeader::VoxelCount() const
{
  std::int64_t n = 0;
  return CheckedProduct({ this->Dims[0], this->Dims[1], this->Dims[2] }, n) ? n : -1;
}

std::int64_t ScanHeader::VoxelBytes() const
{
  std::int64_t n = 0;
  return CheckedProduct({ this->Dims[0], this->Dims[1], this->Dims[2], this->ScalarSize }, n) ? n
                                                                                              : -1;
}

bool ParseMetaImageHeader(const std::string& text, const std::string& headerPath, ScanHeader& h,
  std::int64_t& headerBytes, std::string& why)
{
  h = ScanHeader();
  bool hasDims = false, hasType = false;
  size_t at = 0;
  while (at < text.size())
  {
    const std::string line = NextLine(text, at);
    if (Trim(line).empty())
    {
      continue;
    }
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
    {
      why = "line '" + Trim(line).substr(0, 80) + "' is not 'Key = Value'";
      return false;
    }
    const Field f{ Trim(line.substr(0, eq)), Trim(line.substr(eq + 1)) };
    if (Lower(f.Name) == "elementdatafile")
    {
      if (!hasDims || !hasType)
      {
        why = std::string("the header has no ") + (hasDims ? "ElementType" : "DimSize") +
          " before ElementDataFile";
        return false;
      }
      if (!CheckDataFile(f, why))
      {
        return false;
      }
      const bool local = Lower(f.Value) == "local";
      headerBytes = static_cast<std::int64_t>(at);
      h.DataFile = local ? headerPath : Resolve(headerPath, f.Value);
      if (local)
      {
        h.DataStart = headerBytes;
        h.DataOffset = 0;
      }
      else if (SameFile(h.DataFile, headerPath))
      {
        return Fail(why, f.Name, f.Value, "the data file is the header itself");
      }
      return true;
    }
    if (!MetaImageField(f, h, why, hasDims, hasType))
    {
      return false;
    }
  }
  why = "the header has no ElementDataFile";
  return false;
}

// ---- NRRD ------------------------------------------------------------------------------------

namespace
{
bool NrrdType(const Field& f, ScanHeader& h, std::string& why)
{
  const std::string t = Lower(f.Value);
  for (const char* n : { "uchar", "unsigned char", "uint8", "uint8_t" })
  {
    if (t == n)
      return SetType(VTK_UNSIGNED_CHAR, 1, h);
  }
  for (const char* n : { "signed char", "int8", "int8_t" })
  {
    if (t == n)
      return SetType(VTK_SIGNED_CHAR, 1, h);
  }
  for (const char* n :
    { "short", "short int", "signed short", "signed short int", "int16", "int16_t" })
  {
    if (t == n)
      return SetType(VTK_SHORT, 2, h);
  }
  for (const char* n : { "ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t" })
  {
    if (t == n)
      return SetType(VTK_UNSIGNED_SHORT, 2, h);
  }
  for (const char* n : { "int", "signed int", "int32", "int32_t" })
  {
    if (t == n)
      return SetType(VTK_INT, 4, h);
  }
  if (t == "float")
    return SetType(VTK_FLOAT, 4, h);
  if (t == "double")
    return SetType(VTK_DOUBLE, 8, h);
  why = "unsupported scalar type '" + f.Value +
    "' (uint8, int8, uint16, int16, int32, float or double)";
  return false;
}

// What a NRRD header has said so far; axes of `dimension`, one of which may be a component axis
// of size 1 (a 4D "scalar" volume).
struct NrrdState
{
  int Dimension = 0;
  std::int64_t Sizes[4] = { 0, 0, 0, 0 };
  std::vector<std::string> Kinds;
  bool HasType = false, HasSizes = false, HasEndian = false, HasDirections = false;
  double Spacings[4] = { 1, 1, 1, 1 };
  double Directions[4][3] = {};
  bool SpatialAxis[4] = { true, true, true, true };
};

bool NrrdVectors(const Field& f, NrrdState& s, std::string& why)
{
  // "(a,b,c) (d,e,f) (g,h,i)", or "none" for a non-spatial axis.
  const std::vector<std::string> groups = Tokens(f.Value, " \t");
  if (static_cast<int>(groups.size()) != s.Dimension)
  {
    return Fail(why, f.Name, f.Value, std::to_string(s.Dimension) + " vectors are needed");
  }
  for (int a = 0; a < s.Dimension; ++a)
  {
    if (Lower(groups[a]) == "none")
    {
      s.SpatialAxis[a] = false;
      continue;
    }
    if (!Numbers(Field{ f.Name, groups[a] }, 3, s.Directions[a], why))
    {
      return false;
    }
  }
  s.HasDirections = true;
  return true;
}

// The axes' fields: dimension, type, sizes, spacings, space directions and origin, kinds.
// `handled` says whether the field was one of them.
bool NrrdAxisField(const Field& f, const std::string& key, NrrdState& s, ScanHeader& h,
  std::string& why, bool& handled)
{
  std::int64_t n = 0;
  handled = true;
  if (key == "dimension")
  {
    // Once only: the per-axis fields were checked against the count in force when they came.
    if (s.Dimension != 0)
    {
      return Fail(why, f.Name, f.Value, "'dimension' is given twice");
    }
    if (!ToInteger(f.Value, 0, 100, n) || n < 3 || n > 4)
    {
      return Fail(
        why, f.Name, f.Value, "a 3D volume is needed (3, or 4 with one component axis of size 1)");
    }
    s.Dimension = static_cast<int>(n);
    return true;
  }
  if (s.Dimension == 0 &&
    (key == "sizes" || key == "spacings" || key == "space directions" || key == "kinds"))
  {
    return Fail(why, f.Name, f.Value, "'dimension' must come first");
  }
  if (key == "type")
  {
    s.HasType = NrrdType(f, h, why);
    return s.HasType;
  }
  if (key == "sizes")
  {
    s.HasSizes = Sizes(f, s.Dimension, s.Sizes, why);
    return s.HasSizes;
  }
  if (key == "spacings")
  {
    const std::vector<std::string> t = Tokens(f.Value);
    if (static_cast<int>(t.size()) != s.Dimension)
    {
      return Fail(why, f.Name, f.Value, std::to_string(s.Dimension) + " spacings are needed");
    }
    for (int a = 0; a < s.Dimension; ++a)
    {
      if (Lower(t[a]) == "nan" && s.Dimension == 4)
      {
        s.SpatialAxis[a] = false; // a component axis
      }
      else if (!ToDouble(t[a], s.Spacings[a]) || !(s.Spacings[a] > 0.0))
      {
        return Fail(why, f.Name, f.Value,
          "the volume's spacing must be positive and finite ('" + t[a] + "')");
      }
    }
    return true;
  }
  if (key == "space directions")
  {
    return NrrdVectors(f, s, why);
  }
  if (key == "space origin")
  {
    return Numbers(f, 3, h.Origin, why);
  }
  if (key == "kinds")
  {
    s.Kinds = Tokens(Lower(f.Value));
    return static_cast<int>(s.Kinds.size()) == s.Dimension ||
      Fail(why, f.Name, f.Value, std::to_string(s.Dimension) + " kinds are needed");
  }
  handled = false;
  return true;
}

bool NrrdField(const Field& f, NrrdState& s, ScanHeader& h, std::string& why)
{
  const std::string key = Lower(f.Name);
  bool handled = false;
  const bool axis = NrrdAxisField(f, key, s, h, why, handled);
  if (handled)
  {
    return axis;
  }
  if (key == "endian")
  {
    const std::string v = Lower(f.Value);
    s.HasEndian = v == "little" || v == "big";
    h.BigEndian = v == "big";
    return s.HasEndian || Fail(why, f.Name, f.Value, "little or big is needed");
  }
  if (key == "encoding")
  {
    const std::string v = Lower(f.Value);
    if (v == "raw")
      h.DataEncoding = ScanHeader::Encoding::Raw;
    else if (v == "gzip" || v == "gz")
      h.DataEncoding = ScanHeader::Encoding::Gzip;
    else
      return Fail(why, f.Name, f.Value, "unsupported encoding (raw or gzip)");
    return true;
  }
  if (key == "data file" || key == "datafile")
  {
    if (!CheckDataFile(f, why))
    {
      return false;
    }
    h.DataFile = f.Value;
    return true;
  }
  if (key == "line skip" || key == "lineskip")
  {
    return ToInteger(f.Value, 0, std::int64_t(1) << 40, h.LineSkip) ||
      Fail(why, f.Name, f.Value, "a number of lines is needed");
  }
  if (key == "byte skip" || key == "byteskip")
  {
    return ToInteger(f.Value, -1, std::int64_t(1) << 62, h.DataOffset) ||
      Fail(why, f.Name, f.Value, "a number of bytes (or -1) is needed");
  }
  return true; // content, space, centers, units, labels, min, max, ... do not decide what is read
}

// The three spatial axes out of `dimension`: a fourth, non-spatial one must have size 1.
bool NrrdAxes(NrrdState& s, ScanHeader& h, std::string& why)
{
  if (!s.HasType || !s.HasSizes)
  {
    why = std::string("the header has no '") + (s.HasType ? "sizes" : "type") + "' field";
    return false;
  }
  int component = -1;
  for (int a = 0; a < s.Dimension; ++a)
  {
    const bool domain = s.Kinds.empty() || s.Kinds[a] == "domain" || s.Kinds[a] == "space" ||
      s.Kinds[a] == "time" || s.Kinds[a] == "???" || s.Kinds[a] == "none";
    if (s.Dimension == 4 && (!domain || !s.SpatialAxis[a]) && component < 0)
    {
      component = a;
    }
  }
  if (s.Dimension == 4 && component < 0)
  {
    component = 0; // a 4D volume without kinds: its first axis holds the components
  }
  if (component >= 0 && s.Sizes[component] != 1)
  {
    why = "the volume has " + std::to_string(s.Sizes[component]) + " components; one is needed";
    return false;
  }
  int axis = 0;
  for (int a = 0; a < s.Dimension; ++a)
  {
    if (a == component)
    {
      continue;
    }
    h.Dims[axis] = static_cast<int>(s.Sizes[a]);
    if (s.HasDirections)
    {
      const double* d = s.Directions[a];
      const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (!(length > 0.0) || !std::isfinite(length))
      {
        why = "'space directions': axis " + std::to_string(a) + " has a zero direction";
        return false;
      }
      h.Spacing[axis] = length;
      for (int r = 0; r < 3; ++r)
      {
        h.Direction[3 * r + axis] = d[r] / length;
      }
    }
    else
    {
      h.Spacing[axis] = s.Spacings[a];
    }
    ++axis;
  }
  return true;
}
} // namespace

bool ParseNrrdHeader(const std::string& text, const std::string& headerPath, ScanHeader& h,
  std::int64_t& headerBytes, std::string& why)
{
  h = ScanHeader();
  if (text.compare(0, 7, "NRRD000") != 0 || text.size() < 9 || text[7] < '1' || text[7] > '5')
  {
    why = "not a NRRD file (its first line must be NRRD0001 to NRRD0005)";
    return false;
  }
  NrrdState s;
  size_t at = text.find('\n');
  at = at == std::string::npos ? text.size() : at + 1;
  bool ended = false;
  while (at < text.size())
  {
    const std::string line = NextLine(text, at);
    if (Trim(line).empty())
    {
      ended = true; // an attached header ends with an empty line; the voxels follow
      break;
    }
    if (line[0] == '#' || line.find(":=") != std::string::npos)
    {
      continue; // comments and key/value pairs
    }
    const size_t colon = line.find(": ");
    if (colon == std::string::npos)
    {
      why = "line '" + Trim(line).substr(0, 80) + "' is not 'field: value'";
      return false;
    }
    if (!NrrdField(Field{ Trim(line.substr(0, colon)), Trim(line.substr(colon + 2)) }, s, h, why))
    {
      return false;
    }
  }
  if (!NrrdAxes(s, h, why))
  {
    return false;
  }
  headerBytes = static_cast<std::int64_t>(at);
  if (h.DataFile.empty())
  {
    if (!ended)
    {
      why = "the header has neither a 'data file' nor the empty line before attached voxels";
      return false;
    }
    h.DataFile = headerPath;
    h.DataStart = headerBytes;
    return true;
  }
  h.DataFile = Resolve(headerPath, h.DataFile);
  if (SameFile(h.DataFile, headerPath))
  {
    why = "'data file: " + h.DataFile + "': the data file is the header itself";
    return false;
  }
  return true;
}

// ---- voxels ----------------------------------------------------------------------------------

namespace
{
std::string Describe(const ScanHeader& h)
{
  return std::to_string(h.Dims[0]) + "x" + std::to_string(h.Dims[1]) + "x" +
    std::to_string(h.Dims[2]) + " voxels of " + std::to_string(h.ScalarSize) + " byte" +
    (h.ScalarSize > 1 ? "s" : "");
}

// Inflates exactly `out.size()` bytes from a zlib (windowBits 15) or gzip (31) stream.
bool Inflate(const std::vector<unsigned char>& in, int windowBits, std::vector<unsigned char>& out,
  std::string& why)
{
  z_stream z{};
  if (inflateInit2(&z, windowBits) != Z_OK)
  {
    why = "the decompressor could not start";
    return false;
  }
  z.next_in = const_cast<unsigned char*>(in.data());
  z.avail_in = 0;
  size_t inAt = 0, outAt = 0;
  int rc = Z_OK;
  // zlib counts in 32 bits: feed and drain in chunks.
  constexpr size_t kChunk = size_t(1) << 30;
  while (rc == Z_OK)
  {
    if (z.avail_in == 0 && inAt < in.size())
    {
      z.next_in = const_cast<unsigned char*>(in.data()) + inAt;
      z.avail_in = static_cast<uInt>(std::min(kChunk, in.size() - inAt));
      inAt += z.avail_in;
    }
    if (outAt == out.size())
    {
      unsigned char extra;
      z.next_out = &extra;
      z.avail_out = 1;
      rc = inflate(&z, Z_NO_FLUSH);
      if (z.avail_out == 0)
      {
        rc = Z_DATA_ERROR; // more voxels than the header promises
      }
      break;
    }
    z.next_out = out.data() + outAt;
    z.avail_out = static_cast<uInt>(std::min(kChunk, out.size() - outAt));
    const uInt before = z.avail_out;
    rc = inflate(&z, Z_NO_FLUSH);
    outAt += before - z.avail_out;
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && inAt == in.size())
    {
      break; // the stream ended early
    }
  }
  inflateEnd(&z);
  if (outAt != out.size() || (rc != Z_STREAM_END && rc != Z_OK))
  {
    why = "the compressed voxels inflate to " + std::to_string(outAt) + " bytes" +
      (rc == Z_DATA_ERROR || rc == Z_STREAM_ERROR ? " (corrupt or longer stream)" : "") +
      "; the header promises " + std::to_string(out.size());
    return false;
  }
  return true;
}

void SwapBytes(std::vector<unsigned char>& bytes, int size)
{
  for (size_t i = 0; i + size <= bytes.size(); i += size)
  {
    std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
      bytes.begin() + static_cast<std::ptrdiff_t>(i + size));
  }
}

bool LittleEndianHost()
{
  const std::uint16_t one = 1;
  return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

// Where the voxels start in the data file of `size` bytes: from the data's start (an attached
// header's end), past the skipped lines, then the skipped bytes (Teem's order); a skip of -1
// bytes puts the voxels at the file's end, whatever the lines.
bool VoxelOffset(const ScanHeader& h, std::int64_t size, std::int64_t needed, std::ifstream& in,
  std::int64_t& offset, std::string& why)
{
  if (h.DataOffset < 0)
  {
    if (h.DataEncoding != ScanHeader::Encoding::Raw)
    {
      why = "a compressed data file cannot be read from its end (byte skip / HeaderSize -1)";
      return false;
    }
    offset = size - needed;
    return true;
  }
  in.seekg(h.DataStart);
  for (std::int64_t line = 0; line < h.LineSkip && in; ++line)
  {
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  // Skipped lines that reach the end leave no voxels (tellg would say -1).
  const std::int64_t afterLines = in.good() ? static_cast<std::int64_t>(in.tellg()) : size;
  offset = afterLines + h.DataOffset;
  return true;
}
} // namespace

bool ReadScanVoxels(const ScanHeader& h, const std::string& headerPath, std::int64_t memoryLimit,
  std::vector<unsigned char>& bytes, std::string& why)
{
  const std::int64_t needed = h.VoxelBytes(), count = h.VoxelCount();
  if (needed < 0)
  {
    why = "the volume's size overflows (" + Describe(h) + ")";
    return false;
  }
  // The voxels, the image VTK keeps and the float copy the renderers keep.
  if (!WithinMemoryLimit(2.0 * needed + 4.0 * count, memoryLimit,
        "the volume (" + Describe(h) + ")",
        "raise it with SetMemoryLimit, or --memory-limit on the command line", why))
  {
    return false;
  }
  struct stat info;
  std::ifstream in(h.DataFile, std::ios::binary);
  if (!in || ::stat(h.DataFile.c_str(), &info) != 0 || !S_ISREG(info.st_mode))
  {
    why = "cannot open the data file '" + h.DataFile + "' of '" + headerPath + "'";
    return false;
  }
  const std::int64_t size = info.st_size;
  std::int64_t offset = 0;
  if (!VoxelOffset(h, size, needed, in, offset, why))
  {
    return false;
  }
  const std::int64_t available = size - offset;
  if (offset < 0 || available < (h.DataEncoding == ScanHeader::Encoding::Raw ? needed : 1))
  {
    why = "the data file '" + h.DataFile + "' holds " +
      std::to_string(std::max<std::int64_t>(available, 0)) +
      " bytes of voxels; the header promises " + std::to_string(needed) + " (" + Describe(h) + ")";
    return false;
  }
  in.clear();
  in.seekg(offset);
  bytes.assign(static_cast<size_t>(needed), 0);
  if (h.DataEncoding == ScanHeader::Encoding::Raw)
  {
    in.read(reinterpret_cast<char*>(bytes.data()), needed);
  }
  else
  {
    const std::int64_t compressed =
      h.CompressedSize > 0 ? std::min(h.CompressedSize, available) : available;
    std::vector<unsigned char> stream(static_cast<size_t>(compressed));
    in.read(reinterpret_cast<char*>(stream.data()), compressed);
    if (!in ||
      !Inflate(stream, h.DataEncoding == ScanHeader::Encoding::Gzip ? 16 + MAX_WBITS : MAX_WBITS,
        bytes, why))
    {
      why = "cannot read the voxels of '" + h.DataFile + "': " + (why.empty() ? "short read" : why);
      return false;
    }
  }
  if (!in)
  {
    why = "cannot read the voxels of '" + h.DataFile + "'";
    return false;
  }
  if (h.ScalarSize > 1 && h.BigEndian == LittleEndianHost())
  {
    SwapBytes(bytes, h.ScalarSize);
  }
  return true;
}
} // namespace mcv
