#include "vtkOpenGLMCVolumeMapper.h"

#include "mcvAdaptiveSampling.h"
#include "mcvDistributed.h"
#include "mcvGPUResources.h"
#include "mcvLayerStatistics.h"
#include "mcvLayerTable.h"
#include "mcvProgressiveSchedule.h"
#include "mcvSceneSnapshot.h"
#include "mcvShaderAssembly.h"
#include "mcvShaderKey.h"
#include "mcvShaderSources.h"
#include "mcvShading.h"

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

vtkStandardNewMacro(vtkOpenGLMCVolumeMapper);

namespace
{
using Clock = std::chrono::steady_clock;
// Camera-space depth where the window's depth buffer holds nothing (its cleared 1), as
// mcvCameraFS.glsl and mcvDisplayFS.glsl read it.
constexpr float kNoProp = 3.4e38f;
// The most viewport pixels per target pixel, along an axis, of an interactive frame.
constexpr double kMaxInteractiveScale = 8.0;
// Relative change of a prop's camera-space depth that restarts the accumulation: above what a
// 24-bit depth buffer's rounding gives the same prop when VTK moves the clipping range.
constexpr double kSceneDepthChange = 1e-3;

// The snapshot's materials as uniform arrays (mcvMaterialFS.glsl).
struct MaterialUniforms
{
  float Value[4] = { 0, 0, 0, 0 };
  float Kd[4][3] = {}, Ks[4][3] = {}, Kt[4][3] = {};
  float S[4] = {}, Q[4] = {}, Ior[4] = { 1, 1, 1, 1 }, F0[4] = {}, Opacity[4] = { 1, 1, 1, 1 };
  float GradientScale[4] = {};

  MaterialUniforms() = default;
  explicit MaterialUniforms(const mcv::SceneSnapshot& snap)
  {
    for (int k = 0; k < snap.SurfaceCount; ++k)
    {
      const mcv::Material& m = snap.Materials[k];
      this->Value[k] = static_cast<float>(snap.Isovalues[k]);
      for (int c = 0; c < 3; ++c)
      {
        this->Kd[k][c] = m.Kd[c];
        this->Ks[k][c] = m.Ks[c];
        this->Kt[k][c] = m.Kt[c];
      }
      this->S[k] = m.S;
      this->Q[k] = m.Q;
      this->Ior[k] = m.Ior;
      this->F0[k] = m.F0;
      this->Opacity[k] = m.Opacity;
      this->GradientScale[k] = m.GradientScale;
    }
  }
};

// Scoped GL state for the mapper's passes: VTK leaves the scissor test on, and blending and
// depth testing must not touch float accumulation.
struct PassState
{
  vtkOpenGLState* State;
  vtkOpenGLState::ScopedglEnableDisable Scissor, Blend, Depth;
  vtkOpenGLState::ScopedglViewport Viewport;
  explicit PassState(vtkOpenGLState* state)
    : State(state)
    , Scissor(state, GL_SCISSOR_TEST)
    , Blend(state, GL_BLEND)
    , Depth(state, GL_DEPTH_TEST)
    , Viewport(state)
  {
    state->PushFramebufferBindings();
    state->vtkglDisable(GL_SCISSOR_TEST);
    state->vtkglDisable(GL_BLEND);
    state->vtkglDisable(GL_DEPTH_TEST);
  }
  ~PassState() { this->State->PopFramebufferBindings(); }
};
} // namespace

struct vtkOpenGLMCVolumeMapper::Internals
{
  using Bindings = mcv::TextureBindings;

  // The scene of the render in progress (RenderScene(): ours, or the volume property's).
  vtkMCVolumeScene* Scene = nullptr;

  // A Monte-Carlo pass: its name (the reference's, for timings), template, the step of the plan
  // that runs it, its running moments (ping-pong targets of `Attachments` RGBA planes), the
  // setter of its shader parameters, and its layer (the subsurface passes' depth).
  struct MonteCarloPass
  {
    const char* Name;
    const char* Template;
    mcv::Step RunsWith, OrWith;
    int Attachments;
    void (Internals::*Parameters)(vtkShaderProgram*, Bindings&);
    int Layer;
    std::array<mcv::Targets, 2> Moments;
  };
  enum PassIndex
  {
    BEAUTY = 0,
    AMBIENT_OCCLUSION = 1,
    SUBSURFACE = 2 // then one pass per deeper subsurface layer
  };
  static MonteCarloPass SubsurfacePass(int layer)
  {
    return { mcv::PassName(mcv::Pass::Subsurface), mcvglsl::mcvSubsurfaceFS,
      mcv::SubsurfaceStep(layer), mcv::SubsurfaceStep(layer), 2,
      &Internals::SetSubsurfaceParameters, layer, {} };
  }
  std::array<MonteCarloPass, 2 + mcv::kMaxSubsurfaceLayers> Passes = { {
    { mcv::PassName(mcv::Pass::Beauty), mcvglsl::mcvBeautyFS, mcv::Step::BeautyDiffuse,
      mcv::Step::BeautySpecular, 4, &Internals::SetBeautyParameters, 0, {} },
    { mcv::PassName(mcv::Pass::AmbientOcclusion), mcvglsl::mcvAmbientOcclusionFS,
      mcv::Step::AmbientOcclusion, mcv::Step::AmbientOcclusion, 4,
      &Internals::SetAmbientOcclusionParameters, 0, {} },
    SubsurfacePass(0),
    SubsurfacePass(1),
    SubsurfacePass(2),
    SubsurfacePass(3),
  } };
  int ActiveLayer = 0; // the layer of the Monte-Carlo pass being drawn

  vtkOpenGLRenderWindow* Window = nullptr;
  mcv::VolumeResource Volume;
  mcv::EnvironmentResource Environment;
  mcv::ExtinctionResource Extinction;
  mcv::EmissionResource Emission;
  mcv::SkipResource Skip;
  mcv::DirectionResource Directions;
  mcv::EnvironmentSamplingResource EnvironmentSampling;
  // Adaptive sampling: the pixels an iteration samples (an R8 mask), and which are hits.
  vtkSmartPointer<vtkTextureObject> ActivePixels;
  bool AdaptiveIteration = false;
  std::vector<float> HitSurfaces; // hit.surface per pixel, read once after the first hit
  mcv::Targets FirstHit, Composite;
  mcv::Targets EyePath; // translucency, emission: once per view, where the plan runs either
  int Current = 0;      // which of each pass's moments holds the running estimate
  mcv::RenderPartition Partition; // the processes sharing RenderLayers' render
  int Width = 0, Height = 0;      // of the targets: the pixels this process renders
  mcv::ImageRows Rows;            // which rows of the image they are (all, or a tile split's)
  std::string SceneKey;
  mcv::ShaderKey Key;
  std::string ShaderKey; // Key.Defines()
  mcv::FetchCounter Counter;
  std::map<std::string, std::unique_ptr<vtkOpenGLQuadHelper>> Quads;
  vtkMCVolumeRenderStatistics* PassTimes = nullptr; // set while RenderLayers times its passes

  mcv::SceneSnapshot Snap;
  MaterialUniforms Materials; // the snapshot's, as uniform arrays
  vtkMCVolumeRenderSettings* Settings = nullptr;
  vtkMCVolumeEnvironment* EnvironmentSource = nullptr;
  mcv::CameraFrame Frame;
  float Step = 0.5f, RayOffset = 1e-3f;
  float OriginRounding = 0.0f; // how far float rounding may put a stored crossing off its surface
  // The world point the shaders' frame is centred on (the volume's centre): they see world -
  // Origin, so their float positions keep their precision wherever the volume lies (in world
  // positions, a scan 1e6 units from the origin had AO 3 % too dark; at 1e7 it lost hits).
  glm::dvec3 Origin{ 0.0 };
  int MaxSteps = 1;
  int Iteration = 0;
  // In a render window, the props the renderer drew before the volume: their camera-space depth
  // per pixel (uSceneDepth), the values last uploaded (a change restarts the accumulation), and
  // whether the accumulation in the targets was made with them (RenderLayers' is without).
  vtkSmartPointer<vtkTextureObject> SceneDepth;
  mcv::SceneDepthReader SceneDepthReader;
  std::vector<float> SceneDepthValues;
  bool SceneDepthOn = false;
  int SceneDepthSize[2] = { 1, 1 };
  bool AccumulatedInWindow = false;
  // Interactive frames (Documentation/VTKMapper.md): whether the targets hold one, the viewport
  // pixels per target pixel along each axis, and the seconds the last full iteration took in the
  // window (0 before the first: that one is always full).
  bool InteractiveTargets = false;
  bool InteractiveFrame = false; // the frame being prepared is one
  double InteractiveScale = 2.0;
  double FullIterationSeconds = 0.0;

