/**
 * @class vtkMCVolumeEnvironment
 * @brief The distant environment L_env(omega) that lights the scene (DESIGN.md 1.5).
 *
 * One of: the built-in analytic sky (default, so a scene needs no files), a constant colour, an
 * equirectangular (latitude-longitude) HDR image, or a cube map of six faces. World +Z is up;
 * Rotation turns the environment about it. Lookups are bilinear. Images are vtkImageData with
 * 3 or 4 float components per point, in VTK's row order (row 0 at the bottom), as vtkHDRReader
 * delivers them.
 */
#ifndef vtkMCVolumeEnvironment_h
#define vtkMCVolumeEnvironment_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"

#include <string>
#include <vector>

class vtkImageData;

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeEnvironment : public vtkObject
{
public:
  static vtkMCVolumeEnvironment* New();
  vtkTypeMacro(vtkMCVolumeEnvironment, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModeType
  {
    SKY = 0,
    CONSTANT = 1,
    EQUIRECTANGULAR = 2,
    CUBE_MAP = 3,
  };

  /// Current mode. Default SKY. Set by the setters below.
  vtkGetMacro(Mode, int);
  void SetModeToSky();

  ///@{
  /// Constant colour (linear RGB radiance); selects CONSTANT. Default (1, 1, 1).
  void SetConstantColor(double r, double g, double b);
  vtkGetVector3Macro(ConstantColor, double);
  ///@}

  /// Equirectangular image (width ~ 2 x height); selects EQUIRECTANGULAR. Returns false (and
  /// reports a VTK error) when the image is unusable: no RGB float data, empty, non-finite.
  bool SetEquirectangularMap(vtkImageData* image);

  /// Cube map faces in the order +X, -X, +Y, -Y, +Z, -Z of the cube's Y-up frame; selects
  /// CUBE_MAP. All faces must be square and of the same size. Returns false on error.
  bool SetCubeMap(vtkImageData* faces[6]);

  ///@{
  /// Rotation about world +Z in degrees, kept in [-180, 180]: a larger angle is the same turn,
  /// which float radians would lose. Default 0.
  void SetRotation(double degrees);
  vtkGetMacro(Rotation, double);
  ///@}

  ///@{
  /// Multiplier of the radiance, >= 0. Default 1.
  vtkSetClampMacro(Intensity, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Intensity, double);
  ///@}

  /// Radiance arriving from world direction `direction` (unit), linear RGB.
  void Radiance(const double direction[3], double rgb[3]) const;

  /// The environment as an equirectangular image in the parameterisation of
  /// mcvDirectionToEquirect, before rotation and intensity: rows top to bottom, RGB floats. An
  /// equirectangular map is returned as it is, a cube map resampled at 4 x 2 face sizes; false
  /// for the sky and a constant, which need no image. For the GPU mapper's texture.
  bool GetEquirectangularTexels(int size[2], std::vector<float>& rgb) const;

  /// False, with the reason, where a value cannot be rendered: a constant colour that is not
  /// finite and >= 0, a rotation or intensity that is not finite.
  bool Validate(std::string& why) const;

  /// Largest radiance value of the environment (for reports; the sky's peak is its sun).
  double GetMaximumRadiance() const;

protected:
  vtkMCVolumeEnvironment() = default;
  ~vtkMCVolumeEnvironment() override = default;

  struct Texture
  {
    int Width = 0;
    int Height = 0;
    std::vector<float> Rgb; // rows top to bottom
    void Bilinear(double u, double v, bool wrapU, double rgb[3]) const;
  };
  static bool CopyImage(vtkImageData* image, Texture& texture, std::string& why);

  int Mode = SKY;
  double ConstantColor[3] = { 1.0, 1.0, 1.0 };
  double Rotation = 0.0;
  double Intensity = 1.0;
  Texture Equirect;
  Texture Faces[6];

private:
  vtkMCVolumeEnvironment(const vtkMCVolumeEnvironment&) = delete;
  void operator=(const vtkMCVolumeEnvironment&) = delete;
};

#endif
