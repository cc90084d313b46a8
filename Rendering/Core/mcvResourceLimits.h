// mcvResourceLimits.h -- the memory any allocation sized by input may take (a volume, an
// environment map, an image's layers), computed in 64 bits and refused above the limit with a
// message that gives the size. Internal; not wrapped.
#ifndef mcvResourceLimits_h
#define mcvResourceLimits_h

#include "MCVolumeRenderingCoreModule.h"

#include <cstdint>
#include <initializer_list>
#include <string>

namespace mcv
{
// Half of the physical memory: the default limit of a read or a render (a setting raises it).
MCVOLUMERENDERINGCORE_EXPORT std::int64_t DefaultMemoryLimit();

// "34.4 GB": a byte count for messages.
MCVOLUMERENDERINGCORE_EXPORT std::string FormatBytes(double bytes);

// a * b * ... without overflow: false when the product passes 2^62.
MCVOLUMERENDERINGCORE_EXPORT bool CheckedProduct(
  std::initializer_list<std::int64_t> factors, std::int64_t& product);

// True when `bytes` fits the limit (`limit` <= 0: the default); else false with
// "<what> would need <size>, more than the memory limit of <limit> (<how to raise it>)".
MCVOLUMERENDERINGCORE_EXPORT bool WithinMemoryLimit(double bytes, std::int64_t limit,
  const std::string& what, const std::string& raise, std::string& why);
} // namespace mcv

#endif
