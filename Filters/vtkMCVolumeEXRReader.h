/**
 * @class vtkMCVolumeEXRReader
 * @brief Reads a multi-channel OpenEXR file back into a layer image, the inverse of
 * vtkMCVolumeEXRWriter: channels `<layer>.<c>` become one float point-data array per layer with
 * its components in the writer's order (XYZ, RGB, RGBA, Y or Z), rows in VTK's order, and the
 * int header attributes `mcvolume/<name>` become field-data arrays. Plain R G B A channels (the
 * writer's copy of the composite) are skipped when a `composite` layer is present.
 */
#ifndef vtkMCVolumeEXRReader_h
#define vtkMCVolumeEXRReader_h

#include "MCVolumeFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <string>

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeEXRReader : public vtkImageAlgorithm
{
public:
  static vtkMCVolumeEXRReader* New();
  vtkTypeMacro(vtkMCVolumeEXRReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .exr file.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /// Why the last update failed (also reported as a VTK error).
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkMCVolumeEXRReader();
  ~vtkMCVolumeEXRReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  std::string ErrorMessage;

private:
  vtkMCVolumeEXRReader(const vtkMCVolumeEXRReader&) = delete;
  void operator=(const vtkMCVolumeEXRReader&) = delete;
};

#endif
