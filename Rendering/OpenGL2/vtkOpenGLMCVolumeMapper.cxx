#include "vtkOpenGLMCVolumeMapper.h"

#include "mcvDirectionTable.h"
#include "mcvLayerStatistics.h"
#include "mcvProgressiveSchedule.h"
#include "mcvSceneSnapshot.h"
#include "mcvShaderKey.h"
#include "mcvShaderSources.h"
#include "mcvShading.h"
#include "mcvLayerTable.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "mcvVolumeGrid.h"

#include "vtkCamera.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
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

// A framebuffer with `count` RGBA32F texture attachments.
struct Targets
{
  vtkSmartPointer<vtkOpenGLFramebufferObject> Fbo;
  int Count = 0;
  int Width = 0;
  int Height = 0;

  bool Make(vtkOpenGLRenderWindow* window, int width, int height, int count)
  {
    if (this->Fbo && this->Width == width && this->Height == height && this->Count == count)
    {
      return true;
    }
    this->Release(window);
    this->Fbo = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Fbo->SetContext(window);
    window->GetState()->PushFramebufferBindings();
    const bool ok = this->Fbo->PopulateFramebuffer(width, height, true, count, VTK_FLOAT, false, 0, 0);
    window->GetState()->PopFramebufferBindings();
    this->Count = ok ? count : 0;
    this->Width = width;
    this->Height = height;
    return ok;
  }
  vtkTextureObject* Texture(int i) { return this->Fbo->GetColorAttachmentAsTextureObject(i); }
  // Binds the framebuffer with all its attachments as draw buffers. glDrawBuffers is called
  // directly: VTK 9.1's state cache can skip ActivateDrawBuffers' call when another framebuffer
  // had the same count, leaving only attachment 0 written.
  void Bind()
  {
    this->Fbo->Bind();
    this->Fbo->ActivateDrawBuffers(this->Count);
    GLenum buffers[8];
    for (int i = 0; i < this->Count; ++i)
    {
      buffers[i] = GL_COLOR_ATTACHMENT0 + i;
    }
    glDrawBuffers(this->Count, buffers);
  }
  void Clear(vtkOpenGLState* state)
  {
    this->Bind();
    state->vtkglViewport(0, 0, this->Width, this->Height);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
  }
  // All attachments as float RGBA planes, rows bottom to top (VTK's order).
  std::vector<float> Read(int i)
  {
    std::vector<float> pixels(static_cast<size_t>(this->Width) * this->Height * 4);
    this->Fbo->Bind();
    glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
    glReadPixels(0, 0, this->Width, this->Height, GL_RGBA, GL_FLOAT, pixels.data());
    return pixels;
  }
  void Release(vtkWindow* window)
  {
    if (this->Fbo)
    {
      this->Fbo->ReleaseGraphicsResources(window);
      this->Fbo = nullptr;
    }
    this->Count = 0;
  }
};

struct SurfaceUniforms
{
  float Value[4] = { 0, 0, 0, 0 };
  float Kd[4][3] = {}, Ks[4][3] = {}, Kt[4][3] = {};
  float S[4] = {}, Q[4] = {}, Ior[4] = { 1, 1, 1, 1 }, F0[4] = {}, Opacity[4] = { 1, 1, 1, 1 };
  float GradientScale[4] = {};
};
} // namespace

struct vtkOpenGLMCVolumeMapper::Internals
{
  vtkOpenGLRenderWindow* Window = nullptr;
  mcv::VolumeGrid Grid;
  vtkImageData* GridInput = nullptr;
  vtkMTimeType GridTime = 0;
  vtkSmartPointer<vtkTextureObject> VolumeTexture, BrickTexture, EnvTexture, SigmaTexture, DirectionTexture;
  int Texel = mcv::ShaderKey::TEXEL_FLOAT;
  vtkMTimeType EnvTime = 0;
  vtkMTimeType SigmaTime = 0;
  double SigmaRange[2] = { 0.0, 0.0 };
  int EnvSize[2] = { 1, 1 };
  Targets FirstHit, Beauty[2], Occlusion[2], Subsurface[2], Composite;
  int Current = 0;
  int Width = 0, Height = 0;
  std::string SceneKey;
  std::string ShaderKey;
  std::map<std::string, std::unique_ptr<vtkOpenGLQuadHelper>> Quads;
  vtkMCVolumeRenderStatistics* PassTimes = nullptr; // set while RenderLayers times its passes

