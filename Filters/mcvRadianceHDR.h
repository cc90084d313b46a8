// mcvRadianceHDR.h -- a strict reader of Radiance RGBE (.hdr) images, the format light probes
// come in. Written here rather than taken from OpenImageIO, whose dependencies (GDAL, FFmpeg,
// GStreamer, OpenCV: 260 shared libraries) cost every process that loads MCVolume half a second
// to start; VTK's own HDR reader crashes on malformed headers.
//
// Two steps, so that the caller can weigh the image against its memory limit before a pixel is
// allocated: the header (bounded: lines of at most 4 KB, 64 KB in all), then the pixels, flat or
// in the new-style run-length scanlines, every run checked against the scanline it fills. Only
// the standard orientation "-Y H +X W" and the RGBE format are accepted; anything else is refused
// with a message. EXPOSURE is not applied (as in OpenImageIO, stb_image and Blender). The parsers
// take a stream, so the fuzz target drives them directly. Internal; not wrapped.
#ifndef mcvRadianceHDR_h
#define mcvRadianceHDR_h

#include "MCVolumeFiltersModule.h"

#include <istream>
#include <string>

namespace mcv
{
struct RadianceHeader
{
  int Width = 0;  // pixels per scanline (+X)
  int Height = 0; // scanlines, top first (-Y)
};

// Reads the header through the resolution line. False with `why` set on a file that is not a
// Radiance image, a header over its bounds, a format other than RGBE, an orientation other than
// "-Y H +X W", or a size that is negative or not a number; a size of zero is returned (not 2D).
MCVOLUMEFILTERS_EXPORT bool ReadRadianceHeader(
  std::istream& in, RadianceHeader& header, std::string& why);

// Reads header.Width x header.Height pixels after the header into `rgb` (3 floats each, top row
// first; room for them given), m * 2^(e - 136) per channel as Radiance defines it. False with
// `why` set on truncated data or a run that leaves its scanline.
MCVOLUMEFILTERS_EXPORT bool ReadRadiancePixels(
  std::istream& in, const RadianceHeader& header, float* rgb, std::string& why);
} // namespace mcv

#endif
