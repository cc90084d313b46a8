/**
 * @class vtkMCVolumeLayerTable
 * @brief The layers both renderers write (DESIGN 1.8), for Python and other wrapped callers.
 *
 * Each layer's name, EXR channels, whether it is a Monte-Carlo estimate with a variance layer,
 * and the plan step that writes it, read from the one table (mcvLayerTable.h) that the renderers,
 * the EXR writer and reader, and the comparison use. Every method is static.
 */
#ifndef vtkMCVolumeLayerTable_h
#define vtkMCVolumeLayerTable_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"

#include <string>

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeLayerTable : public vtkObject
{
public:
  static vtkMCVolumeLayerTable* New();
  vtkTypeMacro(vtkMCVolumeLayerTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The layers, in the table's order (the index GetLayerName() takes).
  enum Layers
  {
    HIT_POSITION = 0,
    HIT_NORMAL,
    HIT_GRADIENT,
    HIT_DEPTH,
    HIT_SURFACE,
    ALBEDO,
    BEAUTY_DIFFUSE,
    BEAUTY_SPECULAR,
    BEAUTY_FRESNEL,
    AMBIENT_OCCLUSION,
    BENT_NORMAL,
    SUBSURFACE,
    SUBSURFACE_1,
    SUBSURFACE_2,
    SUBSURFACE_3,
    TRANSLUCENCY,
    EMISSION,
    COMPOSITE,
    ITERATIONS,
    NUMBER_OF_LAYERS
  };

  /// Number of layers in the table.
  static int GetNumberOfLayers();
  /// Name of layer i, in [0, GetNumberOfLayers()); empty outside.
  static std::string GetLayerName(int i);
  /// Channel letters of a layer ("XYZ", "RGB", "Y", "Z", "RGBA"); empty for an unknown name.
  static std::string GetChannels(const std::string& layer);
  /// Whether a layer is a Monte-Carlo estimate (it has a variance layer).
  static bool IsMonteCarlo(const std::string& layer);
  /// Whether a layer has its own sample count ("<layer>.samples" in the field data, an EXR header
  /// attribute): the Monte-Carlo layers but the composite and the bent normal.
  static bool HasSampleCount(const std::string& layer);
  /// The variance layer of a Monte-Carlo layer ("ao" -> "ao.var"); empty otherwise.
  static std::string GetVarianceName(const std::string& layer);
  /// The plan step that writes a layer ("first-hit", "beauty.diffuse", ...); empty if unknown.
  static std::string GetStep(const std::string& layer);
  /// What a layer holds, one line (as the README's table says).
  static std::string GetMeaning(const std::string& layer);

protected:
  vtkMCVolumeLayerTable() = default;
  ~vtkMCVolumeLayerTable() override = default;

private:
  vtkMCVolumeLayerTable(const vtkMCVolumeLayerTable&) = delete;
  void operator=(const vtkMCVolumeLayerTable&) = delete;
};

#endif
