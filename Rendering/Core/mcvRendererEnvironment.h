// mcvRendererEnvironment.h -- the renderer's image-based lighting (vtkRenderer's environment
// texture with UseImageBasedLighting on) as an MCVolume environment, so that a volume and VTK's
// PBR actors share one light (Documentation/VTKMapper.md, "Light"). Internal; not wrapped.
#ifndef mcvRendererEnvironment_h
#define mcvRendererEnvironment_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkSmartPointer.h"

#include <glm/glm.hpp>

#include <string>

class vtkImageData;
class vtkMCVolumeEnvironment;
class vtkRenderer;

namespace mcv
{
// The texture coordinates (s, t) at which VTK's image-based lighting reads an equirectangular
// texture for world direction `d` (unit): the renderer's environment frame c = (d . right,
// d . up, d . (right x up)) (vtkOpenGLPolyDataMapper's envMatrix), then s = 1/2 + atan2(c.z,
// c.x) / 2pi and t = 1/2 + asin(c.y) / pi (vtkEquirectangularToCubeMapTexture), t = 0 at the
// image's first row (VTK's bottom).
MCVOLUMERENDERINGCORE_EXPORT glm::dvec2 RendererEnvironmentTexCoord(
  const glm::dvec3& d, const glm::dvec3& up, const glm::dvec3& right);

// The renderer's equirectangular environment texture resampled into MCVolume's parameterisation
// (mcvEquirectToDirection), at the texture's width, linear RGB: 8-bit texels scaled to [0, 1]
// and decoded from sRGB where the texture says so, one or two components as grey. False with
// the reason where the texture cannot light the volume: a cube map, no image, an image that is
// not 2D or has no scalars.
MCVOLUMERENDERINGCORE_EXPORT bool ResampleRendererEnvironment(
  vtkRenderer* renderer, vtkImageData* out, std::string& why);

// The environment a renderer's image-based lighting gives, rebuilt when the texture, its image or
// the renderer's environment frame change.
class MCVOLUMERENDERINGCORE_EXPORT RendererEnvironment
{
public:
  // The environment of `renderer`'s image-based lighting; null where the renderer has none (no
  // texture, or image-based lighting off) or where it cannot be read (`why` says why).
  vtkMCVolumeEnvironment* Update(vtkRenderer* renderer, std::string& why);

private:
  std::string Key;
  std::string Failure;
  vtkSmartPointer<vtkMCVolumeEnvironment> Environment;
};
} // namespace mcv

#endif