  template <typename Pass>
  void Timed(const char* name, Pass&& pass)
  {
    if (!this->PassTimes)
    {
      pass();
      return;
    }
    glFinish();
    const auto start = std::chrono::steady_clock::now();
    pass();
    glFinish();
    this->PassTimes->AddPassTime(name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  mcv::SceneSnapshot Snap;
  bool Runs(mcv::Step step) const { return this->Snap.Plan.Runs[step]; }
  bool RunsBeauty() const { return this->Runs(mcv::Step::BeautyDiffuse) || this->Runs(mcv::Step::BeautySpecular); }
  int EnvMode = 0;
  bool AttenuationTF = false;
  SurfaceUniforms Surfaces;
  // The snapshot's materials as uniform arrays.
  void SetSurfaces()
  {
    this->Surfaces = SurfaceUniforms();
    for (int k = 0; k < this->Snap.SurfaceCount; ++k)
    {
      const mcv::Material& m = this->Snap.Materials[k];
      this->Surfaces.Value[k] = static_cast<float>(this->Snap.Isovalues[k]);
      for (int c = 0; c < 3; ++c)
      {
        this->Surfaces.Kd[k][c] = m.Kd[c];
        this->Surfaces.Ks[k][c] = m.Ks[c];
        this->Surfaces.Kt[k][c] = m.Kt[c];
      }
      this->Surfaces.S[k] = m.S;
      this->Surfaces.Q[k] = m.Q;
      this->Surfaces.Ior[k] = m.Ior;
      this->Surfaces.F0[k] = m.F0;
      this->Surfaces.Opacity[k] = m.Opacity;
      this->Surfaces.GradientScale[k] = m.GradientScale;
    }
  }
  vtkMCVolumeRenderSettings* Settings = nullptr;
  vtkMCVolumeEnvironment* Environment = nullptr;
  float Eye[3], Forward[3], Right[3], Up[3];
  float HalfHeight = 1, Aspect = 1;
  int Parallel = 0;
  float Step = 0.5f, RayOffset = 1e-3f, Sigma = 0.0f;
  float SigmaMin = 0.0f, SigmaScale = 0.0f;
  int SigmaSize = 2;
  int MaxSteps = 1;
  int Iteration = 0;

  // The pass's program for the current shader key: the template with the shared model and the
  // volume helpers substituted and the key's #defines in front of them.
  vtkShaderProgram* Program(const char* pass, const char* source)
  {
    const std::string key = std::string(pass) + "|" + this->ShaderKey;
    auto it = this->Quads.find(key);
    if (it == this->Quads.end())
    {
      std::string fs = source;
      const std::string shading = this->ShaderKey + mcvglsl::SharedModel;
      vtkShaderProgram::Substitute(fs, "//MCV::Shading::Dec", shading);
      vtkShaderProgram::Substitute(fs, "//MCV::Volume::Dec", mcvglsl::mcvVolumeFS);
      it = this->Quads.emplace(key, std::make_unique<vtkOpenGLQuadHelper>(this->Window, nullptr, fs.c_str(), "")).first;
    }
    vtkShaderProgram* program = it->second->Program;
    if (!program || !program->GetCompiled())
    {
      return nullptr;
    }
    this->Window->GetShaderCache()->ReadyShaderProgram(program);
    return program;
  }

  // The volume as a 3D texture of its native precision: 8/16-bit integers as integer texels
  // (exact, half or a quarter of float's memory), everything else as float; and the bricks'
  // value ranges for empty-space skipping.
  bool UploadVolume(std::string& why)
  {
    this->VolumeTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->VolumeTexture->SetContext(this->Window);
    const int* dims = this->Grid.Dims;
    const size_t count = this->Grid.Values.size();
    bool ok = false;
    auto upload = [&](auto typed, int vtkType, GLenum internalFormat, GLenum glType) {
      std::vector<decltype(typed)> texels(count);
      std::transform(this->Grid.Values.begin(), this->Grid.Values.end(), texels.begin(),
        [](float v) { return static_cast<decltype(typed)>(v); });
      this->VolumeTexture->SetInternalFormat(internalFormat);
      this->VolumeTexture->SetFormat(GL_RED_INTEGER);
      this->VolumeTexture->SetDataType(glType);
      ok = this->VolumeTexture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, vtkType, texels.data());
    };
    switch (this->Grid.ScalarType)
    {
      case VTK_UNSIGNED_CHAR:
        this->Texel = mcv::ShaderKey::TEXEL_UNSIGNED;
        upload(std::uint8_t(), VTK_UNSIGNED_CHAR, GL_R8UI, GL_UNSIGNED_BYTE);
        break;
      case VTK_SIGNED_CHAR:
      case VTK_CHAR:
        this->Texel = mcv::ShaderKey::TEXEL_SIGNED;
        upload(std::int8_t(), VTK_SIGNED_CHAR, GL_R8I, GL_BYTE);
        break;
      case VTK_UNSIGNED_SHORT:
        this->Texel = mcv::ShaderKey::TEXEL_UNSIGNED;
        upload(std::uint16_t(), VTK_UNSIGNED_SHORT, GL_R16UI, GL_UNSIGNED_SHORT);
        break;
      case VTK_SHORT:
        this->Texel = mcv::ShaderKey::TEXEL_SIGNED;
        upload(std::int16_t(), VTK_SHORT, GL_R16I, GL_SHORT);
        break;
      default:
        this->Texel = mcv::ShaderKey::TEXEL_FLOAT;
        ok = this->VolumeTexture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, VTK_FLOAT, this->Grid.Values.data());
    }
    int bricks[3];
    std::vector<float> ranges;
    this->Grid.BrickRanges(mcv::kBrickCells, bricks, ranges);
    this->BrickTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->BrickTexture->SetContext(this->Window);
    ok = ok && this->BrickTexture->Create3DFromRaw(bricks[0], bricks[1], bricks[2], 2, VTK_FLOAT, ranges.data());
    if (!ok)
    {
      why = "the 3D textures could not be created (out of GPU memory?)";
      this->VolumeTexture = nullptr;
      this->BrickTexture = nullptr;
    }
    return ok;
  }

