/**
 * @class vtkMCVolumeScene
 * @brief What is rendered, built once and handed to either backend (DESIGN 2.4): isosurfaces,
 * environment, render settings, camera and image size.
 *
 * vtkMCVolumeMapper and vtkMCVolumeReferenceRenderer each hold one (GetScene()); give both the
 * same scene (SetScene()) and they render the same thing. The mapper takes its camera and size
 * from the vtkRenderer it renders into; the reference from the scene. Front ends (the command
 * line, the viewer, Python, the benchmark) build one scene with the material presets of
 * vtkMCVolumeIsosurface::ApplyPreset() and FrameBounds(). A change of any part modifies the
 * scene (GetMTime()), which restarts a progressive render.
 */
#ifndef vtkMCVolumeScene_h
#define vtkMCVolumeScene_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <vector>

class vtkCamera;
class vtkMCVolumeEnvironment;
class vtkMCVolumeIsosurface;
class vtkMCVolumeRenderSettings;

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeScene : public vtkObject
{
public:
  static vtkMCVolumeScene* New();
  vtkTypeMacro(vtkMCVolumeScene, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Isosurfaces, 1 to 4, in the order that gives them their index k.
  void AddIsosurface(vtkMCVolumeIsosurface* surface);
  void RemoveAllIsosurfaces();
  int GetNumberOfIsosurfaces();
  vtkMCVolumeIsosurface* GetIsosurface(int k);
  ///@}

  ///@{
  /// Render settings; a default vtkMCVolumeRenderSettings (preview preset) on construction.
  void SetSettings(vtkMCVolumeRenderSettings* settings);
  vtkMCVolumeRenderSettings* GetSettings();
  ///@}

  ///@{
  /// Environment; the built-in sky by default. A scene without one is refused at render time.
  void SetEnvironment(vtkMCVolumeEnvironment* environment);
  vtkMCVolumeEnvironment* GetEnvironment();
  ///@}

  /// Whether the environment is still the sky the scene was made with, untouched: no
  /// SetEnvironment() and no setter of it called (SetModeToSky() counts as one). The GPU mapper
  /// then lights the volume with its renderer's image-based lighting, where the renderer has it.
  bool HasDefaultEnvironment();

  ///@{
  /// Camera of the reference renderer (position, focal point, view up, view angle or parallel
  /// scale); a default vtkCamera on construction. The mapper uses its renderer's camera.
  void SetCamera(vtkCamera* camera);
  vtkCamera* GetCamera();
  ///@}

  ///@{
  /// Image size of the reference renderer in pixels, each in [1, 16384]. Default 512 x 512.
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  /// Points the camera at the centre of world bounds (xmin, xmax, ymin, ymax, zmin, zmax) from the
  /// front-right and slightly above (+Z up), far enough that a sphere of 0.6 times the largest
  /// side fills the view angle (scans are mostly air at their corners, so not the diagonal).
  /// Keeps the camera's view angle.
  void FrameBounds(const double bounds[6]);

  vtkMTimeType GetMTime() override;

protected:
  vtkMCVolumeScene();
  ~vtkMCVolumeScene() override;

  std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>> Isosurfaces;
  vtkSmartPointer<vtkMCVolumeRenderSettings> Settings;
  vtkSmartPointer<vtkMCVolumeEnvironment> Environment;
  // The environment made on construction and its time then (HasDefaultEnvironment).
  vtkMCVolumeEnvironment* DefaultEnvironment = nullptr;
  vtkMTimeType DefaultEnvironmentTime = 0;
  vtkSmartPointer<vtkCamera> Camera;
  int ImageSize[2] = { 512, 512 };

private:
  vtkMCVolumeScene(const vtkMCVolumeScene&) = delete;
  void operator=(const vtkMCVolumeScene&) = delete;
};

#endif