  bool Runs(mcv::Step step) const { return this->Snap.Plan.Runs[step]; }
  bool Runs(const MonteCarloPass& pass) const
  {
    return this->Runs(pass.RunsWith) || this->Runs(pass.OrWith);
  }

  template<typename Pass>
  void Timed(const char* name, Pass&& pass)
  {
    if (!this->PassTimes)
    {
      pass();
      return;
    }
    const bool counting = this->Key.CountFetches && this->Counter.Begin(this->Width, this->Height);
    glFinish();
    const auto start = Clock::now();
    pass();
    glFinish();
    this->PassTimes->AddPassTime(name, std::chrono::duration<double>(Clock::now() - start).count());
    if (counting)
    {
      double totals[4];
      this->Counter.End(totals);
      const char* const kinds[4] = { "texel", "filtered", "map", "environment" };
      for (int k = 0; k < 4; ++k)
      {
        this->PassTimes->AddPassFetches(name, kinds[k], totals[k]);
      }
    }
  }

  // The pass's program for the current shader key (mcv::AssembleShader).
  vtkShaderProgram* Program(const char* pass, const char* source)
  {
    const std::string key = std::string(pass) + "|" + this->ShaderKey;
    auto it = this->Quads.find(key);
    if (it == this->Quads.end())
    {
      const std::string fs = mcv::AssembleShader(source, this->Key);
      it = this->Quads
             .emplace(
               key, std::make_unique<vtkOpenGLQuadHelper>(this->Window, nullptr, fs.c_str(), ""))
             .first;
    }
    vtkShaderProgram* program = it->second->Program;
    if (!program || !program->GetCompiled())
    {
      return nullptr;
    }
    this->Window->GetShaderCache()->ReadyShaderProgram(program);
    return program;
  }

  // The first pass of the plan whose program the driver rejects (its log is VTK's error before
  // this), or null. Checked before anything renders: a pass without a program draws nothing, and
  // its layer would come back black from a render that reports success.
  const char* FirstUncompiledPass()
  {
    if (!this->Program(mcv::PassName(mcv::Pass::FirstHit), mcvglsl::mcvFirstHitFS))
    {
      return mcv::PassName(mcv::Pass::FirstHit);
    }
    if (this->RunsEyePath() &&
      !this->Program(mcv::PassName(mcv::Pass::EyePath), mcvglsl::mcvEyePathFS))
    {
      return mcv::PassName(mcv::Pass::EyePath);
    }
    for (const MonteCarloPass& pass : this->Passes)
    {
      if (this->Runs(pass) && !this->Program(pass.Name, pass.Template))
      {
        return pass.Name;
      }
    }
    if (!this->Program(mcv::PassName(mcv::Pass::Composite), mcvglsl::mcvCompositeFS))
    {
      return mcv::PassName(mcv::Pass::Composite);
    }
    return nullptr;
  }

  void Draw(mcv::Targets& out, const std::string& pass)
  {
    out.Bind();
    this->Window->GetState()->vtkglViewport(0, 0, out.Width(), out.Height());
    this->Quads[pass + "|" + this->ShaderKey]->Render();
  }

