#include "mcvRadianceHDR.h"

#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace mcv
{
namespace
{
constexpr std::size_t MaxHeaderLine = 4096;
constexpr std::size_t MaxHeader = 65536;

enum class Line
{
  Read,
  End, // the file ended before the line did
  LineTooLong,
  HeaderTooLong
};

// One header line without its "\n" (or "\r\n"), charged against the header's byte budget.
Line ReadHeaderLine(std::istream& in, std::string& line, std::size_t& budget)
{
  line.clear();
  for (int c = in.get(); c != '\n'; c = in.get())
  {
    if (c == std::char_traits<char>::eof())
    {
      return Line::End;
    }
    if (line.size() >= MaxHeaderLine || budget == 0)
    {
      return budget == 0 ? Line::HeaderTooLong : Line::LineTooLong;
    }
    --budget;
    line.push_back(static_cast<char>(c));
  }
  if (!line.empty() && line.back() == '\r')
  {
    line.pop_back();
  }
  return Line::Read;
}

// A resolution-line size: decimal digits only (a sign is told apart to name it).
bool ParseSize(const std::string& token, int& value, std::string& why)
{
  const bool negative = !token.empty() && token[0] == '-';
  const std::string digits = negative ? token.substr(1) : token;
  std::int64_t v = 0;
  for (const char c : digits)
  {
    if (!std::isdigit(static_cast<unsigned char>(c)) || v > INT_MAX)
    {
      v = -1;
      break;
    }
    v = v * 10 + (c - '0');
  }
  if (digits.empty() || v < 0 || v > INT_MAX)
  {
    why = "the image size '" + token + "' is not a whole number below 2^31";
    return false;
  }
  if (negative && v != 0)
  {
    why = "the image size " + token + " is negative";
    return false;
  }
  value = static_cast<int>(v);
  return true;
}

// Radiance's shared-exponent colour: channel = mantissa * 2^(exponent - 128 - 8); exponent 0 is
// black. Exact in float for every byte pair (2^-135 .. 255 * 2^119).
void RgbeToFloat(const unsigned char* rgbe, float* rgb)
{
  const float scale = rgbe[3] == 0 ? 0.0f : std::ldexp(1.0f, static_cast<int>(rgbe[3]) - 136);
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = static_cast<float>(rgbe[c]) * scale;
  }
}

// One new-style run-length scanline, after its 4-byte marker: each of the four channels in turn
// as runs (count > 128: one byte repeated count - 128 times) and literals (count <= 128 bytes).
bool ReadRunLengthScanline(
  std::istream& in, int width, int y, unsigned char* scanline, std::string& why)
{
  unsigned char literal[128];
  for (int channel = 0; channel < 4; ++channel)
  {
    for (int x = 0; x < width;)
    {
      const int count = in.get();
      if (count == std::char_traits<char>::eof())
      {
        why = "the pixels end in scanline " + std::to_string(y);
        return false;
      }
      const bool run = count > 128;
      const int length = run ? count - 128 : count;
      if (length == 0 || length > width - x)
      {
        why = "scanline " + std::to_string(y) + " has a " + (run ? "run" : "literal") + " of " +
          std::to_string(length) + " pixels at x = " + std::to_string(x) + " of " +
          std::to_string(width);
        return false;
      }
      if (run)
      {
        const auto value = static_cast<unsigned char>(in.get()); // checked with the stream below
        for (int i = 0; i < length; ++i)
        {
          scanline[4 * (x + i) + channel] = value;
        }
      }
      else
      {
        in.read(reinterpret_cast<char*>(literal), length);
        for (int i = 0; i < length; ++i)
        {
          scanline[4 * (x + i) + channel] = literal[i];
        }
      }
      if (!in)
      {
        why = "the pixels end in scanline " + std::to_string(y);
        return false;
      }
      x += length;
    }
  }
  return true;
}
} // namespace

