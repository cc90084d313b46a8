#include "mcvResourceLimits.h"

#include <cstdio>
#include <unistd.h>

namespace mcv
{
std::int64_t DefaultMemoryLimit()
{
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0)
  {
    return std::int64_t(8) << 30; // 8 GiB where the system does not say
  }
  return static_cast<std::int64_t>(pages) * pageSize / 2;
}

std::string FormatBytes(double bytes)
{
  const char* const units[] = { "bytes", "KB", "MB", "GB", "TB", "PB", "EB" };
  int u = 0;
  while (bytes >= 1000.0 && u < 6)
  {
    bytes /= 1000.0;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof(text), u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

bool CheckedProduct(std::initializer_list<std::int64_t> factors, std::int64_t& product)
{
  constexpr std::int64_t kMax = std::int64_t(1) << 62;
  product = 1;
  for (std::int64_t f : factors)
  {
    if (f < 0 || (f != 0 && product > kMax / f))
    {
      return false;
    }
    product *= f;
  }
  return true;
}

bool WithinMemoryLimit(double bytes, std::int64_t limit, const std::string& what,
  const std::string& raise, std::string& why)
{
  const double allowed = static_cast<double>(limit > 0 ? limit : DefaultMemoryLimit());
  if (bytes <= allowed)
  {
    return true;
  }
  why = what + " would need " + FormatBytes(bytes) + ", more than the memory limit of " +
    FormatBytes(allowed) + " (" + raise + ")";
  return false;
}
} // namespace mcv
