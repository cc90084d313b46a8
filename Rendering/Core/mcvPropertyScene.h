// mcvPropertyScene.h -- VTK's volume-property conventions for both renderers: a scene with no
// isosurface of its own renders the isosurfaces of the vtkVolume's vtkVolumeProperty, as VTK's
// isosurface blend mode (vtkGPUVolumeRayCastMapper) reads them. Internal; not wrapped.
#ifndef mcvPropertyScene_h
#define mcvPropertyScene_h

#include "MCVolumeRenderingCoreModule.h"

class vtkMCVolumeScene;
class vtkVolumeProperty;

namespace mcv
{
// The scene to render: `scene` itself when it has isosurfaces, or when `property` is null or has
// no isosurface values; otherwise `derived`, refilled from both: the camera, environment and
// image size of `scene`, a copy of its settings, and for each of the property's first 4
// isovalues c (component 0):
//   kd = the colour transfer function at c (RGB, or the grey one), ks = Specular, s =
//   SpecularPower of the property; alpha = the scalar opacity at c, the surface's opacity: a
//   surface with alpha < 1 is transmissive, kt = 1 - alpha, q = s;
// and the settings' attenuation sigma(s) from the scalar opacity with ScalarOpacityUnitDistance
// (DESIGN 1.4), the composite weighted by opacity (VTK's blend of a partly opaque isosurface).
MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeScene* SceneForProperty(
  vtkMCVolumeScene* scene, vtkVolumeProperty* property, vtkMCVolumeScene* derived);
} // namespace mcv

#endif
