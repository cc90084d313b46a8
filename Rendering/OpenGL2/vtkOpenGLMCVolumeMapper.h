/**
 * @class vtkOpenGLMCVolumeMapper
 * @brief OpenGL implementation of vtkMCVolumeMapper: one GLSL template and one method per pass.
 *
 * Full-screen passes through vtkOpenGLQuadHelper into float framebuffers: first hit (three
 * targets: position and surface, turned normal and signed |g|, depth), then per progressive
 * iteration beauty, ambient occlusion and subsurface scattering, each merging its batch into
 * running moments (mean and M2, ping-pong), and the composite. Each pass is a GLSL template in
 * glsl/ whose //MCV::<Concern>::Dec tags pull in one include per concern (volume, camera,
 * environment, sampling, material, pass inputs), each paired with one Set*ShaderParameters
 * helper, as VTK's vtkOpenGLGPUVolumeRayCastMapper pairs its ReplaceShader* and
 * Set*ShaderParameters; the resources (volume and bricks, environment, extinction table,
 * direction table, targets) are small helpers with one update rule each (mcvGPUResources.h). The
 * volume is a 3D texture read by texelFetch with exact trilinear weights, the environment the
 * analytic sky, a constant, or an equirectangular float texture (cube maps are resampled to one).
 * Shader features are compiled out by #defines from a key of booleans and small enums (surface
 * count, environment kind, attenuation kind, SSS variant, which passes run); continuous values are
 * uniforms.
 *
 * The GPU marches with step StepFactor * (smallest spacing) and refines each sign change by
 * BisectionSteps bisections: its hit error is at most step / 2^(B+1) for crossings the step does
 * not skip; the reference's hits are exact. AO marches its few large steps as the paper does.
 */
#ifndef vtkOpenGLMCVolumeMapper_h
#define vtkOpenGLMCVolumeMapper_h

#include "MCVolumeRenderingOpenGL2Module.h"
#include "vtkMCVolumeMapper.h"

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace mcv
{
struct LayerImage;
}

class vtkCamera;

class MCVOLUMERENDERINGOPENGL2_EXPORT vtkOpenGLMCVolumeMapper : public vtkMCVolumeMapper
{
public:
  static vtkOpenGLMCVolumeMapper* New();
  vtkTypeMacro(vtkOpenGLMCVolumeMapper, vtkMCVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  bool RenderLayers(vtkRenderer* renderer, vtkVolume* volume, int iterations) override;
  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkOpenGLMCVolumeMapper();
  ~vtkOpenGLMCVolumeMapper() override;

  // Validates the scene, uploads what changed and (re)starts the accumulation when the scene
  // key changed; false with a VTK error when the scene cannot be rendered. `width` x `height`
  // pixels are the targets'; the internals' Rows say which rows of the image they are (a tile
  // split's, or all). Its steps:
  bool Prepare(vtkRenderer* renderer, vtkVolume* volume, int width, int height);
  // Prepare() on every process of a distributed RenderLayers(), which all fail together.
  bool PrepareEveryRank(vtkRenderer* renderer, vtkVolume* volume, int width, int height);
  bool PrepareContext(vtkRenderer* renderer);
  bool PrepareScene(vtkVolume* volume);
  bool PrepareView(vtkCamera* camera, int width, int height);
  std::string SceneKey(vtkRenderer* renderer, vtkVolume* volume);
  void RestartOnChange(vtkRenderer* renderer, vtkVolume* volume);

  // The first hit again and empty moments; one iteration of every Monte-Carlo pass of the plan
  // (the passes are a table of the implementation: name, GLSL template, moments, parameters).
  void RestartAccumulation();
  void RenderIteration();
  void SelectPixels();
  bool CaptureSceneDepth(vtkRenderer* renderer);
  // Interactive frames (vtkMCVolumeMapper::InteractiveFrames): what a frame was, for its timing.
  enum class FrameKind
  {
    FullIteration,
    Interactive,
    Shown // the still accumulation shown as it was
  };
  bool StillAccumulationStands(vtkRenderer* renderer, vtkVolume* volume);
  void FinishFrame(std::chrono::steady_clock::time_point start, FrameKind kind, vtkVolume* volume);
  void Display(vtkRenderer* renderer);
  void ReadLayers();
  void ReadFirstHitLayers(const mcv::LayerImage& out, const std::vector<float>& hits);
  void ReadBentNormal(const mcv::LayerImage& out, const std::vector<float>& hits);
  void ReadIterations(const mcv::LayerImage& out, const std::vector<float>& hits);
  void ReadEyePathLayers(const mcv::LayerImage& out);
  // Distributed RenderLayers(): MergeRanks() is collective and returns, on the root, the merged
  // estimate's error over the target. By samples (MergeMoments) every running pass's moments go
  // as records (mcvDistributed.h) and the merged ones are written back (`keep`: the root goes on
  // from them); by tiles the root gathers the ranks' rows of the layers (`keep`: its layers
  // become the whole image's).
  std::vector<float> PackMoments();
  void UnpackMoments(const std::vector<float>& records);
  double MergeRanks(bool keep);
  double MergeMoments(bool keep);
  double CountSamples();

private:
  vtkOpenGLMCVolumeMapper(const vtkOpenGLMCVolumeMapper&) = delete;
  void operator=(const vtkOpenGLMCVolumeMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
