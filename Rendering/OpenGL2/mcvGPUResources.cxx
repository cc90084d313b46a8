#include "mcvGPUResources.h"

#include "mcvDirectionTable.h"
#include "mcvEnvironmentDistribution.h"
#include "mcvSceneSnapshot.h"
#include "mcvShading.h"

#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cstdint>

namespace mcv
{
namespace
{
void ReleaseTexture(vtkSmartPointer<vtkTextureObject>& texture, vtkWindow* window)
{
  if (texture)
  {
    texture->ReleaseGraphicsResources(window);
    texture = nullptr;
  }
}

vtkSmartPointer<vtkTextureObject> NewTexture(vtkOpenGLRenderWindow* window)
{
  auto texture = vtkSmartPointer<vtkTextureObject>::New();
  texture->SetContext(window);
  return texture;
}
} // namespace

bool Targets::Make(vtkOpenGLRenderWindow* window, int width, int height, int count)
{
  if (this->Fbo && this->W == width && this->H == height && this->Count == count)
  {
    return true;
  }
  this->Release(window);
  this->Fbo = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
  this->Fbo->SetContext(window);
  window->GetState()->PushFramebufferBindings();
  const bool ok =
    this->Fbo->PopulateFramebuffer(width, height, true, count, VTK_FLOAT, false, 0, 0);
  window->GetState()->PopFramebufferBindings();
  this->Count = ok ? count : 0;
  this->W = width;
  this->H = height;
  return ok;
}

void Targets::Release(vtkWindow* window)
{
  if (this->Fbo)
  {
    this->Fbo->ReleaseGraphicsResources(window);
    this->Fbo = nullptr;
  }
  this->Count = 0;
}

vtkTextureObject* Targets::Texture(int i)
{
  return this->Fbo ? this->Fbo->GetColorAttachmentAsTextureObject(i) : nullptr;
}

// glDrawBuffers is called directly: VTK 9.1's state cache can skip ActivateDrawBuffers' call when
// another framebuffer had the same count, leaving only attachment 0 written.
void Targets::Bind()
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

void Targets::Clear(vtkOpenGLState* state)
{
  this->Bind();
  state->vtkglViewport(0, 0, this->W, this->H);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
}

std::vector<float> Targets::Read(int i)
{
  std::vector<float> pixels(static_cast<size_t>(this->W) * this->H * 4);
  this->Fbo->Bind();
  glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
  glReadPixels(0, 0, this->W, this->H, GL_RGBA, GL_FLOAT, pixels.data());
  return pixels;
}

void TextureBindings::Add(vtkShaderProgram* program, const char* name, vtkTextureObject* texture)
{
  if (texture)
  {
    texture->Activate();
    program->SetUniformi(name, texture->GetTextureUnit());
    this->Bound.push_back(texture);
  }
}

TextureBindings::~TextureBindings()
{
  for (vtkTextureObject* t : this->Bound)
  {
    t->Deactivate();
  }
}

bool VolumeResource::Update(
  vtkOpenGLRenderWindow* window, vtkImageData* input, vtkMatrix4x4* matrix, std::string& why)
{
  const vtkMTimeType time =
    std::max(input ? input->GetMTime() : 0, matrix ? matrix->GetMTime() : 0);
  if (input == this->Input && time == this->InputTime && this->Volume)
  {
    return true;
  }
  this->Input = nullptr;
  if (!this->GridData.Prepare(input, matrix, why))
  {
    return false;
  }
  GLint max3D = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
  const int* dims = this->GridData.Dims;
  if (std::max({ dims[0], dims[1], dims[2] }) > max3D)
  {
    why = std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
      " exceeds this GPU's 3D texture size of " + std::to_string(max3D) + ".";
    return false;
  }
  if (!this->Upload(window, why))
  {
    return false;
  }
  this->Input = input;
  this->InputTime = time;
  return true;
}

bool VolumeResource::Upload(vtkOpenGLRenderWindow* window, std::string& why)
{
  this->Volume = NewTexture(window);
  const int* dims = this->GridData.Dims;
  const std::vector<float>& values = this->GridData.Values;
  bool ok = false;
  auto integers = [&](auto typed, int vtkType, GLenum internalFormat, GLenum glType)
  {
    std::vector<decltype(typed)> texels(values.size());
    std::transform(values.begin(), values.end(), texels.begin(),
      [](float v) { return static_cast<decltype(typed)>(v); });
    this->Volume->SetInternalFormat(internalFormat);
    this->Volume->SetFormat(GL_RED_INTEGER);
    this->Volume->SetDataType(glType);
    ok = this->Volume->Create3DFromRaw(dims[0], dims[1], dims[2], 1, vtkType, texels.data());
  };
  const int type = this->GridData.ScalarType;
  const bool byte = type == VTK_UNSIGNED_CHAR || type == VTK_SIGNED_CHAR || type == VTK_CHAR;
  const bool isSigned = type == VTK_SIGNED_CHAR || type == VTK_CHAR || type == VTK_SHORT;
  this->Texel_ = (byte || type == VTK_UNSIGNED_SHORT || type == VTK_SHORT)
    ? (isSigned ? ShaderKey::TEXEL_SIGNED : ShaderKey::TEXEL_UNSIGNED)
    : ShaderKey::TEXEL_FLOAT;
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
      integers(std::uint8_t(), VTK_UNSIGNED_CHAR, GL_R8UI, GL_UNSIGNED_BYTE);
      break;
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      integers(std::int8_t(), VTK_SIGNED_CHAR, GL_R8I, GL_BYTE);
      break;
    case VTK_UNSIGNED_SHORT:
      integers(std::uint16_t(), VTK_UNSIGNED_SHORT, GL_R16UI, GL_UNSIGNED_SHORT);
      break;
    case VTK_SHORT:
      integers(std::int16_t(), VTK_SHORT, GL_R16I, GL_SHORT);
      break;
    default:
      ok = this->Volume->Create3DFromRaw(
        dims[0], dims[1], dims[2], 1, VTK_FLOAT, const_cast<float*>(values.data()));
  }
  int bricks[3];
  std::vector<float> ranges;
  this->GridData.BrickRanges(kBrickCells, bricks, ranges);
  this->Bricks = NewTexture(window);
  ok = ok &&
    this->Bricks->Create3DFromRaw(bricks[0], bricks[1], bricks[2], 2, VTK_FLOAT, ranges.data());
  if (!ok)
  {
    why = "the 3D textures could not be created (out of GPU memory?)";
    this->Volume = nullptr;
    this->Bricks = nullptr;
  }
  return ok;
}

void VolumeResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Volume, window);
  ReleaseTexture(this->Bricks, window);
  this->Input = nullptr;
}

void VolumeResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uVolume", this->Volume);
  bindings.Add(program, "uBrickRange", this->Bricks);
}

bool EnvironmentResource::Update(
  vtkOpenGLRenderWindow* window, vtkMCVolumeEnvironment* environment, std::string& why)
{
  const int mode = environment->GetMode();
  this->Mode_ =
    mode == vtkMCVolumeEnvironment::SKY ? 0 : (mode == vtkMCVolumeEnvironment::CONSTANT ? 1 : 2);
  if (this->Mode_ != 2)
  {
    ReleaseTexture(this->Map, window);
    return true;
  }
  if (this->Map && environment->GetMTime() == this->Time)
  {
    return true;
  }
  std::vector<float> rgb;
  environment->GetEquirectangularTexels(this->Size_, rgb);
  this->Map = NewTexture(window);
  if (!this->Map->Create2DFromRaw(this->Size_[0], this->Size_[1], 3, VTK_FLOAT, rgb.data()))
  {
    why = "the texture could not be created.";
    this->Map = nullptr;
    return false;
  }
  this->Time = environment->GetMTime();
  return true;
}

void EnvironmentResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Map, window);
  this->Time = 0;
}

void EnvironmentResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uEnvMap", this->Map);
}

