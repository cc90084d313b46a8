/**
 * @class vtkMCVolumePhantomSource
 * @brief Procedural volumes with known fields: the default scene and the test phantoms.
 *
 * Output: float point scalars named "density" sampled at voxel centres origin + i * spacing,
 * centred on the world origin. Evaluate() gives the analytic field anywhere, so tests compare
 * against closed forms. With L the smallest extent, (dims - 1) * spacing, and R = 0.4 L:
 *
 * - SPHERE: 1000 (1 - |x|^2 / R^2); a sphere of radius R sqrt(1 - c / 1000) at isovalue c.
 * - SKIN_AND_BONE: air 0, tissue 1000, a skull shell 2000 with eye sockets, lumpy and
 *   head-shaped; skin at 500, bone at 1500.
 * - TRILINEAR: x y / R + z (exactly reproduced by trilinear interpolation); a saddle.
 * - PLANE: -z; the plane z = -c.
 * - CORNER: max(-x, -z) (solid where x <= 0 or z <= 0); a concave edge along y.
 * - UNIFORM: 1; no surface (attenuation tests).
 * - TRABECULAR: a ball of tissue 1000 (skin at 500, radius 0.95 R, lumpy) around a core of
 *   trabecular bone 2000 (bone at 1500: a gyroid lattice, |sin x cos y + sin y cos z +
 *   sin z cos x| < 0.38 at 1.6 cells per R, inside 0.8 R), the tissue cut away for x < -0.25 R
 *   so the lattice shows bare: the main job's scene (translucent skin, bone, cavities for AO).
 */
#ifndef vtkMCVolumePhantomSource_h
#define vtkMCVolumePhantomSource_h

#include "MCVolumeFiltersModule.h"
#include "vtkImageAlgorithm.h"

class MCVOLUMEFILTERS_EXPORT vtkMCVolumePhantomSource : public vtkImageAlgorithm
{
public:
  static vtkMCVolumePhantomSource* New();
  vtkTypeMacro(vtkMCVolumePhantomSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PhantomType
  {
    SPHERE = 0,
    SKIN_AND_BONE = 1,
    TRILINEAR = 2,
    PLANE = 3,
    CORNER = 4,
    UNIFORM = 5,
    TRABECULAR = 6,
  };

  ///@{
  /// Which phantom. Default SKIN_AND_BONE.
  vtkSetClampMacro(Phantom, int, SPHERE, TRABECULAR);
  vtkGetMacro(Phantom, int);
  ///@}

  /// Phantom by name ("sphere", "skin-and-bone", "trilinear", "plane", "corner", "uniform",
  /// "trabecular");
  /// returns false for an unknown name.
  bool SetPhantomByName(const char* name);
  static const char* GetPhantomName(int phantom);

  ///@{
  /// Voxels along each axis, each >= 2. Default 96 x 96 x 96.
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /// Voxel spacing, each > 0. Default 1 1 1.
  vtkSetVector3Macro(Spacing, double);
  vtkGetVector3Macro(Spacing, double);
  ///@}

  /// The analytic field at a world point.
  double Evaluate(double x, double y, double z);

  /// The R of the table above for the current dimensions and spacing.
  double GetRadius();

protected:
  vtkMCVolumePhantomSource();
  ~vtkMCVolumePhantomSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Phantom = SKIN_AND_BONE;
  int Dimensions[3] = { 96, 96, 96 };
  double Spacing[3] = { 1.0, 1.0, 1.0 };

private:
  vtkMCVolumePhantomSource(const vtkMCVolumePhantomSource&) = delete;
  void operator=(const vtkMCVolumePhantomSource&) = delete;
};

#endif
