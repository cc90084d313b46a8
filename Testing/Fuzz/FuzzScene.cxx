// Fuzz target: a JSON scene (any bytes) through the command line's scene parser. Every input must
// either parse or be refused with a message; nothing may crash, hang or leak.
#include "mcvScene.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, false);
  if (document.is_discarded())
  {
    return 0;
  }
  mcvcli::Scene scene;
  std::string error;
  const bool ok = mcvcli::ParseScene(document, scene, error);
  return ok || !error.empty() ? 0 : -1;
}
