#include "mcvGPUResources.h"

#include "mcvDirectionTable.h"
#include "mcvEmptySpace.h"
#include "mcvEnvironmentDistribution.h"
#include "mcvResourceLimits.h"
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
#include <limits>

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

std::int64_t QueryGPUMemory()
{
  GLint kilobytes[4] = { 0, 0, 0, 0 };
  if (GLEW_NVX_gpu_memory_info)
  {
    glGetIntegerv(GL_GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX, kilobytes);
  }
  else if (GLEW_ATI_meminfo)
  {
    glGetIntegerv(GL_TEXTURE_FREE_MEMORY_ATI, kilobytes);
  }
  return std::int64_t(1024) * kilobytes[0];
}

namespace
{
// The skipping map's bricks along one axis (mcvEmptySpace.h).
int SkipBricks(int dims)
{
  return (dims - 1 + kSkipBrickCells - 1) / kSkipBrickCells;
}
} // namespace

GPUMemoryPlan PlanGPUMemory(
  vtkImageData* input, int surfaces, bool tabulatedSigma, int width, int height)
{
  GPUMemoryPlan plan;
  int dims[3] = { 0, 0, 0 };
  if (input)
  {
    input->GetDimensions(dims);
    const int type = input->GetScalarType();
    const double texel = (type == VTK_UNSIGNED_CHAR || type == VTK_SIGNED_CHAR || type == VTK_CHAR)
      ? 1.0
      : ((type == VTK_UNSIGNED_SHORT || type == VTK_SHORT) ? 2.0 : 4.0);
    plan.Volume = texel * dims[0] * dims[1] * static_cast<double>(dims[2]);
    const double bricks = static_cast<double>(SkipBricks(dims[0])) * SkipBricks(dims[1]) *
      static_cast<double>(SkipBricks(dims[2]));
    // RGBA16F lookups, one slab per inside state (twice with a sigma table), and the apron's
    // RGBA32F bounds.
    const int slabs = (surfaces + 1) * (tabulatedSigma ? 2 : 1);
    plan.Skipping = bricks * (8.0 * slabs + 16.0);
  }
  // First hit 3 and composite 2 attachments, beauty and AO 2 x 4, SSS 2 x 2 for each of up to
  // one layer per surface, the eye path 2: RGBA32F each.
  plan.Targets =
    16.0 * width * static_cast<double>(height) * (3 + 2 + 8 + 8 + 4 * std::max(surfaces, 1) + 2);
  return plan;
}

bool CheckGPUMemory(const GPUMemoryPlan& plan, std::int64_t memoryLimit, std::string& why)
{
  // Checked every frame: the message is made only for a refusal.
  const std::int64_t offered = QueryGPUMemory();
  const double allowed = static_cast<double>(
    offered > 0 ? offered : (memoryLimit > 0 ? memoryLimit : DefaultMemoryLimit()));
  if (plan.Total() <= allowed)
  {
    return true;
  }
  const std::string what = "the GPU render (volume " + FormatBytes(plan.Volume) +
    ", empty-space map " + FormatBytes(plan.Skipping) + ", render targets " +
    FormatBytes(plan.Targets) + ")";
  if (offered > 0)
  {
    why = what + " would need " + FormatBytes(plan.Total()) + ", more than the " +
      FormatBytes(allowed) +
      " of texture memory this GPU offers (use a smaller image, or crop or downsample the volume)";
    return false;
  }
  return WithinMemoryLimit(plan.Total(), memoryLimit, what,
    "this driver keeps textures in system memory; raise the limit with "
    "vtkMCVolumeRenderSettings::SetMemoryLimit, or --memory-limit on the command line",
    why);
}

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
  // Through the state cache, so VTK's own reads stay right (ParaView checks the cache); and
  // directly, since as with the draw buffers the cache can skip a change another framebuffer made.
  this->Fbo->ActivateReadBuffer(i);
  glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
  glReadPixels(0, 0, this->W, this->H, GL_RGBA, GL_FLOAT, pixels.data());
  return pixels;
}