  void SetCommon(vtkShaderProgram* p)
  {
    const float dims[3] = { static_cast<float>(this->Grid.Dims[0]), static_cast<float>(this->Grid.Dims[1]),
      static_cast<float>(this->Grid.Dims[2]) };
    p->SetUniform3f("uDimensions", dims);
    p->SetUniformi("uBrickCells", mcv::kBrickCells);
    vtkNew<vtkMatrix3x3> w2i, g2w;
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        w2i->SetElement(r, c, this->Grid.InverseLinear[c][r]);
        g2w->SetElement(r, c, this->Grid.GradientToWorld[c][r]);
      }
    }
    p->SetUniformMatrix("uWorldToIndex", w2i);
    p->SetUniformMatrix("uGradientToWorld", g2w);
    const float offset[3] = { static_cast<float>(this->Grid.Offset.x), static_cast<float>(this->Grid.Offset.y),
      static_cast<float>(this->Grid.Offset.z) };
    p->SetUniform3f("uWorldOffset", offset);
    p->SetUniform1fv("uIsovalues", 4, this->Surfaces.Value);
    p->SetUniformf("uMinGradient", static_cast<float>(this->Snap.MinGradient));
    p->SetUniformf("uStep", this->Step);
    p->SetUniformi("uBisection", this->Settings->GetBisectionSteps());
    p->SetUniformi("uMaxSteps", this->MaxSteps);
    p->SetUniformf("uRayOffset", this->RayOffset);
    p->SetUniformi("uSeedValue", static_cast<int>(this->Snap.Seed));
    p->SetUniformi("uWidth", this->Width);
    p->SetUniform3f("uEye", this->Eye);
    p->SetUniform3f("uForward", this->Forward);
    p->SetUniform3f("uRight", this->Right);
    p->SetUniform3f("uUp", this->Up);
    p->SetUniformf("uHalfHeight", this->HalfHeight);
    p->SetUniformf("uAspect", this->Aspect);
    p->SetUniformi("uParallel", this->Parallel);
    const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
    p->SetUniform2f("uImageSize", size);
    p->SetUniformf("uEnvIntensity", static_cast<float>(this->Environment->GetIntensity()));
    p->SetUniformf("uEnvRotation", static_cast<float>(this->Environment->GetRotation() * M_PI / 180.0));
    const double* color = this->Environment->GetConstantColor();
    p->SetUniform3f("uEnvColor", color);
    p->SetUniform2i("uEnvSize", this->EnvSize);
    p->SetUniformf("uSigma", this->Sigma);
    p->SetUniformi("uSigmaSize", this->SigmaSize);
    p->SetUniformf("uSigmaMin", this->SigmaMin);
    p->SetUniformf("uSigmaScale", this->SigmaScale);
    p->SetUniformi("uIteration", this->Iteration);
    p->SetUniformi("uEstimator", this->Snap.Estimator);
    p->SetUniformf("uLobeThreshold", this->Snap.LobeThreshold);
    p->SetUniform3fv("uKd", 4, this->Surfaces.Kd);
    p->SetUniform3fv("uKs", 4, this->Surfaces.Ks);
    p->SetUniform3fv("uKt", 4, this->Surfaces.Kt);
    p->SetUniform1fv("uExponent", 4, this->Surfaces.S);
    p->SetUniform1fv("uTransmissionExponent", 4, this->Surfaces.Q);
    p->SetUniform1fv("uExponentGradientScale", 4, this->Surfaces.GradientScale);
    p->SetUniform1fv("uIor", 4, this->Surfaces.Ior);
    p->SetUniform1fv("uF0", 4, this->Surfaces.F0);
    p->SetUniform1fv("uOpacity", 4, this->Surfaces.Opacity);
  }

  // Binds textures to named samplers for one draw; unbinds them on destruction.
  struct Bindings
  {
    std::vector<vtkTextureObject*> Bound;
    void Add(vtkShaderProgram* p, const char* name, vtkTextureObject* texture)
    {
      if (texture)
      {
        texture->Activate();
        p->SetUniformi(name, texture->GetTextureUnit());
        this->Bound.push_back(texture);
      }
    }
    ~Bindings()
    {
      for (vtkTextureObject* t : this->Bound)
      {
        t->Deactivate();
      }
    }
  };

  void BindVolume(vtkShaderProgram* p, Bindings& b)
  {
    b.Add(p, "uVolume", this->VolumeTexture);
    b.Add(p, "uBrickRange", this->BrickTexture);
    if (this->EnvTexture)
    {
      b.Add(p, "uEnvMap", this->EnvTexture);
    }
    if (this->SigmaTexture)
    {
      b.Add(p, "uSigmaTable", this->SigmaTexture);
    }
    if (this->DirectionTexture)
    {
      b.Add(p, "uDirections", this->DirectionTexture);
    }
  }

  void Draw(Targets& out, const std::string& pass)
  {
    out.Bind();
    vtkOpenGLState* state = this->Window->GetState();
    state->vtkglViewport(0, 0, out.Width, out.Height);
    this->Quads[pass + "|" + this->ShaderKey]->Render();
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
  for (Targets* t : { &I.FirstHit, &I.Beauty[0], &I.Beauty[1], &I.Occlusion[0], &I.Occlusion[1],
         &I.Subsurface[0], &I.Subsurface[1], &I.Composite })
  {
    t->Release(window);
  }
  for (auto* tex : { &I.VolumeTexture, &I.BrickTexture, &I.EnvTexture, &I.SigmaTexture, &I.DirectionTexture })
  {
    if (*tex)
    {
      (*tex)->ReleaseGraphicsResources(window);
      *tex = nullptr;
    }
  }
  I.GridInput = nullptr;
  I.EnvTime = 0;
  I.SceneKey.clear();
  I.Window = nullptr;
}

