/**
 * @class vtkMCVolumeScanReader
 * @brief Reads a tomographic scan by its extension: .mhd/.mha (MetaImage), .nrrd/.nhdr (NRRD)
 * or .vti (VTK XML image), and says clearly why when it cannot.
 *
 * MetaImage and NRRD are read by the project's own strict parsers (raw, zlib/gzip, either byte
 * order, a detached or an attached data file): every header field that decides what is read is
 * checked, and the data file's size compared with what the header promises, before anything is
 * allocated; a volume above the memory limit is refused with its size. VTK 9.1's MetaImage and
 * NRRD readers crash or hang on malformed headers and are not used.
 */
#ifndef vtkMCVolumeScanReader_h
#define vtkMCVolumeScanReader_h

#include "MCVolumeFiltersModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>

class vtkImageData;

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeScanReader : public vtkObject
{
public:
  static vtkMCVolumeScanReader* New();
  vtkTypeMacro(vtkMCVolumeScanReader, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The scan's file name.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Bytes a volume may take in memory (its voxels, VTK's image and the renderers' float copy);
  /// 0 (the default) for half of the physical memory. Range [0, 2^62].
  vtkSetClampMacro(MemoryLimit, vtkTypeInt64, 0, vtkTypeInt64(1) << 62);
  vtkGetMacro(MemoryLimit, vtkTypeInt64);
  ///@}

  /// Reads the file; false on failure, with the reason in GetErrorMessage().
  bool Read();

  /// The volume read by the last successful Read().
  vtkImageData* GetOutput();

  /// The file the voxels of the last successful Read() came from (a detached data file, or the
  /// scan itself), so that a caller can refuse to write over it.
  const char* GetDataFile() { return this->DataFile.c_str(); }

  /// Why the last Read() failed.
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkMCVolumeScanReader() = default;
  ~vtkMCVolumeScanReader() override;

  bool ReadHeaderAndVoxels(const std::string& path, bool metaImage, std::string& why);
  bool ReadXML(const std::string& path, std::string& why);

  char* FileName = nullptr;
  vtkTypeInt64 MemoryLimit = 0;
  vtkSmartPointer<vtkImageData> Output;
  std::string ErrorMessage;
  std::string DataFile;

private:
  vtkMCVolumeScanReader(const vtkMCVolumeScanReader&) = delete;
  void operator=(const vtkMCVolumeScanReader&) = delete;
};

#endif