void Targets::Write(int i, const std::vector<float>& pixels)
{
  vtkTextureObject* texture = this->Texture(i);
  texture->Bind();
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, this->W, this->H, GL_RGBA, GL_FLOAT, pixels.data());
  texture->Deactivate();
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
  const vtkMTimeType time = input ? input->GetMTime() : 0;
  std::array<double, 16> elements{};
  if (matrix)
  {
    std::copy(matrix->GetData(), matrix->GetData() + 16, elements.begin());
  }
  if (input == this->Input && time == this->InputTime && elements == this->Matrix && this->Volume)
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
  this->Matrix = elements;
  this->Version.Modified();
  return true;
}

// 8/16-bit scalars are stored as unsigned normalised codes c = v - offset (signed types shifted
// by their minimum, so -32768 keeps its own code: SNORM would merge it with -32767), which serve
// both reads: texelFetch returns c / (2^b - 1) and round() gives c back exactly, and the texture
// unit's trilinear filter interpolates the codes (the filtered march). Float data is R32F.
bool VolumeResource::Upload(vtkOpenGLRenderWindow* window, std::string& why)
{
  this->Volume = NewTexture(window);
  const int* dims = this->GridData.Dims;
  const std::vector<float>& values = this->GridData.Values;
  bool ok = false;
  auto codes = [&](auto typed, int vtkType, GLenum internalFormat, GLenum glType, float offset)
  {
    using Code = decltype(typed);
    std::vector<Code> texels(values.size());
    std::transform(values.begin(), values.end(), texels.begin(),
      [offset](float v) { return static_cast<Code>(v - offset); });
    this->Volume->SetInternalFormat(internalFormat);
    this->Volume->SetFormat(GL_RED);
    this->Volume->SetDataType(glType);
    ok = this->Volume->Create3DFromRaw(dims[0], dims[1], dims[2], 1, vtkType, texels.data());
    this->TexelScale = static_cast<float>(std::numeric_limits<Code>::max());
    this->TexelOffset = offset;
  };
  const int type = this->GridData.ScalarType;
  this->Texel_ = ShaderKey::TEXEL_INTEGER;
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
      codes(std::uint8_t(), VTK_UNSIGNED_CHAR, GL_R8, GL_UNSIGNED_BYTE, 0.0f);
      break;
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      codes(std::uint8_t(), VTK_UNSIGNED_CHAR, GL_R8, GL_UNSIGNED_BYTE, -128.0f);
      break;
    case VTK_UNSIGNED_SHORT:
      codes(std::uint16_t(), VTK_UNSIGNED_SHORT, GL_R16, GL_UNSIGNED_SHORT, 0.0f);
      break;
    case VTK_SHORT:
      codes(std::uint16_t(), VTK_UNSIGNED_SHORT, GL_R16, GL_UNSIGNED_SHORT, -32768.0f);
      break;
    default:
      this->Texel_ = ShaderKey::TEXEL_FLOAT;
      this->TexelScale = 1.0f;
      this->TexelOffset = 0.0f;
      ok = this->Volume->Create3DFromRaw(
        dims[0], dims[1], dims[2], 1, VTK_FLOAT, const_cast<float*>(values.data()));
  }
  if (ok)
  {
    this->Volume->SetWrapS(vtkTextureObject::ClampToEdge);
    this->Volume->SetWrapT(vtkTextureObject::ClampToEdge);
    this->Volume->SetWrapR(vtkTextureObject::ClampToEdge);
    this->Volume->SetMinificationFilter(vtkTextureObject::Linear);
    this->Volume->SetMagnificationFilter(vtkTextureObject::Linear);
  }
  if (!ok)
  {
    why = "the 3D texture could not be created (out of GPU memory?)";
    this->Volume = nullptr;
  }
  return ok;
}

double VolumeResource::Bytes() const
{
  if (!this->Volume)
  {
    return 0.0;
  }
  const int* dims = this->GridData.Dims;
  const int type = this->GridData.ScalarType;
  const double texel = this->Texel_ == ShaderKey::TEXEL_FLOAT
    ? 4.0
    : ((type == VTK_UNSIGNED_SHORT || type == VTK_SHORT) ? 2.0 : 1.0);
  return texel * dims[0] * dims[1] * static_cast<double>(dims[2]);
}

void VolumeResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Volume, window);
  this->Input = nullptr;
}

void VolumeResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uVolume", this->Volume);
  program->SetUniformf("uTexelScale", this->TexelScale);
  program->SetUniformf("uTexelOffset", this->TexelOffset);
}