bool vtkOpenGLMCVolumeMapper::Prepare(vtkRenderer* renderer, vtkVolume* volume, int width, int height)
{
  Internals& I = *this->Impl;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer ? renderer->GetRenderWindow() : nullptr);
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
    vtkErrorMacro("vtkMCVolumeMapper needs an OpenGL 3.2 context.");
    return false;
  }
  vtkMCVolumeRenderSettings* settings = this->Scene ? this->Scene->GetSettings() : nullptr;
  I.Settings = settings;
  std::string why;
  if (!mcv::CheckScene(this->Scene, nullptr, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  vtkMatrix4x4* matrix = volume ? volume->GetMatrix() : nullptr;
  const vtkMTimeType inputTime = std::max(input ? input->GetMTime() : 0, matrix ? matrix->GetMTime() : 0);
  if (input != I.GridInput || inputTime != I.GridTime || !I.VolumeTexture)
  {
    I.GridInput = nullptr;
    if (!I.Grid.Prepare(input, matrix, why))
    {
      vtkErrorMacro("Input volume: " << why);
      return false;
    }
    GLint max3D = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
    if (std::max({ I.Grid.Dims[0], I.Grid.Dims[1], I.Grid.Dims[2] }) > max3D)
    {
      vtkErrorMacro("Input volume: " << I.Grid.Dims[0] << "x" << I.Grid.Dims[1] << "x" << I.Grid.Dims[2]
                                     << " exceeds this GPU's 3D texture size of " << max3D << ".");
      return false;
    }
    if (!I.UploadVolume(why))
    {
      vtkErrorMacro("Input volume: " << why);
      return false;
    }
    I.GridInput = input;
    I.GridTime = inputTime;
  }
  const double* range = I.Grid.Range;
  if (!mcv::MakeSnapshot(this->Scene, range, I.Grid.MinSpacing, this->FirstHitDescription(), false, I.Snap, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  I.SetSurfaces();
  this->Statistics->SetPlanDescription(I.Snap.Plan.Text());
  this->Statistics->SetPlanJSON(I.Snap.Plan.JSON());

  // Environment.
  vtkMCVolumeEnvironment* env = this->Scene->GetEnvironment();
  I.Environment = env;
  I.EnvMode = env->GetMode() == vtkMCVolumeEnvironment::SKY ? 0 : (env->GetMode() == vtkMCVolumeEnvironment::CONSTANT ? 1 : 2);
  if (I.EnvMode == 2 && (env->GetMTime() != I.EnvTime || !I.EnvTexture))
  {
    std::vector<float> rgb;
    env->GetEquirectangularTexels(I.EnvSize, rgb);
    I.EnvTexture = vtkSmartPointer<vtkTextureObject>::New();
    I.EnvTexture->SetContext(window);
    if (!I.EnvTexture->Create2DFromRaw(I.EnvSize[0], I.EnvSize[1], 3, VTK_FLOAT, rgb.data()))
    {
      vtkErrorMacro("Environment: the texture could not be created.");
      I.EnvTexture = nullptr;
      return false;
    }
    I.EnvTime = env->GetMTime();
  }
  else if (I.EnvMode != 2)
  {
    I.EnvTexture = nullptr;
  }
  // Attenuation: a constant, or sigma(s) tabulated over the data range.
  I.AttenuationTF = settings->GetAttenuationMode() == vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION;
  I.Sigma = static_cast<float>(settings->Extinction(0.0));
  if (I.AttenuationTF && (!I.SigmaTexture || settings->GetMTime() != I.SigmaTime ||
                           I.Grid.Range[0] != I.SigmaRange[0] || I.Grid.Range[1] != I.SigmaRange[1]))
  {
    // Uploaded when the transfer function or the data range changes, not every frame.
    std::vector<float> table(4096);
    for (size_t i = 0; i < table.size(); ++i)
    {
      table[i] = static_cast<float>(settings->Extinction(range[0] + (range[1] - range[0]) * i / (table.size() - 1.0)));
    }
    I.SigmaTexture = vtkSmartPointer<vtkTextureObject>::New();
    I.SigmaTexture->SetContext(window);
    I.SigmaTexture->Create2DFromRaw(static_cast<unsigned int>(table.size()), 1, 1, VTK_FLOAT, table.data());
    I.SigmaSize = static_cast<int>(table.size());
    I.SigmaMin = static_cast<float>(range[0]);
    I.SigmaScale = range[1] > range[0] ? static_cast<float>((table.size() - 1) / (range[1] - range[0])) : 0.0f;
    I.SigmaTime = settings->GetMTime();
    I.SigmaRange[0] = range[0];
    I.SigmaRange[1] = range[1];
  }
  else if (!I.AttenuationTF)
  {
    I.SigmaTexture = nullptr;
  }

  // The paper's random-direction table, uploaded once and kept while it is chosen.
  const bool directionTable = settings->GetRandomDirections() == vtkMCVolumeRenderSettings::DIRECTIONS_TABLE;
  if (directionTable && !I.DirectionTexture)
  {
    const std::vector<glm::vec3>& table = mcv::DirectionTable();
    const unsigned edge = MCV_DIRECTION_TABLE_EDGE;
    I.DirectionTexture = vtkSmartPointer<vtkTextureObject>::New();
    I.DirectionTexture->SetContext(window);
    if (!I.DirectionTexture->Create3DFromRaw(edge, edge, edge, 3, VTK_FLOAT, const_cast<glm::vec3*>(table.data())))
    {
      vtkErrorMacro("Random directions: the 3D texture could not be created.");
      I.DirectionTexture = nullptr;
      return false;
    }
  }
  else if (!directionTable)
  {
    I.DirectionTexture = nullptr;
  }

  // Camera, as the reference builds its rays.
  vtkCamera* camera = renderer->GetActiveCamera();
  mcv::CameraFrame frame;
  if (!mcv::MakeCameraFrame(camera, frame, why))
  {
    vtkErrorMacro(<< why);
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    I.Eye[a] = static_cast<float>(frame.Eye[a]);
    I.Forward[a] = static_cast<float>(frame.Forward[a]);
    I.Right[a] = static_cast<float>(frame.Right[a]);
    I.Up[a] = static_cast<float>(frame.Up[a]);
  }
  I.Parallel = frame.Parallel;
  I.HalfHeight = static_cast<float>(frame.HalfHeight);
  I.Aspect = static_cast<float>(width) / height;

  // March: step, bisections, the offset of secondary rays beyond the bisection's resolution.
  const double minSpacing = I.Grid.MinSpacing;
  I.Step = static_cast<float>(settings->GetStepFactor() * minSpacing);
  const double diagonal = glm::length(I.Grid.Linear * glm::dvec3(I.Grid.Dims[0] - 1, I.Grid.Dims[1] - 1, I.Grid.Dims[2] - 1));
  I.MaxSteps = static_cast<int>(std::ceil(diagonal / std::min(I.Step, static_cast<float>(
    settings->GetAmbientOcclusionStepSize() * minSpacing)))) + 4;
  // Secondary rays start beyond the bisection's resolution as well as the exact offset.
  I.RayOffset = static_cast<float>(std::max(I.Snap.RayOffset, 4.0 * I.Step / std::pow(2.0, settings->GetBisectionSteps())));

  // Shader key: booleans and small enums only; continuous values are uniforms.
  mcv::ShaderKey key;
  key.Surfaces = I.Snap.SurfaceCount;
  key.Environment = I.EnvMode;
  key.AttenuationTF = I.AttenuationTF;
  key.FastSSS = I.Snap.FastSubsurface;
  key.RunDiffuse = I.Runs(mcv::Step::BeautyDiffuse);
  key.RunSpecular = I.Runs(mcv::Step::BeautySpecular);
  key.RunAO = I.Runs(mcv::Step::AmbientOcclusion);
  key.RunSSS = I.Runs(mcv::Step::Subsurface);
  key.Texel = I.Texel;
  key.SkipEmpty = this->EmptySpaceSkipping;
  key.DirectionTexture = directionTable;
  I.ShaderKey = key.Defines();

  // Targets; those of passes the plan leaves out are not allocated (or released).
  I.Width = width;
  I.Height = height;
  bool ok = I.FirstHit.Make(window, width, height, 3) && I.Composite.Make(window, width, height, 2);
  auto need = [&](Targets& t, bool run, int count) {
    if (!run)
    {
      t.Release(window);
      return true;
    }
    return t.Make(window, width, height, count);
  };
  for (int b = 0; b < 2; ++b)
  {
    ok = need(I.Beauty[b], I.RunsBeauty(), 4) && ok;
    ok = need(I.Occlusion[b], I.Runs(mcv::Step::AmbientOcclusion), 4) && ok;
    ok = need(I.Subsurface[b], I.Runs(mcv::Step::Subsurface), 2) && ok;
  }
  if (!ok)
  {
    vtkErrorMacro("Could not create the float framebuffers of " << width << "x" << height << " pixels.");
    return false;
  }

  // Everything that restarts the accumulation.
  // The camera by value, to 7 digits: VTK moves its clipping range every frame, and restores a
  // view angle it changed (vtkWindowToImageFilter) only to the last bits; neither restarts.
  std::ostringstream scene;
  scene.precision(7);
  const double* pos = camera->GetPosition();
  const double* focal = camera->GetFocalPoint();
  const double* up = camera->GetViewUp();
  scene << this->GetMTime() << "|" << inputTime << "|" << pos[0] << "," << pos[1] << "," << pos[2]
        << "|" << focal[0] << "," << focal[1] << "," << focal[2] << "|" << up[0] << "," << up[1]
        << "," << up[2] << "|" << camera->GetViewAngle() << "|" << camera->GetParallelScale() << "|"
        << I.Parallel << "|" << width << "x" << height << "|" << (volume ? volume->GetMTime() : 0);

  if (scene.str() != I.SceneKey)
  {
    I.SceneKey = scene.str();
    this->Statistics->SetIterations(0);
  }
  return true;
}

void vtkOpenGLMCVolumeMapper::RenderFirstHit()
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("first-hit", mcvglsl::mcvFirstHitFS);
  if (!p)
  {
    return;
  }
  I.SetCommon(p);
  Internals::Bindings b;
  I.BindVolume(p, b);
  I.Draw(I.FirstHit, "first-hit");
}

void vtkOpenGLMCVolumeMapper::RenderBeauty()
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("beauty", mcvglsl::mcvBeautyFS);
  if (!p)
  {
    return;
  }
  I.SetCommon(p);
  p->SetUniformi("uDiffuseSamples", I.Snap.DiffuseSamples);
  p->SetUniformi("uSpecularSamples", I.Snap.SpecularSamples);
  Internals::Bindings b;
  I.BindVolume(p, b);
  Targets& prev = I.Beauty[I.Current];
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
  b.Add(p, "uHitNormal", I.FirstHit.Texture(1));
  b.Add(p, "uPrevDiffuseMean", prev.Texture(0));
  b.Add(p, "uPrevDiffuseM2", prev.Texture(1));
  b.Add(p, "uPrevSpecularMean", prev.Texture(2));
  b.Add(p, "uPrevSpecularM2", prev.Texture(3));
  I.Draw(I.Beauty[1 - I.Current], "beauty");
}

void vtkOpenGLMCVolumeMapper::RenderAmbientOcclusion()
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("ao", mcvglsl::mcvAmbientOcclusionFS);
  if (!p)
  {
    return;
  }
  I.SetCommon(p);
  p->SetUniformi("uRays", I.Snap.AORays);
  p->SetUniformf("uAOStep", static_cast<float>(I.Snap.AOStep));
  p->SetUniformf("uAORadius", static_cast<float>(I.Snap.AORadius));
  Internals::Bindings b;
  I.BindVolume(p, b);
  Targets& prev = I.Occlusion[I.Current];
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
  b.Add(p, "uHitNormal", I.FirstHit.Texture(1));
  b.Add(p, "uPrevAOMean", prev.Texture(0));
  b.Add(p, "uPrevAOM2", prev.Texture(1));
  b.Add(p, "uPrevBentMean", prev.Texture(2));
  b.Add(p, "uPrevBentM2", prev.Texture(3));
  I.Draw(I.Occlusion[1 - I.Current], "ao");
}

