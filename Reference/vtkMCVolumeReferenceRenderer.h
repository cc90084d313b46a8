/**
 * @class vtkMCVolumeReferenceRenderer
 * @brief CPU reference renderer of the MCVolume model (DESIGN.md 1, 2.4) on Embree.
 *
 * Input: a vtkImageData volume (one scalar component). Output: a vtkImageData of ImageSize
 * pixels (the scene's ImageSize) whose point-data arrays are the named layers of DESIGN 1.8
 * (the table of mcvLayerTable.h, vtkMCVolumeLayerTable in Python):
 *
 * | array | components | meaning |
 * |---|---|---|
 * | hit.position | 3 | world position of the first hit (0 on a miss) |
 * | hit.normal | 3 | shading normal, turned to the viewer (eq 8) |
 * | hit.gradient | 1 | signed gradient magnitude, negative when turned, 0 when flagged |
 * | hit.depth | 1 | camera-space depth of the hit; 1e10 on a miss |
 * | hit.surface | 1 | index k of the surface hit, -1 on a miss |
 * | albedo | 3 | kd + ks of the first surface hit (a denoiser's guide) |
 * | beauty.diffuse, beauty.specular | 3 | unshadowed environment lighting |
 * | beauty.fresnel | 1 | Schlick Fresnel of the first hit |
 * | ao, ao.bent | 1, 3 | ambient occlusion and bent normal |
 * | sss | 3 | subsurface scattering (accurate or fast) |
 * | composite | 4 | w (beauty ao) + (1 - w) sss, alpha |
 *
 * Each Monte-Carlo layer X also has `X.var`, the per-pixel variance of its mean (Welford), and
 * its sample count per pixel in the output's field data (`X.samples`). Layers of passes that the
 * plan leaves out (DESIGN 1.9) are not produced; the statistics' plan says why.
 *
 * First hits are exact crossings of the trilinear interpolant (cell-wise cubic roots in double);
 * Embree visits only bricks of cells that can hold an isovalue. Random numbers are the shared
 * counter-based ones, so results are bit-identical for any thread count.
 *
 * Decisions where the paper is silent, all documented in Documentation/Model.md: attenuation
 * acts on transmitted (subsurface) paths only, from the first hit on, inside the volume's box;
 * the box's exterior is below every isovalue, so a primary ray that enters the box where
 * s >= c_k hits a cap there; the composite weight is 1 on an opaque first surface (kt = 0).
 */
#ifndef vtkMCVolumeReferenceRenderer_h
#define vtkMCVolumeReferenceRenderer_h

#include "MCVolumeReferenceModule.h"
#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h"

#include <memory>
#include <string>
#include <vector>

class vtkMatrix4x4;
class vtkMultiProcessController;
class vtkMCVolumeRenderStatistics;
class vtkMCVolumeScene;
class vtkVolumeProperty;