bool SkipResource::Update(vtkOpenGLRenderWindow* window, const VolumeResource& volume,
  const std::vector<float>& isovalues, const ExtinctionResource& extinction, bool apron,
  std::string& why)
{
  const ExtinctionTable* sigma = extinction.Tabulated() ? &extinction.Table() : nullptr;
  const vtkMTimeType sigmaTime = sigma ? extinction.Time() : 0;
  const bool sameVolume = this->Lookup && volume.Time() == this->VolumeTime;
  if (sameVolume && isovalues == this->Isovalues && sigmaTime == this->SigmaTime &&
    apron == (this->Apron != nullptr))
  {
    return true;
  }
  // Bricks of kSkipBrickCells cells, larger where the slabs stacked along z would pass the 3D
  // texture size (a tall volume with many surfaces).
  GLint max3D = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
  const int* dims = volume.Grid().Dims;
  // One slab per inside state, twice with a tabulated sigma.
  const int slabs = (static_cast<int>(isovalues.size()) + 1) * (sigma ? 2 : 1);
  int cells = kSkipBrickCells;
  while ((dims[2] - 1 + cells - 1) / cells * slabs > max3D)
  {
    cells *= 2;
  }
  // The brick ranges and slope bounds depend on the volume alone (and the apron on the setting); a
  // new isovalue rebuilds only the lookup.
  if (!sameVolume || cells != this->Ranges.Cells)
  {
    this->Ranges = MakeBrickGrid(volume.Grid(), cells);
    this->Slopes = BrickSlopes(volume.Grid(), this->Ranges);
    ReleaseTexture(this->Apron, window);
  }
  const int* counts = this->Ranges.Counts;
  if (!apron)
  {
    ReleaseTexture(this->Apron, window);
  }
  else if (!this->Apron)
  {
    // A step of exact crossings may leave its brick by up to a cell.
    const std::vector<float> wide = BrickSlopes(volume.Grid(), this->Ranges, 1);
    this->Apron = NewTexture(window);
    if (!this->Apron->Create3DFromRaw(
          counts[0], counts[1], counts[2], 4, VTK_FLOAT, const_cast<float*>(wide.data())))
    {
      why = "the bricks' slope bounds could not be created (out of GPU memory?)";
      this->Apron = nullptr;
      return false;
    }
  }
  const SkipDistanceMap map = BuildSkipDistanceMap(this->Ranges, isovalues, sigma);
  const SkipLookup lookup = PackSkipLookup(map, this->Slopes);
  ReleaseTexture(this->Lookup, window);
  this->Lookup = NewTexture(window);
  this->Lookup->SetInternalFormat(GL_RGBA16F);
  this->Lookup->SetFormat(GL_RGBA);
  this->Lookup->SetDataType(GL_HALF_FLOAT);
  if (!this->Lookup->Create3DFromRaw(map.Bricks[0], map.Bricks[1], map.Bricks[2] * map.Slabs, 4,
        VTK_UNSIGNED_SHORT, const_cast<std::uint16_t*>(lookup.Texels.data())))
  {
    why = "the empty-space map could not be created (out of GPU memory?)";
    this->Lookup = nullptr;
    return false;
  }
  this->SlopeScale = lookup.SlopeScale;
  std::copy(map.Bricks, map.Bricks + 3, this->Bricks);
  this->Slabs = map.Slabs;
  this->VolumeTime = volume.Time();
  this->Isovalues = isovalues;
  this->SigmaTime = sigmaTime;
  return true;
}

double SkipResource::Bytes() const
{
  const double bricks = double(this->Bricks[0]) * this->Bricks[1] * this->Bricks[2];
  return this->Lookup ? bricks * (8.0 * this->Slabs + (this->Apron ? 16.0 : 0.0)) : 0.0;
}

void SkipResource::Release(vtkWindow* window)
{
  ReleaseTexture(this->Lookup, window);
  ReleaseTexture(this->Apron, window);
}