void vtkOpenGLMCVolumeMapper::RenderSubsurface()
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("sss", mcvglsl::mcvSubsurfaceFS);
  if (!p)
  {
    return;
  }
  I.SetCommon(p);
  p->SetUniformi("uPrimary", I.Snap.SubsurfacePrimary);
  p->SetUniformi("uSecondary", I.Snap.SubsurfaceSecondary);
  Internals::Bindings b;
  I.BindVolume(p, b);
  Targets& prev = I.Subsurface[I.Current];
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
  b.Add(p, "uHitNormal", I.FirstHit.Texture(1));
  b.Add(p, "uPrevMean", prev.Texture(0));
  b.Add(p, "uPrevM2", prev.Texture(1));
  I.Draw(I.Subsurface[1 - I.Current], "sss");
}

void vtkOpenGLMCVolumeMapper::RenderComposite()
{
  Internals& I = *this->Impl;
  vtkShaderProgram* p = I.Program("composite", mcvglsl::mcvCompositeFS);
  if (!p)
  {
    return;
  }
  I.SetCommon(p);
  p->SetUniformi("uShowBackground", I.Snap.ShowBackground ? 1 : 0);
  p->SetUniformi("uOpacityWeight", I.Snap.OpacityWeight ? 1 : 0);
  Internals::Bindings b;
  I.BindVolume(p, b);
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
  b.Add(p, "uHitNormal", I.FirstHit.Texture(1));
  if (I.RunsBeauty())
  {
    b.Add(p, "uDiffuseMean", I.Beauty[I.Current].Texture(0));
    b.Add(p, "uDiffuseM2", I.Beauty[I.Current].Texture(1));
    b.Add(p, "uSpecularMean", I.Beauty[I.Current].Texture(2));
    b.Add(p, "uSpecularM2", I.Beauty[I.Current].Texture(3));
  }
  if (I.Runs(mcv::Step::AmbientOcclusion))
  {
    b.Add(p, "uAOMean", I.Occlusion[I.Current].Texture(0));
    b.Add(p, "uAOM2", I.Occlusion[I.Current].Texture(1));
  }
  if (I.Runs(mcv::Step::Subsurface))
  {
    b.Add(p, "uSSSMean", I.Subsurface[I.Current].Texture(0));
    b.Add(p, "uSSSM2", I.Subsurface[I.Current].Texture(1));
  }
  I.Draw(I.Composite, "composite");
}

