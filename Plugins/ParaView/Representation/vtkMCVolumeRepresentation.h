/**
 * @class vtkMCVolumeRepresentation
 * @brief ParaView's "Monte-Carlo Isosurfaces" representation of image data.
 *
 * The volume representation of ParaView (vtkImageVolumeRepresentation) with its mapper swapped
 * for vtkMCVolumeMapper, in the pattern of ParaView's volume-representation plugins: up to four
 * isosurfaces with their materials, the environment, the preset, the passes and the sampling
 * become properties of the representation (MCVolumeRepresentation.xml). Every still render of
 * the view adds one progressive iteration; any change of a property, the data or the camera
 * restarts the accumulation (the mapper's rule). ExportLayers() renders the view's camera
 * offline and writes every layer to one EXR.
 */
#ifndef vtkMCVolumeRepresentation_h
#define vtkMCVolumeRepresentation_h

#include "MCVolumeParaViewRepresentationModule.h"
#include "vtkImageVolumeRepresentation.h"
#include "vtkNew.h"
#include "vtkWeakPointer.h"

#include <array>
#include <string>

class vtkMCVolumeMapper;
class vtkRenderWindowInteractor;
class vtkMCVolumeScene;

class MCVOLUMEPARAVIEWREPRESENTATION_EXPORT vtkMCVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkMCVolumeRepresentation* New();
  vtkTypeMacro(vtkMCVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Most isosurfaces the representation offers.
  static constexpr int MaximumIsosurfaces = 4;

  ///@{
  /// The isosurfaces, 1 to MaximumIsosurfaces (default one, at 500): their count, each one's
  /// value in the data's units, material preset (vtkMCVolumeIsosurface::PRESET_SKIN or
  /// PRESET_BONE; default skin for the first of several, bone otherwise) and diffuse colour
  /// (default the preset's). Indices outside [0, MaximumIsosurfaces) are ignored.
  void SetNumberOfIsovalues(int count);
  void SetIsovalue(int k, double value);
  void SetMaterialPreset(int k, int preset);
  void SetMaterialColor(int k, double r, double g, double b);
  ///@}

  /// What lights the scene (vtkMCVolumeEnvironment).
  enum EnvironmentSource
  {
    ENVIRONMENT_SKY = 0,      ///< the built-in sky, the default
    ENVIRONMENT_CONSTANT = 1, ///< EnvironmentColor everywhere
    ENVIRONMENT_FILE = 2      ///< the light probe EnvironmentFileName (.hdr, .exr or a cube map)
  };
  ///@{
  /// The environment: its source (default sky), probe file, constant colour (default white),
  /// rotation about the up axis in degrees (default 0) and intensity (>= 0, default 1). A file
  /// that cannot be read is reported (vtkErrorMacro) and the sky lights the scene instead.
  void SetEnvironmentSource(int source);
  void SetEnvironmentFileName(const char* fileName);
  void SetEnvironmentColor(double r, double g, double b);
  void SetEnvironmentRotation(double degrees);
  void SetEnvironmentIntensity(double intensity);
  ///@}

  ///@{
  /// Sampling: the preset (vtkMCVolumeRenderSettings::PRESET_PREVIEW, the default, or
  /// PRESET_FINAL), the passes beyond the beauty (ambient occlusion, default on; subsurface
  /// scattering 0 off, 1 accurate, the default, 2 fast), the sampling strategy
  /// (vtkMCVolumeRenderSettings::STRATEGY_*, default MIS), the sequence (SEQUENCE_RANDOM or
  /// SEQUENCE_SOBOL, the default) and adaptive sampling (default on).
  void SetPreset(int preset);
  void SetAmbientOcclusion(bool on);
  void SetSubsurfaceScattering(int mode);
  void SetSamplingStrategy(int strategy);
  void SetSamplingSequence(int sequence);
  void SetAdaptiveSampling(bool on);
  ///@}

  /// Whether the environment replaces the view's background where no surface or prop is drawn
  /// (vtkMCVolumeRenderSettings::ShowBackground), default off: ParaView's background stays.
  void SetShowEnvironment(bool on);

  /// The layer the view shows (vtkMCVolumeMapper::DISPLAY_*), default the composite.
  void SetDisplayLayer(int layer);

  ///@{
  /// ExportLayers() renders `ExportIterations` iterations (1 to 2^24, default 16) of the view's
  /// camera and size and writes every layer to `LayersFileName` (an EXR, written whole or not at
  /// all). It needs a render of the view first and reports what stops it.
  vtkSetStringMacro(LayersFileName);
  vtkGetStringMacro(LayersFileName);
  vtkSetClampMacro(ExportIterations, int, 1, 1 << 24);
  vtkGetMacro(ExportIterations, int);
  bool ExportLayers();
  ///@}

  ///@{
  /// Where the view has a timer-capable interactor (ParaView's Qt application, a builtin or the
  /// client's session), the representation renders its view again whenever the event loop is
  /// idle until `RefineIterations` iterations (0 to 2^24, default 256; 0 turns it off), so the
  /// image converges while the user looks at it. Scripts (pvpython, pvbatch) render when they
  /// call Render().
  vtkSetClampMacro(RefineIterations, int, 0, 1 << 24);
  vtkGetMacro(RefineIterations, int);
  ///@}

  int ProcessViewRequest(
    vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo) override;

  /// The mapper that renders, for its statistics.
  vtkMCVolumeMapper* GetMCVolumeMapper();

  /// Iterations accumulated in the view since the last restart.
  int GetIterations();

  /// Whether the view's last render drew an interactive frame (ParaView's interactive renders
  /// ask for 5 frames/s: vtkMCVolumeMapper::InteractiveFrames), and the seconds it took.
  int GetLastFrameInteractive();
  double GetLastFrameTime();

protected:
  vtkMCVolumeRepresentation();
  ~vtkMCVolumeRepresentation() override;

  void UpdateMapperParameters() override;
  bool RemoveFromView(vtkView* view) override;

private:
  vtkMCVolumeRepresentation(const vtkMCVolumeRepresentation&) = delete;
  void operator=(const vtkMCVolumeRepresentation&) = delete;

  // Rebuilds the mapper's scene from the properties when one changed since the last render.
  void UpdateScene();
  void UpdateSurfaces();
  void UpdateEnvironment();
  void SurfacesChanged();
  void EnvironmentChanged();
  // The idle refinement: a repeating timer on the view's interactor, and its event.
  void WatchInteractor(vtkRenderWindowInteractor* interactor);
  void RefineWhenIdle(vtkObject* caller, unsigned long event, void* timerId);

  struct Surface
  {
    double Value = 500.0;
    int Preset = -1;                                     // -1: vtkMCVolumeIsosurface::DefaultPreset
    std::array<double, 3> Color{ { -1.0, -1.0, -1.0 } }; // negative: the preset's
  };
  std::array<Surface, MaximumIsosurfaces> Surfaces;
  int NumberOfIsovalues = 1;
  int EnvironmentSourceValue = ENVIRONMENT_SKY;
  std::string EnvironmentFile;
  std::array<double, 3> EnvironmentColorValue{ { 1.0, 1.0, 1.0 } };
  double EnvironmentRotationValue = 0.0;
  double EnvironmentIntensityValue = 1.0;
  std::string LoadedEnvironmentFile;
  // The sample counts: a preset less the passes turned off (the other settings live in the
  // scene's settings).
  int PresetValue = 0;
  bool AmbientOcclusionOn = true;
  int SubsurfaceScatteringMode = 1;

  int RefineIterations = 256;
  vtkWeakPointer<vtkRenderWindowInteractor> Interactor;
  int RefineTimer = 0;
  unsigned long RefineObserver = 0;

  char* LayersFileName = nullptr;
  int ExportIterations = 16;

  vtkNew<vtkMCVolumeMapper> Mapper;
  vtkNew<vtkMCVolumeScene> Scene;
  vtkTimeStamp SceneTime;
  vtkTimeStamp SurfacesTime;
  vtkTimeStamp EnvironmentTime;
};

#endif