void SkipResource::Bind(vtkShaderProgram* program, TextureBindings& bindings) const
{
  bindings.Add(program, "uSkipLookup", this->Lookup);
  bindings.Add(program, "uApronSlopes", this->Apron);
  program->SetUniformi("uSkipCells", this->Ranges.Cells);
  program->SetUniformf("uSlopeScale", this->SlopeScale);
  const float bricks[3] = { static_cast<float>(this->Bricks[0]),
    static_cast<float>(this->Bricks[1]), static_cast<float>(this->Bricks[2]) };
  program->SetUniform3f("uSkipBricks", bricks);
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

bool TableTexture::Current(vtkMTimeType time, const double range[2]) const
{
  return this->Texture && time == this->Time && range[0] == this->Range[0] &&
    range[1] == this->Range[1];
}

bool TableTexture::Upload(vtkOpenGLRenderWindow* window, const std::vector<double>& values,
  int components, double minimum, double scale, vtkMTimeType time, const double range[2])
{
  const std::vector<float> table(values.begin(), values.end());
  this->Texture = NewTexture(window);
  if (!this->Texture->Create2DFromRaw(static_cast<unsigned int>(table.size() / components), 1,
        components, VTK_FLOAT, const_cast<float*>(table.data())))
  {
    this->Texture = nullptr;
    return false;
  }
  this->Size = static_cast<int>(table.size() / components);
  this->Components = components;
  this->Minimum = static_cast<float>(minimum);
  this->Scale = static_cast<float>(scale);
  this->Time = time;
  this->Range[0] = range[0];
  this->Range[1] = range[1];
  return true;
}

void TableTexture::Release(vtkWindow* window)
{
  ReleaseTexture(this->Texture, window);
}

void TableTexture::Bind(
  vtkShaderProgram* program, TextureBindings& bindings, const std::string& prefix) const
{
  bindings.Add(program, (prefix + "Table").c_str(), this->Texture);
}

void TableTexture::SetUniforms(vtkShaderProgram* program, const std::string& prefix) const
{
  program->SetUniformi((prefix + "Size").c_str(), this->Size);
  program->SetUniformf((prefix + "Min").c_str(), this->Minimum);
  program->SetUniformf((prefix + "Scale").c_str(), this->Scale);
}

double TableTexture::Bytes() const
{
  return this->Texture ? 4.0 * this->Components * this->Size : 0.0;
}

bool ExtinctionResource::Update(vtkOpenGLRenderWindow* window, vtkMCVolumeRenderSettings* settings,
  const double range[2], std::string& why)
{
  this->Sigma = static_cast<float>(settings->Extinction(0.0));
  if (settings->GetAttenuationMode() != vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION)
  {
    this->Texture.Release(window);
    return true;
  }
  if (this->Texture.Current(settings->GetMTime(), range))
  {
    return true;
  }
  this->Sigma_ = mcv::TabulateExtinction(settings, range);
  if (!this->Texture.Upload(window, this->Sigma_.Sigma, 1, this->Sigma_.Minimum, this->Sigma_.Scale,
        settings->GetMTime(), range))
  {
    why = "the extinction table could not be created.";
    return false;
  }
  return true;
}

void ExtinctionResource::SetUniforms(vtkShaderProgram* program) const
{
  program->SetUniformf("uSigma", this->Sigma);
  this->Texture.SetUniforms(program, "uSigma");
}

bool EmissionResource::Update(vtkOpenGLRenderWindow* window, vtkMCVolumeRenderSettings* settings,
  const double range[2], bool needed, std::string& why)
{
  if (!needed)
  {
    this->Texture.Release(window);
    return true;
  }
  if (this->Texture.Current(settings->GetMTime(), range))
  {
    return true;
  }
  const mcv::EmissionTable emission = mcv::TabulateEmission(settings, range);
  if (!this->Texture.Upload(
        window, emission.Rgb, 3, emission.Minimum, emission.Scale, settings->GetMTime(), range))
  {
    why = "the emission table could not be created.";
    return false;
  }
  return true;
}

bool FetchCounter::Begin(int width, int height)
{
  if (!GLEW_ARB_shader_storage_buffer_object && !GLEW_VERSION_4_3)
  {
    return false;
  }
  this->Count = 4 * static_cast<std::size_t>(width) * height;
  if (!this->Buffer)
  {
    glGenBuffers(1, &this->Buffer);
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffer);
  const std::vector<GLuint> zeros(this->Count, 0u);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(this->Count * sizeof(GLuint)),
    zeros.data(), GL_DYNAMIC_READ);
  // Binding point 0: a storage block without a binding qualifier reads that one.
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, this->Buffer);
  return true;
}

void FetchCounter::End(double totals[4])
{
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<GLuint> counts(this->Count);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffer);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0,
    static_cast<GLsizeiptr>(this->Count * sizeof(GLuint)), counts.data());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
  std::fill_n(totals, 4, 0.0);
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    totals[i % 4] += counts[i];
  }
}

