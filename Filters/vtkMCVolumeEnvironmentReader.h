/**
 * @class vtkMCVolumeEnvironmentReader
 * @brief Loads an environment into a vtkMCVolumeEnvironment: an equirectangular Radiance .hdr
 * or OpenEXR .exr file, or a folder holding a cube map as px, nx, py, ny, pz, nz (.hdr or .exr).
 */
#ifndef vtkMCVolumeEnvironmentReader_h
#define vtkMCVolumeEnvironmentReader_h

#include "MCVolumeFiltersModule.h"
#include "vtkObject.h"

#include <string>

class vtkMCVolumeEnvironment;

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeEnvironmentReader : public vtkObject
{
public:
  static vtkMCVolumeEnvironmentReader* New();
  vtkTypeMacro(vtkMCVolumeEnvironmentReader, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// An .hdr or .exr file, or a cube-map folder.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Bytes a map may take in memory while it is read; 0 (the default) for half of the physical
  /// memory. Range [0, 2^62].
  vtkSetClampMacro(MemoryLimit, vtkTypeInt64, 0, vtkTypeInt64(1) << 62);
  vtkGetMacro(MemoryLimit, vtkTypeInt64);
  ///@}

  /// Loads the file into `environment`; false on failure, with the reason in GetErrorMessage().
  bool Load(vtkMCVolumeEnvironment* environment);

  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkTypeInt64 MemoryLimit = 0;
  vtkMCVolumeEnvironmentReader() = default;
  ~vtkMCVolumeEnvironmentReader() override;

  char* FileName = nullptr;
  std::string ErrorMessage;

private:
  vtkMCVolumeEnvironmentReader(const vtkMCVolumeEnvironmentReader&) = delete;
  void operator=(const vtkMCVolumeEnvironmentReader&) = delete;
};

#endif
