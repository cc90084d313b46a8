// Fuzz target: an environment map (.exr when it starts with OpenEXR's magic number, else .hdr;
// any bytes)
// through vtkMCVolumeEnvironmentReader under a 64 MB memory limit. Every input must be loaded or
// refused with a message; nothing may crash or hang.
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkNew.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string stem = "/tmp/mcv-fuzz-env-" + std::to_string(::getpid());
  const bool exr =
    size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
  const std::string path = stem + (exr ? ".exr" : ".hdr");
  if (FILE* file = std::fopen(path.c_str(), "wb"))
  {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  vtkNew<vtkMCVolumeEnvironment> environment;
  vtkNew<vtkMCVolumeEnvironmentReader> reader;
  reader->SetFileName(path.c_str());
  reader->SetMemoryLimit(std::int64_t(64) << 20);
  const bool loaded = reader->Load(environment);
  return loaded || *reader->GetErrorMessage() ? 0 : -1;
}
