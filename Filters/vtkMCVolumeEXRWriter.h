/**
 * @class vtkMCVolumeEXRWriter
 * @brief Writes a layer image (the output of the reference renderer or the GPU mapper) to one
 * multi-channel OpenEXR file, float32, ZIP-compressed.
 *
 * Every float point-data array becomes channels `<array>.<channel>`: 1 component -> `.Z` for
 * hit.depth and `.Y` otherwise; 3 -> `.X .Y .Z` for hit.position, hit.normal and ao.bent (and
 * their .var) and `.R .G .B` otherwise; 4 -> `.R .G .B .A`. The composite is also written as the
 * plain R, G, B, A channels, so that any viewer shows the picture. Field-data int arrays (the
 * layers' sample counts) become int header attributes `mcvolume/<name>`; AddHeaderString() adds
 * string attributes. Rows are written top to bottom. The file is written to a temporary name and
 * renamed when complete, so a failed write leaves no partial file.
 */
#ifndef vtkMCVolumeEXRWriter_h
#define vtkMCVolumeEXRWriter_h

#include "MCVolumeFiltersModule.h"
#include "vtkWriter.h"

#include <string>
#include <utility>
#include <vector>

class vtkFieldData;
class vtkImageData;

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeEXRWriter : public vtkWriter
{
public:
  static vtkMCVolumeEXRWriter* New();
  vtkTypeMacro(vtkMCVolumeEXRWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Output file name (.exr).
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /// Adds a string header attribute `mcvolume/<key>`.
  void AddHeaderString(const char* key, const char* value);
  void ClearHeaderStrings();

  /// The EXR channel suffixes of an array ("Z", "Y", "XYZ", "RGB" or "RGBA" as a string).
  static std::string ChannelSuffixes(const char* arrayName, int components);

protected:
  vtkMCVolumeEXRWriter() = default;
  ~vtkMCVolumeEXRWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  std::vector<std::pair<std::string, std::string>> HeaderStrings;

  // Named float planes of W x H values, rows top to bottom, as they go into the file.
  using Planes = std::vector<std::pair<std::string, std::vector<float>>>;
  // Writes the planes with the sample counts of `fieldData` and the header strings, through a
  // temporary name.
  void WritePlanes(Planes& planes, int width, int height, vtkFieldData* fieldData);

private:
  vtkMCVolumeEXRWriter(const vtkMCVolumeEXRWriter&) = delete;
  void operator=(const vtkMCVolumeEXRWriter&) = delete;
};

#endif
