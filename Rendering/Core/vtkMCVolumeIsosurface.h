/**
 * @class vtkMCVolumeIsosurface
 * @brief One isosurface of the scalar field and its material (DESIGN.md 1.2, 1.6; paper sec. 5).
 *
 * A hit on this surface is a crossing of s(x) - Value along a ray, in either direction. The
 * material is the paper's phenomenological BSDF: diffuse kd, specular ks with exponent s around
 * the mirror direction, transmission kt with exponent q around -v or the refracted direction.
 * All colours are linear RGB reflectance factors (a white furnace returns them exactly with the
 * unbiased estimator).
 */
#ifndef vtkMCVolumeIsosurface_h
#define vtkMCVolumeIsosurface_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"

#include <string>

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeIsosurface : public vtkObject
{
public:
  static vtkMCVolumeIsosurface* New();
  vtkTypeMacro(vtkMCVolumeIsosurface, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Isovalue c_k in data units. Default 0.
  vtkSetMacro(Value, double);
  vtkGetMacro(Value, double);
  ///@}

  ///@{
  /// Diffuse coefficient kd (eq 10), RGB in [0, 1000] (Validate). Default (0.8, 0.8, 0.8).
  vtkSetVector3Macro(Diffuse, double);
  vtkGetVector3Macro(Diffuse, double);
  ///@}

  ///@{
  /// Specular coefficient ks (eq 11), RGB in [0, 1000] (Validate). Default (0.2, 0.2, 0.2).
  vtkSetVector3Macro(Specular, double);
  vtkGetVector3Macro(Specular, double);
  ///@}

  ///@{
  /// Transmission coefficient kt (eq 13), RGB in [0, 1000] (Validate). Default (0, 0, 0):
  /// opaque, no SSS pass.
  vtkSetVector3Macro(Transmission, double);
  vtkGetVector3Macro(Transmission, double);
  ///@}

  ///@{
  /// Specular exponent s, in [0, inf]; inf is a mirror. Default 32.
  vtkSetClampMacro(SpecularExponent, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SpecularExponent, double);
  ///@}

  ///@{
  /// Transmission exponent q, in [0, inf]. Default 8.
  vtkSetClampMacro(TransmissionExponent, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(TransmissionExponent, double);
  ///@}

  ///@{
  /// Index of refraction of the side where s > Value; 1 means no refraction. Range
  /// [1e-3, 1e3]. Default 1.
  vtkSetClampMacro(IndexOfRefraction, double, 1e-3, 1e3);
  vtkGetMacro(IndexOfRefraction, double);
  ///@}

  ///@{
  /// Schlick's F0, used when IndexOfRefraction is 1. Range [0, 1]. Default 0.04.
  vtkSetClampMacro(FresnelF0, double, 0.0, 1.0);
  vtkGetMacro(FresnelF0, double);
  ///@}

  ///@{
  /// Opacity, the compositing weight when the composite uses opacity. Range [0, 1]. Default 1.
  vtkSetClampMacro(Opacity, double, 0.0, 1.0);
  vtkGetMacro(Opacity, double);
  ///@}

  ///@{
  /// Gradient-scaled specular exponent (paper Fig. 5): when > 0, the exponent used at a hit is
  /// SpecularExponent * |g| * SpecularExponentGradientScale (|g| in data units per world unit).
  /// Range [0, inf). Default 0 (off).
  vtkSetClampMacro(SpecularExponentGradientScale, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SpecularExponentGradientScale, double);
  ///@}

  /// Material presets for CT scans, shared by every front end (the command line, the viewer,
  /// Python): the isovalue is left as it is.
  enum Presets
  {
    PRESET_SKIN = 0, ///< translucent skin: kd (0.85, 0.62, 0.52), ks 0.06, s 12, kt (0.9, 0.6,
                     ///< 0.5), q 3, F0 0.03, opacity 0.6
    PRESET_BONE = 1  ///< opaque bone: kd (0.9, 0.88, 0.8), ks 0.25, s 48, kt 0
  };
  /// Sets every material parameter but the isovalue to a preset (the others to their defaults).
  void ApplyPreset(int preset);

  /// The preset every front end gives surface `k` of `count` when the user names none: skin for
  /// the outer (first) of several surfaces, bone otherwise (a single surface is bone).
  static int DefaultPreset(int k, int count);

  /// True when kt is not zero, i.e. the surface lets light through to a subsurface pass.
  bool IsTransmissive() const;

  /// Checks every parameter; on failure names it in `why` and returns false.
  bool Validate(std::string& why) const;

protected:
  vtkMCVolumeIsosurface() = default;
  ~vtkMCVolumeIsosurface() override = default;

  double Value = 0.0;
  double Diffuse[3] = { 0.8, 0.8, 0.8 };
  double Specular[3] = { 0.2, 0.2, 0.2 };
  double Transmission[3] = { 0.0, 0.0, 0.0 };
  double SpecularExponent = 32.0;
  double TransmissionExponent = 8.0;
  double IndexOfRefraction = 1.0;
  double FresnelF0 = 0.04;
  double Opacity = 1.0;
  double SpecularExponentGradientScale = 0.0;

private:
  vtkMCVolumeIsosurface(const vtkMCVolumeIsosurface&) = delete;
  void operator=(const vtkMCVolumeIsosurface&) = delete;
};

#endif