namespace
{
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

// The first hit again, and empty accumulators.
void vtkOpenGLMCVolumeMapper::RestartAccumulation()
{
  Internals& I = *this->Impl;
  this->Statistics->SetIterations(0);
  I.Timed("first-hit", [&] { this->RenderFirstHit(); });
  I.Current = 0;
  for (Targets* t : { &I.Beauty[0], &I.Occlusion[0], &I.Subsurface[0] })
  {
    if (t->Fbo)
    {
      t->Clear(I.Window->GetState());
    }
  }
}

// One progressive iteration of every Monte-Carlo pass of the plan.
void vtkOpenGLMCVolumeMapper::RenderIteration()
{
  Internals& I = *this->Impl;
  I.Iteration = this->Statistics->GetIterations();
  if (I.RunsBeauty())
  {
    I.Timed("beauty", [&] { this->RenderBeauty(); });
  }
  if (I.Runs(mcv::Step::AmbientOcclusion))
  {
    I.Timed("ao", [&] { this->RenderAmbientOcclusion(); });
  }
  if (I.Runs(mcv::Step::Subsurface))
  {
    I.Timed("sss", [&] { this->RenderSubsurface(); });
  }
  I.Current = 1 - I.Current;
  this->Statistics->SetIterations(I.Iteration + 1);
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
  if (!this->Prepare(renderer, volume, size[0], size[1]))
  {
    return false;
  }
  Internals& I = *this->Impl;
  {
    PassState state(I.Window->GetState());
    // Offline, each pass is timed to its end (glFinish), which costs little next to the readback.
    I.PassTimes = this->Statistics;
    this->RestartAccumulation();
    auto estimate = [&] {
      // The estimate the user gets afterwards, from the layers read back.
      this->RenderComposite();
      this->ReadLayers();
      return mcv::EstimatedRMSError(this->Layers, mcv::Name(mcv::Layer::Composite));
    };
    auto elapsed = [&] {
      glFinish();
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    std::string reason;
    mcv::RunProgressive(I.Settings, iterations, I.Snap.Plan.Runs.AnyMonteCarlo(),
      [&](int) { this->RenderIteration(); }, estimate, elapsed, reason);
    this->Statistics->SetStopReason(reason);
    I.Timed("composite", [&] { this->RenderComposite(); });
    I.PassTimes = nullptr;
    this->ReadLayers();
  }
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
  {
    vtkErrorMacro("OpenGL error " << error << " while rendering the layers.");
    return false;
  }
  this->Statistics->MeasureLayers(this->Layers);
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
void PutMoments(const mcv::LayerImage& out, mcv::Layer layer, Targets& t, int meanIndex,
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
    PutMoments(out, mcv::Layer::BeautyDiffuse, I.Beauty[I.Current], 0, hits);
  }
  if (I.Runs(mcv::Step::BeautySpecular))
  {
    PutMoments(out, mcv::Layer::BeautySpecular, I.Beauty[I.Current], 2, hits);
  }
  if (I.Runs(mcv::Step::AmbientOcclusion))
  {
    PutMoments(out, mcv::Layer::AmbientOcclusion, I.Occlusion[I.Current], 0, hits);
    this->ReadBentNormal(out, hits);
  }
  if (I.Runs(mcv::Step::Subsurface))
  {
    PutMoments(out, mcv::Layer::Subsurface, I.Subsurface[I.Current], 0, hits);
  }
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

// Position and surface, the turned normal and signed |g|, depth; and the albedo of the surface hit.
void vtkOpenGLMCVolumeMapper::ReadFirstHitLayers(const mcv::LayerImage& out, const std::vector<float>& hits)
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
    out[mcv::Layer::HitPosition]->SetTypedTuple(i, &hits[4 * i]);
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
void vtkOpenGLMCVolumeMapper::ReadBentNormal(const mcv::LayerImage& out, const std::vector<float>& hits)
{
  Internals& I = *this->Impl;
  const std::vector<float> mean = I.Occlusion[I.Current].Read(2), m2 = I.Occlusion[I.Current].Read(3);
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
      out.VarianceOf(mcv::Layer::BentNormal)->SetComponent(i, c,
        len > 0.0f ? VarianceOfMean(m2[4 * i + c], mean[4 * i + 3]) / (len * len) : 0.0f);
    }
  }
}

void vtkOpenGLMCVolumeMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  int* size = renderer->GetSize();
  int* origin = renderer->GetOrigin();
  if (!size || size[0] < 1 || size[1] < 1 || !this->Prepare(renderer, volume, size[0], size[1]))
  {
    return;
  }
  Internals& I = *this->Impl;
  {
    PassState state(I.Window->GetState());
    if (this->Statistics->GetIterations() == 0)
    {
      this->RestartAccumulation();
    }
    this->RenderIteration();
    this->RenderComposite();
  }
  // Show the running composite in the viewport, over whatever the renderer drew before.
  vtkShaderProgram* p = I.Program("display", mcvglsl::mcvDisplayFS);
  if (!p)
  {
    return;
  }
  vtkOpenGLState* state = I.Window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depth(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  Internals::Bindings b;
  vtkTextureObject* layer = I.Composite.Texture(0);
  vtkTextureObject* second = nullptr;
  const int shown = this->DisplayLayer;
  if (shown == DISPLAY_BEAUTY && I.Beauty[I.Current].Fbo)
  {
    layer = I.Beauty[I.Current].Texture(0);
    second = I.Beauty[I.Current].Texture(2);
  }
  else if (shown == DISPLAY_AMBIENT_OCCLUSION && I.Occlusion[I.Current].Fbo)
  {
    layer = I.Occlusion[I.Current].Texture(0);
  }
  else if (shown == DISPLAY_SUBSURFACE && I.Subsurface[I.Current].Fbo)
  {
    layer = I.Subsurface[I.Current].Texture(0);
  }
  else if (shown == DISPLAY_NORMAL)
  {
    layer = I.FirstHit.Texture(1);
  }
  const bool composite = layer == I.Composite.Texture(0);
  b.Add(p, "uLayer", layer);
  b.Add(p, "uSecondLayer", second ? second : layer);
  b.Add(p, "uHitPosition", I.FirstHit.Texture(0));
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
