/**
 * @class vtkMCVolumeScanReader
 * @brief Reads a tomographic scan by its extension: .mhd/.mha (MetaImage), .nrrd/.nhdr (NRRD)
 * or .vti (VTK XML image), and says clearly why when it cannot.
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

  /// Reads the file; false on failure, with the reason in GetErrorMessage().
  bool Read();

  /// The volume read by the last successful Read().
  vtkImageData* GetOutput();

  /// Why the last Read() failed.
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkMCVolumeScanReader() = default;
  ~vtkMCVolumeScanReader() override;

  bool CheckMetaImageHeader(const std::string& path);

  char* FileName = nullptr;
  vtkSmartPointer<vtkImageData> Output;
  std::string ErrorMessage;

private:
  vtkMCVolumeScanReader(const vtkMCVolumeScanReader&) = delete;
  void operator=(const vtkMCVolumeScanReader&) = delete;
};

#endif
