/**
 * @class vtkMCVolumeMapper
 * @brief GPU Monte-Carlo volume mapper of the MCVolume model (DESIGN.md 2.3), GL-free base.
 *
 * A vtkVolumeMapper that renders the paper's passes of isosurfaces of its input: first hit,
 * beauty (diffuse, specular, Fresnel), ambient occlusion, subsurface scattering and composite,
 * with the same settings, isosurface materials, environment and layer names as
 * vtkMCVolumeReferenceRenderer. New() returns the OpenGL implementation
 * (vtkOpenGLMCVolumeMapper) when MCVolume::RenderingOpenGL2 is linked and initialised, as VTK
 * splits vtkGPUVolumeRayCastMapper; this base class renders nothing and says so.
 *
 * In a render window each Render() adds one progressive iteration and shows the running
 * composite; a change of camera, data, transfer function, material, environment, settings or
 * size restarts the accumulation. RenderLayers() renders a number of iterations offline and
 * returns every layer as a vtkImageData (GetLayers()), which vtkMCVolumeEXRWriter writes.
 */
#ifndef vtkMCVolumeMapper_h
#define vtkMCVolumeMapper_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeMapper.h"

#include <memory>
#include <string>

namespace mcv
{
class RendererEnvironment;
}
class vtkImageData;
class vtkMultiProcessController;
class vtkMCVolumeRenderStatistics;
class vtkMCVolumeScene;

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkMCVolumeMapper* New();
  vtkTypeMacro(vtkMCVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// What is rendered: isosurfaces, environment and settings (DESIGN 2.4). A default scene (no
  /// isosurface yet, the sky, the preview preset) is created on construction; share one with a
  /// vtkMCVolumeReferenceRenderer to render the same scene on both backends. The mapper renders
  /// with its renderer's active camera and viewport size, not the scene's.
  void SetScene(vtkMCVolumeScene* scene);
  vtkMCVolumeScene* GetScene();
  ///@}

  ///@{
  /// Jump over bricks of 32^3, then 8^3 cells whose value range holds no change of inside-ness
  /// (default on). The hits are those of the plain march; off only to measure what skipping saves.
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  vtkBooleanMacro(EmptySpaceSkipping, bool);
  ///@}

  ///@{
  /// March on the texture unit's trilinear filter (one fetch per step) and locate crossings and
  /// gradients with exact weights (eight fetches each), default on. Off: every step reads the
  /// exact field, as the reference does (slower; the crossings differ only where the field grazes
  /// an isovalue within the filter's rounding, see Documentation/Performance.md).
  vtkSetMacro(FilteredMarching, bool);
  vtkGetMacro(FilteredMarching, bool);
  vtkBooleanMacro(FilteredMarching, bool);
  ///@}

  ///@{
  /// Find every crossing the reference finds, default off. On: a step whose two samples show no
  /// change but whose brick's slope bound allows one between them (a thin shell, a grazing ray,
  /// two crossings within one step) is tested on the exact cubic of each cell it crosses, a
  /// bisected crossing is finished by the secant of its bracket, and secondary rays start at the
  /// reference's offset: every layer's bias against the reference falls below 0.2 % on the shared
  /// scans, for 1.9x the first hit's time and 2.5-3x AO's and SSS's on llvmpipe
  /// (Documentation/Performance.md). Off: the paper's march, which steps over pairs of crossings
  /// closer than a step (AO up to 1.9 % off the reference on a noisy 4 mm MRI).
  vtkSetMacro(ExactCrossings, bool);
  vtkGetMacro(ExactCrossings, bool);
  vtkBooleanMacro(ExactCrossings, bool);
  ///@}

  ///@{
  /// Count each marching pass's texture fetches into the statistics (GetPassFetches), default
  /// off: a debug variant of the shaders that stores per-pixel counts in a shader storage buffer
  /// (needs OpenGL 4.3 or ARB_shader_storage_buffer_object) and is slower; for benchmarks.
  vtkSetMacro(FetchCounting, bool);
  vtkGetMacro(FetchCounting, bool);
  vtkBooleanMacro(FetchCounting, bool);
  ///@}

  ///@{
  /// Every pixel draws the same random numbers (default off; the GPU mapper only): neighbouring
  /// pixels' secondary rays then leave in the same directions and march side by side. The image
  /// is wrong (the noise is one pattern repeated); the benchmark times it as the bound on what
  /// ordering rays into coherent bundles could gain (Documentation/Performance.md).
  vtkSetMacro(SamePixelSamples, bool);
  vtkGetMacro(SamePixelSamples, bool);
  vtkBooleanMacro(SamePixelSamples, bool);
  ///@}

  ///@{
  /// Interactive frames in VTK's convention, default on (Documentation/VTKMapper.md). When the
  /// volume's allocated render time (from vtkRenderWindow::GetDesiredUpdateRate, which
  /// vtkRenderWindowInteractor raises to 15 frames/s while the user drags, shared among the
  /// renderer's props) is shorter than the last full iteration took, Render() draws an
  /// interactive frame within it: the first hit, one diffuse and one specular sample of beauty
  /// and one of SSS where it runs, at a size reduced to fit the budget (between 1 and 8 viewport
  /// pixels per target pixel along each axis), brought up to the viewport by a depth- and
  /// normal-aware filter. Back at the still rate, the full plan accumulates again: from scratch if
  /// the view or the scene changed, else where it was. Off: every Render() adds one full iteration.
  vtkSetMacro(InteractiveFrames, bool);
  vtkGetMacro(InteractiveFrames, bool);
  vtkBooleanMacro(InteractiveFrames, bool);
  ///@}

  ///@{
  /// The last Render() in a window: whether it drew an interactive frame (or showed the still
  /// accumulation unchanged during an interaction, which counts as still), its viewport pixels per
  /// target pixel along an axis (1 for a full iteration), the seconds it took to its end
  /// (glFinish), and when it ended (seconds of std::chrono::steady_clock, for a host that refines
  /// while idle and must wait out a drag).
  vtkGetMacro(LastFrameInteractive, bool);
  vtkGetMacro(LastFrameScale, double);
  vtkGetMacro(LastFrameTime, double);
  vtkGetMacro(LastFrameEnd, double);
  ///@}

  /// What Render() shows in the viewport.
  enum DisplayLayers
  {
    DISPLAY_COMPOSITE = 0,         ///< the running composite (sRGB), the default
    DISPLAY_BEAUTY = 1,            ///< beauty.diffuse + beauty.specular (sRGB)
    DISPLAY_AMBIENT_OCCLUSION = 2, ///< ao, grey
    DISPLAY_SUBSURFACE = 3,        ///< sss (sRGB)
    DISPLAY_NORMAL = 4             ///< hit.normal mapped from [-1, 1] to [0, 1], linear
  };
  ///@{
  /// Layer shown by Render(), DISPLAY_COMPOSITE by default. A layer the plan leaves out (e.g. AO
  /// with no rays) shows the composite instead. Like every setting, a change restarts the
  /// accumulation.
  vtkSetClampMacro(DisplayLayer, int, DISPLAY_COMPOSITE, DISPLAY_NORMAL);
  vtkGetMacro(DisplayLayer, int);
  ///@}

  /// Renders `iterations` progressive iterations of every pass of the plan for the renderer's
  /// camera and size, from scratch, and keeps every layer for GetLayers(). With `iterations` 0
  /// the settings decide when to stop, as for the reference: Iterations, TimeBudget,
  /// TargetError. The renderer's window must have rendered once (that makes its OpenGL
  /// context). Returns false (and reports a VTK error) when it cannot. The base class has no
  /// GPU and always fails.
  virtual bool RenderLayers(vtkRenderer* renderer, vtkVolume* volume, int iterations);

  ///@{
  /// Sample-parallel RenderLayers() over MPI (Documentation/Distributed.md): with a controller
  /// of N > 1 processes, each with its own GL context and the same scene, every process draws
  /// every N-th iteration of the samples one process would draw and process 0's GetLayers() is
  /// the merged render (the others' hold their own samples). Stopping rules are decided on the
  /// merged estimate, so every process stops after the same iterations. Render() in a window
  /// ignores it. Default none (one process).
  void SetController(vtkMultiProcessController* controller);
  vtkMultiProcessController* GetController();
  ///@}

  /// The layers of the last RenderLayers(), named as the reference's (see the README).
  vtkImageData* GetLayers();

  /// Figures of the last RenderLayers() (the reference's record): iterations and stop reason,
  /// plan, seconds per pass (each bounded by glFinish), hit pixels, estimated errors. While
  /// rendering in a window, the iterations accumulated so far.
  vtkMCVolumeRenderStatistics* GetStatistics();

  /// Validates the scene against the input volume and returns the plan a render would follow,
  /// one line per pass, without a GPU; empty (and a VTK error) when the scene is invalid.
  std::string ExplainPlan();

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;

  vtkMTimeType GetMTime() override;

protected:
  vtkMCVolumeMapper();
  ~vtkMCVolumeMapper() override;

  vtkSmartPointer<vtkMCVolumeScene> Scene;
  // How this backend finds the first hit in `scene`, for the plan's first line.
  std::string FirstHitDescription(vtkMCVolumeScene* scene);
  // The scene a render of `volume` uses: Scene, or when it has no isosurface the one the
  // volume's vtkVolumeProperty describes (mcv::SceneForProperty), rebuilt when either changes;
  // lit by `renderer`'s image-based lighting where the scene's environment is its untouched
  // default (vtkMCVolumeScene::HasDefaultEnvironment).
  vtkMCVolumeScene* RenderScene(vtkVolume* volume, vtkRenderer* renderer);
  vtkSmartPointer<vtkMCVolumeScene> PropertyScene;
  vtkMTimeType PropertySceneTime = 0;
  vtkMCVolumeScene* LitByRenderer(vtkMCVolumeScene* scene, vtkRenderer* renderer);
  std::unique_ptr<mcv::RendererEnvironment> RendererLight;
  vtkSmartPointer<vtkMCVolumeScene> LitScene; // the scene again, under the renderer's light
  vtkMCVolumeScene* LitSceneSource = nullptr; // the scene it copies
  std::string RendererLightFailure;           // the last one warned about

  vtkSmartPointer<vtkImageData> Layers;
  vtkSmartPointer<vtkMultiProcessController> Controller;
  vtkSmartPointer<vtkMCVolumeRenderStatistics> Statistics;
  bool EmptySpaceSkipping = true;
  bool FilteredMarching = true;
  bool ExactCrossings = false;
  bool FetchCounting = false;
  bool SamePixelSamples = false;
  int DisplayLayer = DISPLAY_COMPOSITE;
  bool InteractiveFrames = true;
  bool LastFrameInteractive = false;
  double LastFrameScale = 1.0;
  double LastFrameTime = 0.0;
  double LastFrameEnd = 0.0;

private:
  vtkMCVolumeMapper(const vtkMCVolumeMapper&) = delete;
  void operator=(const vtkMCVolumeMapper&) = delete;
};

#endif