bool EnvironmentSamplingResource::Update(vtkOpenGLRenderWindow* window,
  vtkMCVolumeEnvironment* environment, bool wanted, bool compensated, std::string& why)
{
  if (!wanted)
  {
    this->Release(window);
    return true;
  }
  if (this->Table && environment == this->Source && environment->GetMTime() == this->Time &&
    compensated == this->Compensated)
  {
    return true;
  }
  EnvironmentDistribution distribution;
  if (!distribution.Build(environment, compensated, why))
  {
    return false;
  }
  const std::vector<float> texels = distribution.Texels();
  this->Table = NewTexture(window);
  if (!this->Table->Create2DFromRaw(static_cast<unsigned int>(distribution.TableWidth()),
        static_cast<unsigned int>(distribution.Height() + 1), 2, VTK_FLOAT,
        const_cast<float*>(texels.data())))
  {
    why = "the environment's sampling table could not be created.";
    this->Table = nullptr;
    return false;
  }
  this->Size[0] = distribution.Width();
  this->Size[1] = distribution.Height();
  this->Source = environment;
  this->Time = environment->GetMTime();
  this->Compensated = compensated;
  return true;
}

void EnvironmentSamplingResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Table, window);
  this->Source = nullptr;
}

void EnvironmentSamplingResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uEnvSampling", this->Table);
}

void EnvironmentSamplingResource::SetUniforms(vtkShaderProgram* program) const
{
  program->SetUniform2i("uEnvSamplingSize", this->Size);
}

bool ExtinctionResource::Update(vtkOpenGLRenderWindow* window, vtkMCVolumeRenderSettings* settings,
  const double range[2], std::string& why)
{
  this->Sigma = static_cast<float>(settings->Extinction(0.0));
  if (settings->GetAttenuationMode() != vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION)
  {
    ReleaseTexture(this->Table, window);
    return true;
  }
  if (this->Table && settings->GetMTime() == this->Time && range[0] == this->Range[0] &&
    range[1] == this->Range[1])
  {
    return true;
  }
  const mcv::ExtinctionTable sigma = mcv::TabulateExtinction(settings, range);
  std::vector<float> table(sigma.Sigma.begin(), sigma.Sigma.end());
  this->Table = NewTexture(window);
  if (!this->Table->Create2DFromRaw(
        static_cast<unsigned int>(table.size()), 1, 1, VTK_FLOAT, table.data()))
  {
    why = "the extinction table could not be created.";
    this->Table = nullptr;
    return false;
  }
  this->Size = static_cast<int>(table.size());
  this->Minimum = static_cast<float>(sigma.Minimum);
  this->Scale = static_cast<float>(sigma.Scale);
  this->Time = settings->GetMTime();
  this->Range[0] = range[0];
  this->Range[1] = range[1];
  return true;
}

void ExtinctionResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Table, window);
}

void ExtinctionResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uSigmaTable", this->Table);
}

void ExtinctionResource::SetUniforms(vtkShaderProgram* program) const
{
  program->SetUniformf("uSigma", this->Sigma);
  program->SetUniformi("uSigmaSize", this->Size);
  program->SetUniformf("uSigmaMin", this->Minimum);
  program->SetUniformf("uSigmaScale", this->Scale);
}

bool DirectionResource::Update(vtkOpenGLRenderWindow* window, bool wanted, std::string& why)
{
  if (!wanted)
  {
    ReleaseTexture(this->Table, window);
    return true;
  }
  if (this->Table)
  {
    return true;
  }
  const std::vector<glm::vec3>& table = DirectionTable();
  const unsigned edge = MCV_DIRECTION_TABLE_EDGE;
  this->Table = NewTexture(window);
  if (!this->Table->Create3DFromRaw(
        edge, edge, edge, 3, VTK_FLOAT, const_cast<glm::vec3*>(table.data())))
  {
    why = "the 3D texture could not be created.";
    this->Table = nullptr;
    return false;
  }
  return true;
}

void DirectionResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Table, window);
}

void DirectionResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uDirections", this->Table);
}
} // namespace mcv