void FetchCounter::Release()
{
  if (this->Buffer)
  {
    glDeleteBuffers(1, &this->Buffer);
    this->Buffer = 0;
  }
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
namespace
{
// The internal format of the depth attachment of the bound read framebuffer `source`.
unsigned int DepthFormat(unsigned int source)
{
  const GLenum depth = source ? GL_DEPTH_ATTACHMENT : GL_DEPTH;
  const GLenum stencilAttachment = source ? GL_STENCIL_ATTACHMENT : GL_STENCIL;
  GLint bits = 0, type = 0, stencil = 0, stencilObject = GL_NONE;
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, depth, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &bits);
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, depth, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type);
  // Sizes of an attachment point holding nothing are an error to ask for.
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, stencilAttachment, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &stencilObject);
  if (stencilObject != GL_NONE)
  {
    glGetFramebufferAttachmentParameteriv(
      GL_READ_FRAMEBUFFER, stencilAttachment, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencil);
  }
  if (type == GL_FLOAT)
  {
    return stencil > 0 ? GL_DEPTH32F_STENCIL8 : GL_DEPTH_COMPONENT32F;
  }
  if (bits <= 16)
  {
    return GL_DEPTH_COMPONENT16;
  }
  if (bits <= 24)
  {
    return stencil > 0 ? GL_DEPTH24_STENCIL8 : GL_DEPTH_COMPONENT24;
  }
  return GL_DEPTH_COMPONENT32;
}
} // namespace

bool SceneDepthReader::Resolve(
  vtkOpenGLState* state, unsigned int source, int x, int y, int width, int height)
{
  const unsigned int format = DepthFormat(source);
  if (!this->Framebuffer)
  {
    glGenFramebuffers(1, &this->Framebuffer);
    glGenRenderbuffers(1, &this->Renderbuffer);
  }
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, this->Framebuffer);
  if (format != this->Format || width != this->W || height != this->H)
  {
    glBindRenderbuffer(GL_RENDERBUFFER, this->Renderbuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    const bool stencil = format == GL_DEPTH24_STENCIL8 || format == GL_DEPTH32F_STENCIL8;
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER,
      stencil ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
      this->Renderbuffer);
    // Depth only: no colour buffer to draw or read (complete below OpenGL 4.1 too).
    state->vtkglDrawBuffer(GL_NONE);
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, this->Framebuffer);
    state->vtkglReadBuffer(GL_NONE);
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, source);
    this->Format = format;
    this->W = width;
    this->H = height;
  }
  if (glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
  {
    return false;
  }
  state->vtkglBlitFramebuffer(
    x, y, x + width, y + height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, this->Framebuffer);
  return true;
}

bool SceneDepthReader::Read(vtkOpenGLState* state, int x, int y, int width, int height,
  std::vector<float>& depth, std::string& why)
{
  while (glGetError() != GL_NO_ERROR)
  {
  }
  unsigned int source = 0, drawBuffer = 0;
  state->GetCurrentDrawFramebufferState(source, drawBuffer);
  state->PushFramebufferBindings();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, source);
  GLint samples = 0;
  glGetIntegerv(GL_SAMPLES, &samples);
  bool ok = true;
  if (samples > 0)
  {
    ok = this->Resolve(state, source, x, y, width, height);
    x = y = 0;
  }
  depth.assign(static_cast<size_t>(width) * height, 1.0f);
  if (ok)
  {
    state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(x, y, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  }
  state->PopFramebufferBindings();
  const GLenum error = glGetError();
  if (!ok || error != GL_NO_ERROR)
  {
    why = "could not read the depth of the props drawn before the volume (OpenGL error " +
      std::to_string(error) + (samples > 0 ? ", resolving a multisampled framebuffer)" : ")");
    depth.assign(static_cast<size_t>(width) * height, 1.0f);
    return false;
  }
  return true;
}

void SceneDepthReader::Release()
{
  if (this->Framebuffer)
  {
    glDeleteFramebuffers(1, &this->Framebuffer);
    glDeleteRenderbuffers(1, &this->Renderbuffer);
  }
  this->Framebuffer = this->Renderbuffer = this->Format = 0;
  this->W = this->H = 0;
}
} // namespace mcv