  // ---- one setter per GLSL concern ---------------------------------------------------------
  // mcvVolumeFS.glsl: the volume, its geometry, the isovalues, the march and the attenuation.
  void SetVolumeShaderParameters(vtkShaderProgram* p, Bindings& b)
  {
    const mcv::VolumeGrid& grid = this->Volume.Grid();
    const float dims[3] = { static_cast<float>(grid.Dims[0]), static_cast<float>(grid.Dims[1]),
      static_cast<float>(grid.Dims[2]) };
    p->SetUniform3f("uDimensions", dims);
    // vtkShaderProgram sends a vtkMatrix3x3 row by row to glUniformMatrix3fv, which reads
    // columns: element (r, c) must hold the GLSL matrix's M[r][c] (column r, row c), which is
    // glm's m[r][c] too. (Storing the mathematical M(r, c) sends the transpose: invisible on the
    // diagonal grids of axis-aligned scans, wrong for a rotated direction or user matrix.)
    vtkNew<vtkMatrix3x3> worldToIndex, gradientToWorld;
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        worldToIndex->SetElement(r, c, grid.InverseLinear[r][c]);
        gradientToWorld->SetElement(r, c, grid.GradientToWorld[r][c]);
      }
    }
    p->SetUniformMatrix("uWorldToIndex", worldToIndex);
    p->SetUniformMatrix("uGradientToWorld", gradientToWorld);
    const glm::vec3 offset(grid.Offset - this->Origin);
    p->SetUniform3f("uWorldOffset", &offset[0]);
    p->SetUniform1fv("uIsovalues", 4, this->Materials.Value);
    p->SetUniformf("uMinGradient", static_cast<float>(this->Snap.MinGradient));
    p->SetUniformf("uStep", this->Step);
    p->SetUniformi("uBisection", this->Settings->GetBisectionSteps());
    p->SetUniformi("uMaxSteps", this->MaxSteps);
    p->SetUniformf("uRayOffset", this->RayOffset);
    p->SetUniformf("uOriginRounding", this->OriginRounding);
    p->SetUniformi("uFetchCountWidth", this->Width);
    this->Extinction.SetUniforms(p);
    this->Emission.SetUniforms(p);
    this->Volume.Bind(p, b);
    this->Extinction.Bind(p, b);
    this->Emission.Bind(p, b);
    this->Skip.Bind(p, b);
  }

  // mcvImageRowsFS.glsl (in the camera's and sampling's): which rows of the image the targets
  // hold.
  void SetImageRowsShaderParameters(vtkShaderProgram* p)
  {
    p->SetUniformi("uImageFirstRow", this->Rows.First);
    p->SetUniformi("uImageRowStride", this->Rows.Stride);
  }

  // mcvCameraFS.glsl: the camera frame of mcv::MakeCameraFrame and the image size.
  void SetCameraShaderParameters(vtkShaderProgram* p)
  {
    auto set = [p](const char* name, const glm::dvec3& v)
    {
      const float f[3] = { static_cast<float>(v.x), static_cast<float>(v.y),
        static_cast<float>(v.z) };
      p->SetUniform3f(name, f);
    };
    set("uEye", this->Frame.Eye - this->Origin);
    set("uForward", this->Frame.Forward);
    set("uRight", this->Frame.Right);
    set("uUp", this->Frame.Up);
    p->SetUniformf("uHalfHeight", static_cast<float>(this->Frame.HalfHeight));
    p->SetUniformf("uAspect", static_cast<float>(this->Width) / this->Rows.Total);
    p->SetUniformi("uParallel", this->Frame.Parallel ? 1 : 0);
    const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Rows.Total) };
    p->SetUniform2f("uImageSize", size);
    this->SetImageRowsShaderParameters(p);
  }

  // mcvCameraFS.glsl's scene depth: the props drawn before the volume, in a render window.
  // Offline it is a texel of 'no prop': a sampler must have a texture of its type, or the draw
  // fails (it would share unit 0 with the volume's 3D texture).
  void SetSceneDepthShaderParameters(vtkShaderProgram* p, Bindings& b)
  {
    p->SetUniformi("uSceneDepthOn", this->SceneDepthOn ? 1 : 0);
    const float scale[2] = { static_cast<float>(this->SceneDepthSize[0]) / this->Width,
      static_cast<float>(this->SceneDepthSize[1]) / this->Rows.Total };
    p->SetUniform2f("uSceneDepthScale", scale);
    if (!this->SceneDepth)
    {
      float none = kNoProp;
      this->SceneDepth = vtkSmartPointer<vtkTextureObject>::New();
      this->SceneDepth->SetContext(this->Window);
      this->SceneDepth->Create2DFromRaw(1, 1, 1, VTK_FLOAT, &none);
      this->SceneDepthValues.clear();
      this->SceneDepthSize[0] = this->SceneDepthSize[1] = 1;
    }
    b.Add(p, "uSceneDepth", this->SceneDepth);
  }

  // mcvEnvironmentFS.glsl: the environment's kind (in the key), intensity, rotation and map.
  void SetEnvironmentShaderParameters(vtkShaderProgram* p, Bindings& b)
  {
    vtkMCVolumeEnvironment* env = this->EnvironmentSource;
    p->SetUniformf("uEnvIntensity", static_cast<float>(env->GetIntensity()));
    p->SetUniformf("uEnvRotation", static_cast<float>(env->GetRotation() * M_PI / 180.0));
    p->SetUniform3f("uEnvColor", env->GetConstantColor());
    p->SetUniform2i("uEnvSize", this->Environment.Size());
    this->Environment.Bind(p, b);
    this->EnvironmentSampling.SetUniforms(p);
    this->EnvironmentSampling.Bind(p, b);
  }

  // mcvSamplingFS.glsl: the random-number key, estimator, threshold, iteration, direction table.
  void SetSamplingShaderParameters(vtkShaderProgram* p, Bindings& b)
  {
    p->SetUniformi("uSeedValue", static_cast<int>(this->Snap.Seed));
    p->SetUniformi("uWidth", this->Width);
    this->SetImageRowsShaderParameters(p);
    p->SetUniformi("uEstimator", this->Snap.Estimator);
    p->SetUniformf("uLobeThreshold", this->Snap.LobeThreshold);
    p->SetUniformf("uFireflyClamp", this->Snap.FireflyClamp);
    if (this->Snap.Adaptive)
    {
      p->SetUniformi("uAdaptive", this->AdaptiveIteration ? 1 : 0);
      b.Add(p, "uActivePixels", this->ActivePixels);
    }
    this->Directions.Bind(p, b);
  }

  // mcvMaterialFS.glsl: the snapshot's materials.
  void SetMaterialShaderParameters(vtkShaderProgram* p)
  {
    const MaterialUniforms& m = this->Materials;
    p->SetUniform3fv("uKd", 4, m.Kd);
    p->SetUniform3fv("uKs", 4, m.Ks);
    p->SetUniform3fv("uKt", 4, m.Kt);
    p->SetUniform1fv("uExponent", 4, m.S);
    p->SetUniform1fv("uTransmissionExponent", 4, m.Q);
    p->SetUniform1fv("uExponentGradientScale", 4, m.GradientScale);
    p->SetUniform1fv("uIor", 4, m.Ior);
    p->SetUniform1fv("uF0", 4, m.F0);
    p->SetUniform1fv("uOpacity", 4, m.Opacity);
    p->SetUniformi("uOpacityWeight", this->Snap.OpacityWeight ? 1 : 0);
  }

  // mcvPassInputsFS.glsl: the first hit and a pass's previous moments.
  void BindPassInputs(vtkShaderProgram* p, Bindings& b, mcv::Targets* previous, int attachments)
  {
    b.Add(p, "uHitPosition", this->FirstHit.Texture(0));
    b.Add(p, "uHitNormal", this->FirstHit.Texture(1));
    static const char* const names[4] = { "uPrevMoments0", "uPrevMoments1", "uPrevMoments2",
      "uPrevMoments3" };
    for (int i = 0; previous && i < attachments; ++i)
    {
      b.Add(p, names[i], previous->Texture(i));
    }
    if (previous)
    {
      p->SetUniformi("uSampleRank", this->Partition.SampleRank());
      p->SetUniformi("uSampleRanks", this->Partition.SampleRanks());
    }
  }

  // ---- each pass's own parameters ------------------------------------------------------------
  void SetBeautyParameters(vtkShaderProgram* p, Bindings& b)
  {
    this->SetCameraShaderParameters(p);
    this->SetEnvironmentShaderParameters(p, b);
    this->SetSamplingShaderParameters(p, b);
    this->SetMaterialShaderParameters(p);
    p->SetUniformi("uDiffuseSamples", this->Snap.DiffuseSamples);
    p->SetUniformi("uSpecularSamples", this->Snap.SpecularSamples);
  }

  void SetAmbientOcclusionParameters(vtkShaderProgram* p, Bindings& b)
  {
    this->SetVolumeShaderParameters(p, b);
    this->SetSamplingShaderParameters(p, b);
    p->SetUniformi("uRays", this->Snap.AORays);
    p->SetUniformf("uAORadius", static_cast<float>(this->Snap.AORadius));
  }

  void SetSubsurfaceParameters(vtkShaderProgram* p, Bindings& b)
  {
    this->SetVolumeShaderParameters(p, b);
    this->SetCameraShaderParameters(p);
    this->SetEnvironmentShaderParameters(p, b);
    this->SetSamplingShaderParameters(p, b);
    this->SetMaterialShaderParameters(p);
    p->SetUniformi("uPrimary", this->Snap.SubsurfacePrimary);
    p->SetUniformi("uSecondary", this->Snap.SubsurfaceSecondary);
    p->SetUniformi("uLayer", this->ActiveLayer);
  }

  // ---- the passes ------------------------------------------------------------------------------
  void RenderFirstHit()
  {
    vtkShaderProgram* p = this->Program(mcv::PassName(mcv::Pass::FirstHit), mcvglsl::mcvFirstHitFS);
    if (!p)
    {
      return;
    }
    Bindings b;
    this->SetVolumeShaderParameters(p, b);
    this->SetCameraShaderParameters(p);
    this->SetSceneDepthShaderParameters(p, b);
    this->Draw(this->FirstHit, mcv::PassName(mcv::Pass::FirstHit));
  }

  bool RunsEyePath() const
  {
    return this->Runs(mcv::Step::Translucency) || this->Runs(mcv::Step::Emission);
  }

  // The eye path behind the first hit (translucency) and the emission along it, once per view.
  void RenderEyePath()
  {
    vtkShaderProgram* p = this->Program(mcv::PassName(mcv::Pass::EyePath), mcvglsl::mcvEyePathFS);
    if (!p)
    {
      return;
    }
    Bindings b;
    this->SetVolumeShaderParameters(p, b);
    this->SetCameraShaderParameters(p);
    this->SetSceneDepthShaderParameters(p, b);
    this->SetEnvironmentShaderParameters(p, b);
    this->SetMaterialShaderParameters(p);
    this->BindPassInputs(p, b, nullptr, 0);
    this->Draw(this->EyePath, mcv::PassName(mcv::Pass::EyePath));
  }

  // One iteration of a Monte-Carlo pass: its batch merged into the running moments.
  void RenderMonteCarloPass(MonteCarloPass& pass)
  {
    vtkShaderProgram* p = this->Program(pass.Name, pass.Template);
    if (!p)
    {
      return;
    }
    Bindings b;
    this->ActiveLayer = pass.Layer;
    (this->*pass.Parameters)(p, b);
    this->BindPassInputs(p, b, &pass.Moments[this->Current], pass.Attachments);
    this->Draw(pass.Moments[1 - this->Current], pass.Name);
  }

  void RenderComposite()
  {
    vtkShaderProgram* p =
      this->Program(mcv::PassName(mcv::Pass::Composite), mcvglsl::mcvCompositeFS);
    if (!p)
    {
      return;
    }
    Bindings b;
    this->SetCameraShaderParameters(p);
    this->SetEnvironmentShaderParameters(p, b);
    this->SetMaterialShaderParameters(p);
    this->BindPassInputs(p, b, nullptr, 0);
    p->SetUniformi("uShowBackground", this->Snap.ShowBackground ? 1 : 0);
    if (this->RunsEyePath())
    {
      b.Add(p, "uTranslucency", this->EyePath.Texture(0));
      b.Add(p, "uEmission", this->EyePath.Texture(1));
    }
    static const char* const moments[6][4] = { { "uDiffuseMean", "uDiffuseM2", "uSpecularMean",
                                                 "uSpecularM2" },
      { "uAOMean", "uAOM2", nullptr, nullptr }, { "uSSSMean", "uSSSM2", nullptr, nullptr },
      { "uSSS1Mean", "uSSS1M2", nullptr, nullptr }, { "uSSS2Mean", "uSSS2M2", nullptr, nullptr },
      { "uSSS3Mean", "uSSS3M2", nullptr, nullptr } };
    for (int i = 0; i < 6; ++i)
    {
      for (int a = 0; this->Runs(this->Passes[i]) && a < 4 && moments[i][a]; ++a)
      {
        b.Add(p, moments[i][a], this->Passes[i].Moments[this->Current].Texture(a));
      }
    }
    this->Draw(this->Composite, mcv::PassName(mcv::Pass::Composite));
  }
};

vtkOpenGLMCVolumeMapper::vtkOpenGLMCVolumeMapper()
  : Impl(new Internals)
{
}

vtkOpenGLMCVolumeMapper::~vtkOpenGLMCVolumeMapper() = default;

void vtkOpenGLMCVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  Internals& I = *this->Impl;
  for (auto& q : I.Quads)
  {
    q.second->ReleaseGraphicsResources(window);
  }
  I.Quads.clear();
  I.FirstHit.Release(window);
  I.EyePath.Release(window);
  I.Composite.Release(window);
  for (auto& pass : I.Passes)
  {
    pass.Moments[0].Release(window);
    pass.Moments[1].Release(window);
  }
  I.Volume.Release(window);
  I.Environment.Release(window);
  I.Extinction.Release(window);
  I.Emission.Release(window);
  I.Skip.Release(window);
  I.Counter.Release();
  I.Directions.Release(window);
  I.EnvironmentSampling.Release(window);
  if (I.ActivePixels)
  {
    I.ActivePixels->ReleaseGraphicsResources(window);
    I.ActivePixels = nullptr;
  }
  if (I.SceneDepth)
  {
    I.SceneDepth->ReleaseGraphicsResources(window);
    I.SceneDepth = nullptr;
  }
  I.SceneDepthReader.Release();
  I.SceneDepthValues.clear();
  I.SceneDepthOn = false;
  I.SceneKey.clear();
  I.Window = nullptr;
}

bool vtkOpenGLMCVolumeMapper::PrepareContext(vtkRenderer* renderer)
{
  Internals& I = *this->Impl;
  auto* window =
    vtkOpenGLRenderWindow::SafeDownCast(renderer ? renderer->GetRenderWindow() : nullptr);
  if (!window)
  {
    vtkErrorMacro("vtkMCVolumeMapper needs an OpenGL render window.");
    return false;
  }
  if (I.Window && I.Window != window)
  {
    this->ReleaseGraphicsResources(I.Window);
  }
  I.Window = window;
  window->MakeCurrent();
  int major = 0, minor = 0;
  window->GetOpenGLVersion(major, minor);
  if (major * 10 + minor < 32)
  {
    vtkErrorMacro("vtkMCVolumeMapper needs an OpenGL 3.2 context; this one reports "
      << major << "." << minor
      << " (a window that has not rendered yet has no context: render it once before "
         "RenderLayers()).");
    return false;
  }
  return true;
}