bool ReadRadianceHeader(std::istream& in, RadianceHeader& header, std::string& why)
{
  header = RadianceHeader();
  std::size_t budget = MaxHeader;
  std::string line;
  Line status = ReadHeaderLine(in, line, budget);
  if (line.compare(0, 2, "#?") != 0)
  {
    why = "not a Radiance HDR file (it does not start with '#?')";
    return false;
  }
  // Variables up to the blank line, then the resolution line.
  for (bool blank = false; status == Line::Read && !blank;)
  {
    status = ReadHeaderLine(in, line, budget);
    blank = status == Line::Read && line.empty();
    if (status == Line::Read && line.compare(0, 7, "FORMAT=") == 0)
    {
      std::string format = line.substr(7);
      while (!format.empty() && std::isspace(static_cast<unsigned char>(format.back())))
      {
        format.pop_back();
      }
      if (format != "32-bit_rle_rgbe")
      {
        why =
          "the HDR format '" + format.substr(0, 80) + "' is not supported (only 32-bit_rle_rgbe)";
        return false;
      }
    }
  }
  if (status == Line::Read)
  {
    status = ReadHeaderLine(in, line, budget);
  }
  if (status == Line::LineTooLong || status == Line::HeaderTooLong)
  {
    why = status == Line::LineTooLong
      ? "a line of the HDR header is longer than " + std::to_string(MaxHeaderLine) + " bytes"
      : "the HDR header is longer than " + std::to_string(MaxHeader) + " bytes";
    return false;
  }
  if (status == Line::End)
  {
    why = "the HDR header ends before its resolution line";
    return false;
  }
  std::istringstream tokens(line);
  std::string axis[2], size[2], rest;
  tokens >> axis[0] >> size[0] >> axis[1] >> size[1];
  if (!tokens || (tokens >> rest) || axis[0] != "-Y" || axis[1] != "+X")
  {
    why = "the HDR resolution line '" + line.substr(0, 80) +
      "' is not in the standard orientation '-Y height +X width'";
    return false;
  }
  return ParseSize(size[0], header.Height, why) && ParseSize(size[1], header.Width, why);
}

bool ReadRadiancePixels(
  std::istream& in, const RadianceHeader& header, float* rgb, std::string& why)
{
  const int width = header.Width;
  std::vector<unsigned char> scanline(4 * static_cast<std::size_t>(width));
  // Run-length scanlines exist only for widths 8 to 32767; a file may mix them with flat ones.
  const bool encodable = width >= 8 && width <= 0x7fff;
  for (int y = 0; y < header.Height; ++y)
  {
    std::size_t flatFrom = 0;
    if (encodable)
    {
      if (!in.read(reinterpret_cast<char*>(scanline.data()), 4))
      {
        why = "the pixels end at scanline " + std::to_string(y) + " of " +
          std::to_string(header.Height);
        return false;
      }
      const bool runLength = scanline[0] == 2 && scanline[1] == 2 && (scanline[2] & 0x80) == 0;
      if (runLength && ((scanline[2] << 8) | scanline[3]) != width)
      {
        why = "scanline " + std::to_string(y) + " claims a width of " +
          std::to_string((scanline[2] << 8) | scanline[3]) + ", the header " +
          std::to_string(width);
        return false;
      }
      if (runLength && !ReadRunLengthScanline(in, width, y, scanline.data(), why))
      {
        return false;
      }
      flatFrom = runLength ? scanline.size() : 4; // a flat scanline's first pixel is read
    }
    if (flatFrom < scanline.size() &&
      !in.read(reinterpret_cast<char*>(scanline.data() + flatFrom),
        static_cast<std::streamsize>(scanline.size() - flatFrom)))
    {
      why =
        "the pixels end at scanline " + std::to_string(y) + " of " + std::to_string(header.Height);
      return false;
    }
    float* row = rgb + 3 * static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x)
    {
      RgbeToFloat(
        &scanline[4 * static_cast<std::size_t>(x)], row + 3 * static_cast<std::size_t>(x));
    }
  }
  return true;
}
} // namespace mcv
