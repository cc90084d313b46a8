/**
 * @class vtkMCVolumeStudioEnvironmentSource
 * @brief A procedural photo-studio light probe: an equirectangular RGB radiance map.
 *
 * A dark backdrop (radiance 0.04 at the zenith to 0.14 at the horizon, a warm floor of 0.05)
 * lit by three soft round lights, in world coordinates (+Z up) as every environment is:
 * - key: warm white (9, 8.2, 7) in a disc of radius 0.35 rad towards (-0.3, -1, 0.8);
 * - rim: cool (3, 4.2, 6) in a disc of radius 0.25 rad towards (0.9, 0.6, 0.3), behind the
 *   subject for a camera on the key's side;
 * - fill: (0.5, 0.5, 0.55) in a disc of radius 0.6 rad at the zenith.
 * Each disc's edge is a logistic ramp 15 % of its radius wide, so the map has no sharp step that
 * the environment's piecewise-constant distribution would alias. The main job's scene uses it:
 * under it an object shows form (key), silhouette (rim) and cavities (AO), which the uniform
 * analytic sky flattens. Output: point scalars "radiance" (float RGB), Width x Height, row 0 at
 * the bottom (the nadir) as VTK images are, ready for
 * vtkMCVolumeEnvironment::SetEquirectangularMap.
 */
#ifndef vtkMCVolumeStudioEnvironmentSource_h
#define vtkMCVolumeStudioEnvironmentSource_h

#include "MCVolumeFiltersModule.h"
#include "vtkImageAlgorithm.h"

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeStudioEnvironmentSource : public vtkImageAlgorithm
{
public:
  static vtkMCVolumeStudioEnvironmentSource* New();
  vtkTypeMacro(vtkMCVolumeStudioEnvironmentSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Map size in pixels, width in [8, 16384], height in [4, 8192]. Default 512 x 256.
  vtkSetClampMacro(Width, int, 8, 16384);
  vtkGetMacro(Width, int);
  vtkSetClampMacro(Height, int, 4, 8192);
  vtkGetMacro(Height, int);
  ///@}

  /// The radiance towards a world direction (need not be unit length), the function the map
  /// samples at its pixel centres.
  static void Radiance(const double direction[3], double rgb[3]);

protected:
  vtkMCVolumeStudioEnvironmentSource();
  ~vtkMCVolumeStudioEnvironmentSource() override = default;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Width = 512;
  int Height = 256;

private:
  vtkMCVolumeStudioEnvironmentSource(const vtkMCVolumeStudioEnvironmentSource&) = delete;
  void operator=(const vtkMCVolumeStudioEnvironmentSource&) = delete;
};

#endif