// The volume, the snapshot of the scene against it, and the resources it needs.
bool vtkOpenGLMCVolumeMapper::PrepareScene(vtkVolume* volume)
{
  Internals& I = *this->Impl;
  std::string why;
  if (!mcv::CheckScene(I.Scene, nullptr, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  if (!I.Volume.Update(I.Window, vtkImageData::SafeDownCast(this->GetInput()),
        volume ? volume->GetMatrix() : nullptr, why))
  {
    vtkErrorMacro("Input volume: " << why);
    return false;
  }
  const mcv::VolumeGrid& grid = I.Volume.Grid();
  if (!mcv::MakeSnapshot(I.Scene, grid.Range, grid.MinSpacing, this->FirstHitDescription(I.Scene),
        false, I.Snap, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  if (I.InteractiveFrame)
  {
    mcv::ReduceToInteractivePlan(I.Snap);
  }
  I.Materials = MaterialUniforms(I.Snap);
  this->Statistics->SetPlanDescription(I.Snap.Plan.Text());
  this->Statistics->SetPlanJSON(I.Snap.Plan.JSON());
  I.Settings = I.Scene->GetSettings();
  I.EnvironmentSource = I.Scene->GetEnvironment();
  if (!I.Environment.Update(I.Window, I.EnvironmentSource, why) ||
    !I.Extinction.Update(I.Window, I.Settings, grid.Range, why) ||
    !I.Emission.Update(I.Window, I.Settings, grid.Range, I.Runs(mcv::Step::Emission), why) ||
    !I.Skip.Update(I.Window, I.Volume,
      std::vector<float>(I.Materials.Value, I.Materials.Value + I.Snap.SurfaceCount), I.Extinction,
      this->ExactCrossings, why) ||
    !I.Directions.Update(I.Window, I.Snap.DirectionTable, why) ||
    !I.EnvironmentSampling.Update(
      I.Window, I.EnvironmentSource, I.Snap.SamplesEnvironment, I.Snap.CompensatedEnvironment, why))
  {
    vtkErrorMacro("Could not upload the scene: " << why);
    return false;
  }
  return true;
}

// The camera frame, the march, the shader key and the targets of the plan.
bool vtkOpenGLMCVolumeMapper::PrepareView(vtkCamera* camera, int width, int height)
{
  Internals& I = *this->Impl;
  std::string why;
  if (!mcv::MakeCameraFrame(camera, I.Frame, why) ||
    !mcv::CheckImageMemory(I.Settings, width, height, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  I.Width = width;
  I.Height = height;
  // March: step, bisections, the offset of secondary rays beyond the bisection's resolution.
  const mcv::VolumeGrid& grid = I.Volume.Grid();
  I.Step = static_cast<float>(I.Settings->GetStepFactor() * grid.MinSpacing);
  const double diagonal =
    glm::length(grid.Linear * glm::dvec3(grid.Dims[0] - 1, grid.Dims[1] - 1, grid.Dims[2] - 1));
  // Every march, AO's included, steps by Step.
  I.MaxSteps = static_cast<int>(std::ceil(diagonal / static_cast<double>(I.Step))) + 4;
  I.RayOffset = static_cast<float>(this->ExactCrossings
      ? I.Snap.RayOffset
      : std::max(I.Snap.RayOffset, 4.0 * I.Step / std::pow(2.0, I.Settings->GetBisectionSteps())));
  I.Origin =
    grid.Linear * (0.5 * glm::dvec3(grid.Dims[0] - 1, grid.Dims[1] - 1, grid.Dims[2] - 1)) +
    grid.Offset;
  // A crossing is stored as eye + t dir in float, in the frame centred on the volume: a few units
  // in the last place of the largest magnitude in that sum (the eye's distance from the volume's
  // centre, and from the far side of the box).
  I.OriginRounding =
    static_cast<float>(std::ldexp(2.0 * glm::length(I.Frame.Eye - I.Origin) + diagonal, -21));
  // Shader key: booleans and small enums only; continuous values are uniforms.
  mcv::ShaderKey key;
  key.Surfaces = I.Snap.SurfaceCount;
  key.Environment = I.Environment.Mode();
  key.AttenuationTF = I.Extinction.Tabulated();
  key.FastSSS = I.Snap.FastSubsurface;
  key.RunDiffuse = I.Runs(mcv::Step::BeautyDiffuse);
  key.RunSpecular = I.Runs(mcv::Step::BeautySpecular);
  key.RunAO = I.Runs(mcv::Step::AmbientOcclusion);
  key.RunSSS = I.Runs(mcv::Step::Subsurface);
  key.SubsurfaceLayers = I.Snap.Plan.Runs.SubsurfaceLayers();
  key.RunTranslucency = I.Runs(mcv::Step::Translucency);
  key.RunEmission = I.Runs(mcv::Step::Emission);
  key.Texel = I.Volume.Texel();
  key.SkipEmpty = this->EmptySpaceSkipping;
  key.FilteredMarch = this->FilteredMarching;
  key.ExactCrossings = this->ExactCrossings;
  key.DirectionTexture = I.Snap.DirectionTable;
  key.Strategy = I.Snap.Strategy;
  key.LobeSampler = I.Snap.LobeSampler;
  key.Sequence = I.Snap.Sequence;
  key.Adaptive = I.Snap.Adaptive;
  key.CountFetches = this->FetchCounting;
  key.SamePixelSamples = this->SamePixelSamples;
  I.Key = key;
  I.ShaderKey = key.Defines();
  // Targets; those of passes the plan leaves out are not allocated (or released).
  bool ok =
    I.FirstHit.Make(I.Window, width, height, 3) && I.Composite.Make(I.Window, width, height, 2);
  if (!I.RunsEyePath())
  {
    I.EyePath.Release(I.Window);
  }
  ok = (!I.RunsEyePath() || I.EyePath.Make(I.Window, width, height, 2)) && ok;
  for (auto& pass : I.Passes)
  {
    for (mcv::Targets& t : pass.Moments)
    {
      if (!I.Runs(pass))
      {
        t.Release(I.Window);
      }
      ok = (!I.Runs(pass) || t.Make(I.Window, width, height, pass.Attachments)) && ok;
    }
  }
  if (!ok)
  {
    vtkErrorMacro(
      "Could not create the float framebuffers of " << width << "x" << height << " pixels.");
  }
  return ok;
}

// Everything that restarts the accumulation. The camera by value, to 7 digits: VTK moves its
// clipping range every frame, and restores a view angle it changed (vtkWindowToImageFilter) only
// to the last bits; neither restarts. The volume by its matrix's values and its property, not its
// own time, which ParaView's representation bumps every render (SetMapper); its uploaded data by
// I.Volume.Time(), and the input's time, which a pipeline bumps before the upload.
std::string vtkOpenGLMCVolumeMapper::SceneKey(vtkRenderer* renderer, vtkVolume* volume)
{
  Internals& I = *this->Impl;
  vtkCamera* camera = renderer->GetActiveCamera();
  vtkMCVolumeScene* rendered = this->RenderScene(volume, renderer);
  std::ostringstream scene;
  scene.precision(7);
  // The scene rendered: ours, the property's, or either under the renderer's light.
  scene << rendered << ":" << (rendered ? rendered->GetMTime() : 0) << "|";
  const double* pos = camera->GetPosition();
  const double* focal = camera->GetFocalPoint();
  const double* up = camera->GetViewUp();
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  scene << this->GetMTime() << "|" << I.Volume.Time() << "|" << (input ? input->GetMTime() : 0)
        << "|" << pos[0] << "," << pos[1] << "," << pos[2] << "|" << focal[0] << "," << focal[1]
        << "," << focal[2] << "|" << up[0] << "," << up[1] << "," << up[2] << "|"
        << camera->GetViewAngle() << "|" << camera->GetParallelScale() << "|"
        << camera->GetParallelProjection() << "|" << I.Width << "x" << I.Height << "+"
        << I.Rows.First << "/" << I.Rows.Stride << "/" << I.Rows.Total << "|"
        << (volume && volume->GetProperty() ? volume->GetProperty()->GetMTime() : 0);
  if (volume)
  {
    const double* m = volume->GetMatrix()->GetData();
    for (int i = 0; i < 12; ++i)
    {
      scene << "," << m[i];
    }
  }
  return scene.str();
}

void vtkOpenGLMCVolumeMapper::RestartOnChange(vtkRenderer* renderer, vtkVolume* volume)
{
  Internals& I = *this->Impl;
  const std::string key = this->SceneKey(renderer, volume);
  if (key != I.SceneKey)
  {
    I.SceneKey = key;
    this->Statistics->SetIterations(0);
  }
}

bool vtkOpenGLMCVolumeMapper::Prepare(
  vtkRenderer* renderer, vtkVolume* volume, int width, int height)
{
  Internals& I = *this->Impl;
  std::string why;
  if (!mcv::CheckTileRows(I.Partition, I.Rows, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  if (!this->PrepareContext(renderer))
  {
    return false;
  }
  I.Scene = this->RenderScene(volume, renderer);
  if (!I.Scene)
  {
    vtkErrorMacro("No scene.");
    return false;
  }
  // The input of a pipeline is brought up to date here: RenderLayers() may come before any
  // render of the window (which would update it through the volume's bounds).
  if (vtkAlgorithm* input = this->GetInputAlgorithm())
  {
    input->Update();
  }
  // Refused before anything is allocated when the context cannot hold it.
  const bool tabulated = I.Scene->GetSettings()->GetAttenuationMode() ==
    vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION;
  const mcv::GPUMemoryPlan plan = mcv::PlanGPUMemory(vtkImageData::SafeDownCast(this->GetInput()),
    I.Scene->GetNumberOfIsosurfaces(), tabulated, width, height);
  if (!mcv::CheckGPUMemory(plan, I.Scene->GetSettings()->GetMemoryLimit(), why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  if (!this->PrepareScene(volume) || !this->PrepareView(renderer->GetActiveCamera(), width, height))
  {
    return false;
  }
  if (const char* pass = I.FirstUncompiledPass())
  {
    vtkErrorMacro("The OpenGL driver could not compile the program of the "
      << pass << " pass (its log is above): nothing was rendered.");
    return false;
  }
  double targets = I.FirstHit.Bytes() + I.Composite.Bytes() + I.EyePath.Bytes();
  for (auto& pass : I.Passes)
  {
    targets += pass.Moments[0].Bytes() + pass.Moments[1].Bytes();
  }
  this->Statistics->SetGPUMemory("volume", I.Volume.Bytes());
  this->Statistics->SetGPUMemory("skipping", I.Skip.Bytes());
  this->Statistics->SetGPUMemory(
    "environment", I.Environment.Bytes() + I.EnvironmentSampling.Bytes());
  this->Statistics->SetGPUMemory("targets", targets);
  this->Statistics->SetGPUMemory("transfer functions", I.Extinction.Bytes() + I.Emission.Bytes());
  this->RestartOnChange(renderer, volume);
  return true;
}

// The first hit again, and empty accumulators.
void vtkOpenGLMCVolumeMapper::RestartAccumulation()
{
  Internals& I = *this->Impl;
  this->Statistics->SetIterations(0);
  I.Timed(mcv::PassName(mcv::Pass::FirstHit), [&] { I.RenderFirstHit(); });
  if (I.RunsEyePath())
  {
    I.Timed(mcv::PassName(mcv::Pass::EyePath), [&] { I.RenderEyePath(); });
  }
  I.HitSurfaces.clear();
  I.Current = 0;
  for (auto& pass : I.Passes)
  {
    if (pass.Moments[0].Valid())
    {
      pass.Moments[0].Clear(I.Window->GetState());
    }
  }
}

// One progressive iteration of every Monte-Carlo pass of the plan.
void vtkOpenGLMCVolumeMapper::RenderIteration()
{
  Internals& I = *this->Impl;
  I.Iteration = this->Statistics->GetIterations();
  this->SelectPixels();
  for (auto& pass : I.Passes)
  {
    if (I.Runs(pass))
    {
      I.Timed(pass.Name, [&] { I.RenderMonteCarloPass(pass); });
    }
  }
  I.Current = 1 - I.Current;
  this->Statistics->SetIterations(I.Iteration + 1);
}

// Adaptive sampling (mcvAdaptiveSampling.h, the reference's rule): after the warm-up, the mask of
// the pixels whose composite has the largest estimated error, from the composite read back.
void vtkOpenGLMCVolumeMapper::SelectPixels()
{
  Internals& I = *this->Impl;
  // Over several processes the full iterations are the single process's (the same work).
  I.AdaptiveIteration =
    I.Snap.Adaptive && !mcv::AdaptiveIterationIsFull(I.Partition.GlobalIteration(I.Iteration));
  if (!I.Snap.Adaptive)
  {
    return;
  }
  if (!I.ActivePixels)
  {
    I.ActivePixels = vtkSmartPointer<vtkTextureObject>::New();
    I.ActivePixels->SetContext(I.Window);
  }
  if (!I.AdaptiveIteration)
  {
    // The mask stays bound (a sampler must have a texture), unread.
    if (static_cast<int>(I.ActivePixels->GetWidth()) != I.Width ||
      static_cast<int>(I.ActivePixels->GetHeight()) != I.Height)
    {
      const std::vector<std::uint8_t> all(static_cast<size_t>(I.Width) * I.Height, 255);
      I.ActivePixels->Create2DFromRaw(
        I.Width, I.Height, 1, VTK_UNSIGNED_CHAR, const_cast<std::uint8_t*>(all.data()));
    }
    return;
  }
  if (I.HitSurfaces.empty())
  {
    I.HitSurfaces = I.FirstHit.Read(0);
  }
  const auto start = Clock::now();
  I.RenderComposite();
  const std::vector<float> variance = I.Composite.Read(1);
  const size_t pixels = static_cast<size_t>(I.Width) * I.Height;
  std::vector<float> error(pixels, -1.0f);
  for (size_t i = 0; i < pixels; ++i)
  {
    if (I.HitSurfaces[4 * i + 3] >= 0.0f)
    {
      error[i] = std::sqrt(variance[4 * i] + variance[4 * i + 1] + variance[4 * i + 2]);
    }
  }
  std::vector<std::uint8_t> active;
  mcv::SelectAdaptivePixels(error, active);
  for (std::uint8_t& a : active)
  {
    a = a ? 255 : 0;
  }
  I.ActivePixels->Create2DFromRaw(I.Width, I.Height, 1, VTK_UNSIGNED_CHAR, active.data());
  this->Statistics->AddPassTime(
    mcv::kAdaptiveSelectionTime, std::chrono::duration<double>(Clock::now() - start).count());
}

// Each running pass's moments are pairs of targets: mean and count (RGB, A), then M2 (RGB).
std::vector<float> vtkOpenGLMCVolumeMapper::PackMoments()
{
  Internals& I = *this->Impl;
  std::vector<float> records;
  for (auto& pass : I.Passes)
  {
    for (int a = 0; I.Runs(pass) && a < pass.Attachments; a += 2)
    {
      const std::vector<float> mean = pass.Moments[I.Current].Read(a);
      const std::vector<float> m2 = pass.Moments[I.Current].Read(a + 1);
      for (size_t i = 0; i < mean.size(); i += 4)
      {
        const float r[mcv::kMomentRecord] = { mean[i + 3], mean[i], mean[i + 1], mean[i + 2], m2[i],
          m2[i + 1], m2[i + 2] };
        records.insert(records.end(), r, r + mcv::kMomentRecord);
      }
    }
  }
  return records;
}

// The samples this process drew, over pixels and Monte-Carlo layers (the bent normal's are AO's).
double vtkOpenGLMCVolumeMapper::CountSamples()
{
  Internals& I = *this->Impl;
  double samples = 0.0;
  for (auto& pass : I.Passes)
  {
    const int layers = &pass == &I.Passes[Internals::AMBIENT_OCCLUSION] ? 2 : pass.Attachments;
    for (int a = 0; I.Runs(pass) && a < layers; a += 2)
    {
      const std::vector<float> mean = pass.Moments[I.Current].Read(a);
      for (size_t i = 3; i < mean.size(); i += 4)
      {
        samples += mean[i];
      }
    }
  }
  return samples;
}

// Into the pass's other (scratch) moments, which then hold the running estimate.
void vtkOpenGLMCVolumeMapper::UnpackMoments(const std::vector<float>& records)
{
  Internals& I = *this->Impl;
  const float* r = records.data();
  for (auto& pass : I.Passes)
  {
    for (int a = 0; I.Runs(pass) && a < pass.Attachments; a += 2)
    {
      std::vector<float> mean(4 * static_cast<size_t>(I.Width) * I.Height), m2(mean.size());
      for (size_t i = 0; i < mean.size(); i += 4, r += mcv::kMomentRecord)
      {
        mean[i] = r[1], mean[i + 1] = r[2], mean[i + 2] = r[3], mean[i + 3] = r[0];
        m2[i] = r[4], m2[i + 1] = r[5], m2[i + 2] = r[6], m2[i + 3] = 0.0f;
      }
      pass.Moments[1 - I.Current].Write(a, mean);
      pass.Moments[1 - I.Current].Write(a + 1, m2);
    }
  }
  I.Current = 1 - I.Current;
}

double vtkOpenGLMCVolumeMapper::MergeRanks(bool keep)
{
  Internals& I = *this->Impl;
  const auto start = Clock::now();
  double error = -1.0;
  if (I.Partition.SplitsTiles())
  {
    // The ranks' rows, put together on the root: the render's (read back already), or the image
    // to estimate on.
    if (!keep)
    {
      I.RenderComposite();
      this->ReadLayers();
    }
    vtkNew<vtkImageData> whole;
    this->Statistics->AddMerge(
      mcv::GatherImageRows(I.Partition, this->Layers, I.Rows.Total, whole));
    if (I.Partition.IsRoot() && keep)
    {
      this->Layers = whole;
    }
    else if (I.Partition.IsRoot())
    {
      error = mcv::ErrorOverTarget(whole, I.Settings);
    }
  }
  else
  {
    error = this->MergeMoments(keep);
  }
  this->Statistics->AddPassTime(
    mcv::kMergeTime, std::chrono::duration<double>(Clock::now() - start).count());
  return error;
}

double vtkOpenGLMCVolumeMapper::MergeMoments(bool keep)
{
  Internals& I = *this->Impl;
  std::vector<float> records = this->PackMoments();
  this->Statistics->AddMerge(mcv::ReduceMomentsToRoot(I.Partition, records));
  double error = -1.0;
  if (I.Partition.IsRoot())
  {
    this->UnpackMoments(records);
    if (!keep)
    {
      // The estimate from the merged moments; the root goes on from its own.
      I.RenderComposite();
      this->ReadLayers();
      error = mcv::ErrorOverTarget(this->Layers, I.Settings);
      I.Current = 1 - I.Current;
    }
  }
  return error;
}

// Over several processes, each learns whether any failed before the first collective step (a
// missing file or too small a GPU on one node stops all of them with its message, instead of
// leaving the others waiting): the errors of Prepare() are held back and the first failing
// rank's is reported on every rank.
bool vtkOpenGLMCVolumeMapper::PrepareEveryRank(
  vtkRenderer* renderer, vtkVolume* volume, int width, int height)
{
  const mcv::RenderPartition& partition = this->Impl->Partition;
  if (!partition.Distributed())
  {
    return this->Prepare(renderer, volume, width, height);
  }
  std::string held;
  vtkNew<vtkCallbackCommand> hold;
  hold->SetClientData(&held);
  hold->SetCallback(
    [](vtkObject*, unsigned long, void* clientData, void* callData)
    {
      std::string& message = *static_cast<std::string*>(clientData);
      if (message.empty())
      {
        message = mcv::ErrorEventMessage(static_cast<const char*>(callData));
      }
    });
  const unsigned long tag = this->AddObserver(vtkCommand::ErrorEvent, hold);
  const bool prepared = this->Prepare(renderer, volume, width, height);
  this->RemoveObserver(tag);
  const std::string failure = mcv::FirstFailure(
    partition, prepared ? std::string() : (held.empty() ? "the GPU render failed" : held));
  if (!failure.empty())
  {
    vtkErrorMacro(<< failure);
  }
  return failure.empty();
}

bool vtkOpenGLMCVolumeMapper::RenderLayers(vtkRenderer* renderer, vtkVolume* volume, int iterations)
{
  const auto start = Clock::now();
  int* size = renderer ? renderer->GetSize() : nullptr;
  if (!size || size[0] < 1 || size[1] < 1)
  {
    vtkErrorMacro("RenderLayers needs a renderer in a render window of non-zero size.");
    return false;
  }
  this->Statistics->Reset();
  this->Statistics->SetRenderer("gpu");
  Internals& I = *this->Impl;
  vtkMCVolumeScene* scene = this->RenderScene(volume, renderer);
  I.Partition = mcv::RenderPartition::Of(this->Controller, scene ? scene->GetSettings() : nullptr);
  I.Rows = I.Partition.RowsOf(size[1]);
  if (!this->PrepareEveryRank(renderer, volume, size[0], I.Rows.Count))
  {
    return false;
  }
  // Offline layers are the volume's alone, whatever the window last drew.
  I.SceneDepthOn = false;
  I.AccumulatedInWindow = false;
  {
    PassState state(I.Window->GetState());
    // Offline, each pass is timed to its end (glFinish), which costs little next to the readback.
    I.PassTimes = this->Statistics;
    this->RestartAccumulation();
    auto estimate = [&]
    {
      if (I.Partition.Distributed())
      {
        return this->MergeRanks(false);
      }
      // The estimate the user gets afterwards, from the layers read back.
      I.RenderComposite();
      this->ReadLayers();
      return mcv::ErrorOverTarget(this->Layers, I.Settings);
    };
    auto elapsed = [&]
    {
      glFinish();
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    std::string reason;
    const int done = mcv::RunProgressive(
      I.Settings, iterations, I.Snap.Plan.Runs.AnyMonteCarlo(),
      [&](int) { this->RenderIteration(); }, estimate, elapsed, reason, I.Partition);
    this->Statistics->SetStopReason(reason);
    this->Statistics->SetSamplesPerRank(
      mcv::GatherFromEveryRank(I.Partition, this->CountSamples()));
    if (I.Partition.SplitsSamples())
    {
      this->MergeRanks(true);
    }
    this->Statistics->SetIterations(done);
    I.Timed(mcv::PassName(mcv::Pass::Composite), [&] { I.RenderComposite(); });
    I.PassTimes = nullptr;
    this->ReadLayers();
    if (I.Partition.SplitsTiles())
    {
      this->MergeRanks(true);
    }
  }
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
  {
    vtkErrorMacro("OpenGL error " << error << " while rendering the layers.");
    return false;
  }
  this->Statistics->MeasureLayers(this->Layers);
  std::string why;
  if (!this->Statistics->CheckFiniteLayers(why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  this->Statistics->SetRenderTime(std::chrono::duration<double>(Clock::now() - start).count());
  return true;
}

namespace
{
// The variance of the mean of `samples` samples from one channel's M2 (the shared model's).
float VarianceOfMean(float m2, float samples)
{
  return mcv::mcvVarianceOfMean(mcv::vec3(m2), samples).x;
}

// A Monte-Carlo layer read back from its moments (mean and count in one target, M2 in the next),
// on hit pixels; misses keep the layer's miss value.
void PutMoments(const mcv::LayerImage& out, mcv::Layer layer, mcv::Targets& t, int meanIndex,
  const std::vector<float>& hits)
{
  const std::vector<float> mean = t.Read(meanIndex), m2 = t.Read(meanIndex + 1);
  vtkFloatArray* value = out[layer];
  vtkFloatArray* variance = out.VarianceOf(layer);
  const int components = value->GetNumberOfComponents();
  for (vtkIdType i = 0; i < value->GetNumberOfTuples(); ++i)
  {
    if (hits[4 * i + 3] < 0.0f)
    {
      continue;
    }
    for (int c = 0; c < components; ++c)
    {
      value->SetComponent(i, c, mean[4 * i + c]);
      variance->SetComponent(i, c, VarianceOfMean(m2[4 * i + c], mean[4 * i + 3]));
    }
  }
}
} // namespace

void vtkOpenGLMCVolumeMapper::ReadLayers()
{
  Internals& I = *this->Impl;
  vtkNew<vtkImageData> layers;
  const mcv::LayerImage out = mcv::MakeLayerImage(layers, I.Width, I.Height, I.Snap.Plan.Runs,
    I.Snap.SamplesPerIteration, this->Statistics->GetIterations());
  const std::vector<float> hits = I.FirstHit.Read(0);
  this->ReadFirstHitLayers(out, hits);
  if (I.Runs(mcv::Step::BeautyDiffuse))
  {
    PutMoments(
      out, mcv::Layer::BeautyDiffuse, I.Passes[Internals::BEAUTY].Moments[I.Current], 0, hits);
  }
  if (I.Runs(mcv::Step::BeautySpecular))
  {
    PutMoments(
      out, mcv::Layer::BeautySpecular, I.Passes[Internals::BEAUTY].Moments[I.Current], 2, hits);
  }
  if (I.Runs(mcv::Step::AmbientOcclusion))
  {
    PutMoments(out, mcv::Layer::AmbientOcclusion,
      I.Passes[Internals::AMBIENT_OCCLUSION].Moments[I.Current], 0, hits);
    this->ReadBentNormal(out, hits);
  }
  for (int j = 0; j < I.Snap.Plan.Runs.SubsurfaceLayers(); ++j)
  {
    PutMoments(out, mcv::SubsurfaceLayer(j), I.Passes[Internals::SUBSURFACE + j].Moments[I.Current],
      0, hits);
  }
  this->ReadIterations(out, hits);
  this->ReadEyePathLayers(out);
  // The composite target holds the composite, and its variance with the Fresnel term in alpha.
  const std::vector<float> c0 = I.Composite.Read(0), c1 = I.Composite.Read(1);
  vtkFloatArray* variance = out.VarianceOf(mcv::Layer::Composite);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(I.Width) * I.Height; ++i)
  {
    out[mcv::Layer::Composite]->SetTypedTuple(i, &c0[4 * i]);
    out[mcv::Layer::BeautyFresnel]->SetValue(i, hits[4 * i + 3] >= 0.0f ? c1[4 * i + 3] : 0.0f);
    if (variance)
    {
      variance->SetTypedTuple(i, &c1[4 * i]);
    }
  }
  this->Layers = layers;
}

// Translucency and emission (every pixel: the emission reaches misses too).
void vtkOpenGLMCVolumeMapper::ReadEyePathLayers(const mcv::LayerImage& out)
{
  Internals& I = *this->Impl;
  const mcv::Layer layers[2] = { mcv::Layer::Translucency, mcv::Layer::Emission };
  for (int a = 0; a < 2; ++a)
  {
    vtkFloatArray* layer = out[layers[a]];
    if (!layer)
    {
      continue;
    }
    const std::vector<float> values = I.EyePath.Read(a);
    for (vtkIdType i = 0; i < layer->GetNumberOfTuples(); ++i)
    {
      layer->SetTypedTuple(i, &values[4 * i]);
    }
  }
}

// The iterations that sampled each hit pixel: a running layer's sample count (its moments' alpha)
// over the samples one iteration adds.
void vtkOpenGLMCVolumeMapper::ReadIterations(
  const mcv::LayerImage& out, const std::vector<float>& hits)
{
  Internals& I = *this->Impl;
  const mcv::Layer counted = mcv::IterationsCountedBy(I.Snap);
  if (counted == mcv::Layer::Count)
  {
    return;
  }
  const int pass = counted == mcv::Layer::AmbientOcclusion
    ? Internals::AMBIENT_OCCLUSION
    : (counted == mcv::Layer::Subsurface ? Internals::SUBSURFACE : Internals::BEAUTY);
  const std::vector<float> mean =
    I.Passes[pass].Moments[I.Current].Read(counted == mcv::Layer::BeautySpecular ? 2 : 0);
  const float perIteration =
    static_cast<float>(I.Snap.SamplesPerIteration[static_cast<int>(counted)]);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(I.Width) * I.Height; ++i)
  {
    if (hits[4 * i + 3] >= 0.0f)
    {
      out[mcv::Layer::Iterations]->SetValue(i, std::round(mean[4 * i + 3] / perIteration));
    }
  }
}

// Position and surface, the turned normal and signed |g|, depth; and the albedo of the surface hit.
void vtkOpenGLMCVolumeMapper::ReadFirstHitLayers(
  const mcv::LayerImage& out, const std::vector<float>& hits)
{
  Internals& I = *this->Impl;
  const std::vector<float> normals = I.FirstHit.Read(1), depths = I.FirstHit.Read(2);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(I.Width) * I.Height; ++i)
  {
    const int k = static_cast<int>(hits[4 * i + 3]);
    if (k < 0)
    {
      continue;
    }
    const glm::vec3 position(
      glm::dvec3(hits[4 * i], hits[4 * i + 1], hits[4 * i + 2]) + I.Origin); // back to world
    out[mcv::Layer::HitPosition]->SetTypedTuple(i, &position[0]);
    out[mcv::Layer::HitNormal]->SetTypedTuple(i, &normals[4 * i]);
    out[mcv::Layer::HitGradient]->SetValue(i, normals[4 * i + 3]);
    out[mcv::Layer::HitDepth]->SetValue(i, depths[4 * i]);
    out[mcv::Layer::HitSurface]->SetValue(i, static_cast<float>(k));
    const mcv::Material& m = I.Snap.Materials[k];
    const glm::vec3 albedo = m.Kd + m.Ks;
    out[mcv::Layer::Albedo]->SetTypedTuple(i, &albedo[0]);
  }
}

// The bent normal: the normalised mean of the open directions, its variance over the squared
// length (first order); the shading normal where no direction was open.
void vtkOpenGLMCVolumeMapper::ReadBentNormal(
  const mcv::LayerImage& out, const std::vector<float>& hits)
{
  Internals& I = *this->Impl;
  mcv::Targets& moments = I.Passes[Internals::AMBIENT_OCCLUSION].Moments[I.Current];
  const std::vector<float> mean = moments.Read(2), m2 = moments.Read(3);
  const std::vector<float> normals = I.FirstHit.Read(1);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(I.Width) * I.Height; ++i)
  {
    if (hits[4 * i + 3] < 0.0f)
    {
      continue;
    }
    const glm::vec3 m(mean[4 * i], mean[4 * i + 1], mean[4 * i + 2]);
    const float len = glm::length(m);
    for (int c = 0; c < 3; ++c)
    {
      out[mcv::Layer::BentNormal]->SetComponent(i, c, len > 0.0f ? m[c] / len : normals[4 * i + c]);
      out.VarianceOf(mcv::Layer::BentNormal)
        ->SetComponent(
          i, c, len > 0.0f ? VarianceOfMean(m2[4 * i + c], mean[4 * i + 3]) / (len * len) : 0.0f);
    }
  }
}

void vtkOpenGLMCVolumeMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  const auto start = Clock::now();
  int* size = renderer->GetSize();
  if (!size || size[0] < 1 || size[1] < 1)
  {
    return;
  }
  Internals& I = *this->Impl;
  if (I.Partition.Distributed())
  {
    // A window accumulates alone, all of its rows: after a distributed RenderLayers() it starts
    // afresh.
    I.Partition = mcv::RenderPartition();
    this->Statistics->SetIterations(0);
  }
  const bool interactive =
    this->InteractiveFrames && volume && volume->GetAllocatedRenderTime() < I.FullIterationSeconds;
  if (interactive && this->StillAccumulationStands(renderer, volume))
  {
    this->Display(renderer);
    this->FinishFrame(start, FrameKind::Shown, volume);
    return;
  }
  const double scale = interactive ? I.InteractiveScale : 1.0;
  const int width = std::max(1, static_cast<int>(std::lround(size[0] / scale)));
  const int height = std::max(1, static_cast<int>(std::lround(size[1] / scale)));
  I.Rows = I.Partition.RowsOf(height);
  I.InteractiveFrame = interactive;
  const bool prepared = this->Prepare(renderer, volume, width, height);
  I.InteractiveFrame = false;
  if (!prepared)
  {
    return;
  }
  if (this->CaptureSceneDepth(renderer) || !I.AccumulatedInWindow ||
    I.InteractiveTargets != interactive)
  {
    this->Statistics->SetIterations(0);
    I.AccumulatedInWindow = true;
    I.InteractiveTargets = interactive;
  }
  {
    PassState state(I.Window->GetState());
    if (this->Statistics->GetIterations() == 0)
    {
      this->RestartAccumulation();
    }
    this->RenderIteration();
    I.RenderComposite();
  }
  this->Display(renderer);
  this->FinishFrame(start, interactive ? FrameKind::Interactive : FrameKind::FullIteration, volume);
}

// Whether an interactive frame may show the still accumulation as it is: it is one (not an
// interactive frame's) and nothing it depends on changed, the props included.
bool vtkOpenGLMCVolumeMapper::StillAccumulationStands(vtkRenderer* renderer, vtkVolume* volume)
{
  Internals& I = *this->Impl;
  const int* size = renderer->GetSize();
  return I.Window && I.AccumulatedInWindow && !I.InteractiveTargets &&
    this->Statistics->GetIterations() > 0 && I.Width == size[0] && I.Height == size[1] &&
    this->SceneKey(renderer, volume) == I.SceneKey && !this->CaptureSceneDepth(renderer);
}

// Times the frame to its end. A full iteration's time is what the allocated render time is
// weighed against; an interactive frame sizes the next to it: the frame's cost is mostly per
// pixel, so the scale per axis follows the square root of the time over 80 % of the budget, by at
// most a factor of 1.5 a frame.
void vtkOpenGLMCVolumeMapper::FinishFrame(
  std::chrono::steady_clock::time_point start, FrameKind kind, vtkVolume* volume)
{
  Internals& I = *this->Impl;
  glFinish();
  const auto end = Clock::now();
  const double seconds = std::chrono::duration<double>(end - start).count();
  this->LastFrameTime = seconds;
  this->LastFrameEnd = std::chrono::duration<double>(end.time_since_epoch()).count();
  this->LastFrameInteractive = kind == FrameKind::Interactive;
  this->LastFrameScale = kind == FrameKind::Interactive ? I.InteractiveScale : 1.0;
  if (kind == FrameKind::FullIteration)
  {
    I.FullIterationSeconds = seconds;
  }
  else if (kind == FrameKind::Interactive)
  {
    const double budget = std::max(volume->GetAllocatedRenderTime(), 1e-3);
    const double change = std::clamp(std::sqrt(seconds / (0.8 * budget)), 1.0 / 1.5, 1.5);
    I.InteractiveScale = std::clamp(I.InteractiveScale * change, 1.0, kMaxInteractiveScale);
  }
}

// The depth the renderer's props left in the viewport, read from the framebuffer the volume is
// drawn into: VTK draws volumes after its opaque and translucent props, so these hide it where
// they are in front. Kept as camera-space depth, which VTK's per-frame moves of the clipping range
// leave alone (window depth does not). True when it changed since the last frame.
bool vtkOpenGLMCVolumeMapper::CaptureSceneDepth(vtkRenderer* renderer)
{
  Internals& I = *this->Impl;
  const int* size = renderer->GetSize();
  const int* origin = renderer->GetOrigin();
  std::vector<float> depth;
  std::string why;
  if (!I.SceneDepthReader.Read(
        I.Window->GetState(), origin[0], origin[1], size[0], size[1], depth, why))
  {
    // The volume is still drawn, over every prop: say so once per failing frame.
    vtkWarningMacro(<< why << "; the volume is drawn as if no prop hid it.");
  }
  double range[2];
  renderer->GetActiveCamera()->GetClippingRange(range);
  const double n = range[0], f = range[1];
  for (float& d : depth)
  {
    // Window depth back through the camera's projection (glFrustum's or glOrtho's).
    d = d >= 1.0f
      ? kNoProp
      : static_cast<float>(I.Frame.Parallel ? n + d * (f - n) : f * n / (f - d * (f - n)));
  }
  bool changed = depth.size() != I.SceneDepthValues.size();
  for (size_t i = 0; !changed && i < depth.size(); ++i)
  {
    const double a = depth[i], b = I.SceneDepthValues[i];
    changed = std::abs(a - b) > kSceneDepthChange * std::max(std::abs(a), std::abs(b));
  }
  if (changed || !I.SceneDepth)
  {
    I.SceneDepthValues = depth;
    if (!I.SceneDepth)
    {
      I.SceneDepth = vtkSmartPointer<vtkTextureObject>::New();
      I.SceneDepth->SetContext(I.Window);
    }
    I.SceneDepth->Create2DFromRaw(size[0], size[1], 1, VTK_FLOAT, depth.data());
    I.SceneDepthSize[0] = size[0];
    I.SceneDepthSize[1] = size[1];
  }
  I.SceneDepthOn = true;
  return changed;
}

// Shows the chosen layer in the renderer's viewport, over whatever the renderer drew before; hits
// write their depth (mcvDisplayFS.glsl).
void vtkOpenGLMCVolumeMapper::Display(vtkRenderer* renderer)
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("display", mcvglsl::mcvDisplayFS);
  if (!p)
  {
    vtkErrorMacro("The OpenGL driver could not compile the program that shows the layers (its "
                  "log is above).");
    return;
  }
  vtkOpenGLState* state = I.Window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depth(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  // Depth is written, and tested: the rays already ended at the props in front, but the texel
  // of a reduced interactive frame can reach past a prop's edge.
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LEQUAL);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(
    GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  // The layer shown and, for beauty, the second one added to it; a layer the plan leaves out
  // shows the composite.
  auto running = [&](int pass) -> mcv::Targets& { return I.Passes[pass].Moments[I.Current]; };
  vtkTextureObject* layer = I.Composite.Texture(0);
  vtkTextureObject* second = nullptr;
  const int shown = this->DisplayLayer;
  if (shown == DISPLAY_BEAUTY && running(Internals::BEAUTY).Valid())
  {
    layer = running(Internals::BEAUTY).Texture(0);
    second = running(Internals::BEAUTY).Texture(2);
  }
  else if (shown == DISPLAY_AMBIENT_OCCLUSION && running(Internals::AMBIENT_OCCLUSION).Valid())
  {
    layer = running(Internals::AMBIENT_OCCLUSION).Texture(0);
  }
  else if (shown == DISPLAY_SUBSURFACE && running(Internals::SUBSURFACE).Valid())
  {
    layer = running(Internals::SUBSURFACE).Texture(0);
  }
  else if (shown == DISPLAY_NORMAL)
  {
    layer = I.FirstHit.Texture(1);
  }
  const bool composite = layer == I.Composite.Texture(0);
  mcv::TextureBindings b;
  b.Add(p, "uLayer", layer);
  b.Add(p, "uSecondLayer", second ? second : layer);
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
  b.Add(p, "uHitNormal", I.FirstHit.Texture(1));
  b.Add(p, "uHitDepth", I.FirstHit.Texture(2));
  b.Add(p, "uSceneDepth", I.SceneDepth);
  double range[2];
  renderer->GetActiveCamera()->GetClippingRange(range);
  const float clipping[2] = { static_cast<float>(range[0]), static_cast<float>(range[1]) };
  p->SetUniform2f("uClippingRange", clipping);
  p->SetUniformi("uParallel", I.Frame.Parallel ? 1 : 0);
  int* size = renderer->GetSize();
  int* origin = renderer->GetOrigin();
  const float layerSize[2] = { static_cast<float>(I.Width), static_cast<float>(I.Height) };
  p->SetUniform2f("uLayerSize", layerSize);
  p->SetUniformi("uUpsample", I.Width != size[0] || I.Height != size[1]);
  p->SetUniformi("uAddSecond", second != nullptr);
  p->SetUniformi("uGrey", !composite && shown == DISPLAY_AMBIENT_OCCLUSION);
  p->SetUniformi("uNormal", !composite && shown == DISPLAY_NORMAL);
  p->SetUniformi("uComposite", composite);
  state->vtkglViewport(origin[0], origin[1], size[0], size[1]);
  I.Quads["display|" + I.ShaderKey]->Render();
}

void vtkOpenGLMCVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Plan:\n" << this->Statistics->GetPlanDescription();
}