class MCVOLUMEREFERENCE_EXPORT vtkMCVolumeReferenceRenderer : public vtkImageAlgorithm
{
public:
  static vtkMCVolumeReferenceRenderer* New();
  vtkTypeMacro(vtkMCVolumeReferenceRenderer, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// What is rendered: isosurfaces, environment, settings, camera and image size. A default
  /// scene (no isosurface yet, the sky, the preview preset) is created on construction; share
  /// one with a vtkMCVolumeMapper to render the same scene on both backends.
  void SetScene(vtkMCVolumeScene* scene);
  vtkMCVolumeScene* GetScene();
  ///@}

  ///@{
  /// Optional matrix applied on top of the volume's own index-to-world map (as a vtkVolume's
  /// user matrix). Default none.
  void SetVolumeMatrix(vtkMatrix4x4* matrix);
  vtkMatrix4x4* GetVolumeMatrix();
  ///@}

  ///@{
  /// Optional vtkVolumeProperty read as VTK's isosurface blend mode reads it, when the scene has
  /// no isosurface of its own: its isosurface values, the colour transfer function's kd at each,
  /// the scalar opacity's alpha (kt = 1 - alpha) and attenuation with ScalarOpacityUnitDistance
  /// (mcvPropertyScene.h), what vtkMCVolumeMapper reads from its vtkVolume. Default none.
  void SetVolumeProperty(vtkVolumeProperty* property);
  vtkVolumeProperty* GetVolumeProperty();
  ///@}

  ///@{
  /// Whether Embree's brick grid accelerates traversal (default on); off marches every cell with
  /// the same exact intersector (the benchmark's baseline). Results are identical.
  vtkSetMacro(UseEmbree, bool);
  vtkGetMacro(UseEmbree, bool);
  vtkBooleanMacro(UseEmbree, bool);
  ///@}

  ///@{
  /// Render only the first-hit pass (benchmarks, depth/normal plates). Default off.
  vtkSetMacro(FirstHitOnly, bool);
  vtkGetMacro(FirstHitOnly, bool);
  vtkBooleanMacro(FirstHitOnly, bool);
  ///@}

  ///@{
  /// Rendering over MPI (Documentation/Distributed.md): with a controller of N > 1 processes,
  /// every process renders the same scene (call Update() on all of them), split as the settings'
  /// DistributedSplit says: by samples, each draws every N-th iteration of the samples one
  /// process would draw; by tiles, each renders every N-th row of the image. Process 0's output is
  /// the merged render (the other processes' hold their own work only). Stopping rules are
  /// decided on the merged estimate, so every process stops after the same iterations. Default
  /// none (one process); a controller of one process renders alone.
  void SetController(vtkMultiProcessController* controller);
  vtkMultiProcessController* GetController();
  ///@}

  /// Validates the scene and returns the plan (DESIGN 1.9) a render would follow, one line per
  /// pass, without rendering; empty (and a VTK error) when the scene is invalid.
  const char* ExplainPlan();

  /// Optical depth (integral of sigma) along the world segment a -> b under the current settings
  /// and input, as the subsurface pass computes it. Negative on error. For tests and tools.
  double ComputeOpticalDepth(const double a[3], const double b[3]);

  /// Figures of the last render: iterations and stop reason, plan, seconds per pass, hit and
  /// flagged pixels, total internal reflections, estimated errors (the mapper's record).
  vtkMCVolumeRenderStatistics* GetStatistics();

  ///@{
  /// Bricks of the Embree grid that can hold an isovalue, and all bricks, of the last render.
  long GetActiveBrickCount() { return this->ActiveBricks; }
  long GetBrickCount() { return this->TotalBricks; }
  ///@}

  vtkMTimeType GetMTime() override;

protected:
  vtkMCVolumeReferenceRenderer();
  ~vtkMCVolumeReferenceRenderer() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // Checks inputs, prepares the volume and the Embree scene, and computes the plan; false with
  // the reason.
  bool Prepare(vtkImageData* input, std::string& why);
  // The volume and its index-to-world map, again only when the input or the matrix changed.
  bool PrepareVolume(vtkImageData* input, std::string& why);
  // Prepare(), the image's memory and the first hit: false with the reason.
  bool PrepareRender(vtkImageData* input, std::string& why);
  // Every layer of the plan into the output, each pass writing its own.
  void WriteLayers(vtkImageData* output);
  // The progressive iterations of the Monte-Carlo passes under the settings' stopping rules,
  // `secondsBefore` into the render; over several processes, merged on the root at the end.
  void RenderIterations(vtkImageData* output, double secondsBefore);
  // Collective: the root's layers (and, under a target, the error over it) from every rank's
  // work so far; `keep` leaves the merged render in the root's output (the render's end), and
  // each other rank's own in its output.
  double MergeRanks(vtkImageData* output, bool keep);
  // MergeRanks() by samples: the ranks' moments, merged; `keep` leaves them on the root.
  double MergeMoments(vtkImageData* output, bool keep);

  vtkSmartPointer<vtkMCVolumeScene> Scene;
  vtkSmartPointer<vtkMatrix4x4> VolumeMatrix;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkMultiProcessController> Controller;
  vtkSmartPointer<vtkMCVolumeScene> PropertyScene; // the property's scene (SceneForProperty)
  bool UseEmbree = true;
  bool FirstHitOnly = false;

  vtkSmartPointer<vtkMCVolumeRenderStatistics> Statistics;
  std::string PlanDescription;
  long ActiveBricks = 0;
  long TotalBricks = 0;

private:
  vtkMCVolumeReferenceRenderer(const vtkMCVolumeReferenceRenderer&) = delete;
  void operator=(const vtkMCVolumeReferenceRenderer&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
