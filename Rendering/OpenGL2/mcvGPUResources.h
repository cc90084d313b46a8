// mcvGPUResources.h -- the GPU mapper's resources, each a small helper with one update rule:
// float render targets, the volume and its brick ranges, the environment map, the extinction
// table and the paper's direction table; and the texture bindings of one draw. Internal to
// MCVolume::RenderingOpenGL2 (as vtkVolumeTexture is to VTK's volume mapper).
#ifndef mcvGPUResources_h
#define mcvGPUResources_h

#include "mcvEmptySpace.h"
#include "mcvSceneSnapshot.h"
#include "mcvShaderKey.h"
#include "mcvVolumeGrid.h"

#include "vtkSmartPointer.h"
#include "vtkTimeStamp.h"
#include "vtkType.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;
class vtkMCVolumeEnvironment;
class vtkMCVolumeRenderSettings;
class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

namespace mcv
{
// Texture memory the context offers, in bytes: the dedicated video memory (NVX_gpu_memory_info)
// or the free texture memory (ATI_meminfo) where the driver tells; 0 where it does not (Mesa's
// software rasterisers keep textures in system memory, under the settings' memory limit).
std::int64_t QueryGPUMemory();

// Texture memory a render will take before any of it is allocated (an upper bound: every pass's
// targets), per resource, and the check against what the context offers.
struct GPUMemoryPlan
{
  double Volume = 0, Skipping = 0, Targets = 0;
  double Total() const { return this->Volume + this->Skipping + this->Targets; }
};
GPUMemoryPlan PlanGPUMemory(
  vtkImageData* input, int surfaces, bool tabulatedSigma, int width, int height);
// False, naming each resource's size, where the plan exceeds the context's memory (or, where the
// driver does not tell, the settings' memory limit).
bool CheckGPUMemory(const GPUMemoryPlan& plan, std::int64_t memoryLimit, std::string& why);

// A framebuffer with `count` RGBA32F texture attachments, (re)made when its size or count changes.
class Targets
{
public:
  bool Make(vtkOpenGLRenderWindow* window, int width, int height, int count);
  void Release(vtkWindow* window);
  bool Valid() const { return this->Fbo != nullptr; }
  int Width() const { return this->W; }
  int Height() const { return this->H; }
  vtkTextureObject* Texture(int i);
  // Binds the framebuffer with all its attachments as draw buffers.
  void Bind();
  void Clear(vtkOpenGLState* state);
  // Attachment i as float RGBA, rows bottom to top (VTK's order).
  std::vector<float> Read(int i);
  // Replaces attachment i with float RGBA `pixels` in Read()'s order.
  void Write(int i, const std::vector<float>& pixels);
  double Bytes() const { return 16.0 * this->W * this->H * this->Count; }

private:
  vtkSmartPointer<vtkOpenGLFramebufferObject> Fbo;
  int Count = 0, W = 0, H = 0;
};

// Binds textures to named samplers for one draw; unbinds them on destruction.
class TextureBindings
{
public:
  void Add(vtkShaderProgram* program, const char* name, vtkTextureObject* texture);
  ~TextureBindings();

private:
  std::vector<vtkTextureObject*> Bound;
};

// The volume as a 3D texture of its native precision (8/16-bit integers as normalised codes that
// give the integers back exactly, float otherwise), filtered by the texture unit for the march and
// read texel by texel for exact values. Uploaded again when the input, its modification time or
// the values of the volume's matrix change (not the matrix's modification time, which a host such
// as ParaView bumps on every render).
class VolumeResource
{
public:
  // False with the reason (an invalid volume, one beyond the GPU's 3D texture size, no memory).
  bool Update(
    vtkOpenGLRenderWindow* window, vtkImageData* input, vtkMatrix4x4* matrix, std::string& why);
  void Release(vtkWindow* window);
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const;
  const VolumeGrid& Grid() const { return this->GridData; }
  double Bytes() const;
  int Texel() const { return this->Texel_; }
  // Changes whenever the texture or the grid changes.
  vtkMTimeType Time() const { return this->Version.GetMTime(); }

private:
  bool Upload(vtkOpenGLRenderWindow* window, std::string& why);
  VolumeGrid GridData;
  vtkImageData* Input = nullptr;
  vtkMTimeType InputTime = 0;
  std::array<double, 16> Matrix{};
  vtkTimeStamp Version;
  int Texel_ = ShaderKey::TEXEL_FLOAT;
  float TexelScale = 1.0f, TexelOffset = 0.0f; // scalar = code * scale + offset
  vtkSmartPointer<vtkTextureObject> Volume;
};

// The environment as the shaders read it: the sky, a constant, or an equirectangular float
// texture (cube maps resampled to one), uploaded again when the environment changes.
class EnvironmentResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, vtkMCVolumeEnvironment* environment, std::string& why);
  void Release(vtkWindow* window);
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const;
  int Mode() const { return this->Mode_; } // 0 sky, 1 constant, 2 map (the shader key's)
  double Bytes() const { return this->Map ? 12.0 * this->Size_[0] * this->Size_[1] : 0.0; }
  const int* Size() const { return this->Size_; }

private:
  vtkSmartPointer<vtkTextureObject> Map;
  vtkMTimeType Time = 0;
  int Mode_ = 0;
  int Size_[2] = { 1, 1 };
};

// The environment's importance-sampling tables (mcv::EnvironmentDistribution, the reference's
// numbers) as one RG32F texture, built and uploaded again when the environment or the choice of
// compensation changes; nothing while no pass samples the environment.
class EnvironmentSamplingResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, vtkMCVolumeEnvironment* environment, bool wanted,
    bool compensated, std::string& why);
  void Release(vtkWindow* window);
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const;
  void SetUniforms(vtkShaderProgram* program) const;
  double Bytes() const
  {
    return this->Table ? 8.0 * (this->Size[0] + 1) * (this->Size[1] + 1) : 0.0;
  }

private:
  vtkSmartPointer<vtkTextureObject> Table;
  vtkMCVolumeEnvironment* Source = nullptr;
  vtkMTimeType Time = 0;
  bool Compensated = false;
  int Size[2] = { 1, 1 };
};

// A transfer function tabulated over the data range (mcv::TabulateExtinction, TabulateEmission)
// as a one-row float texture of 1 to 4 values per entry, with the uniforms that take a data value
// to its entry: <prefix>Table (the sampler), <prefix>Size, <prefix>Min, <prefix>Scale.
class TableTexture
{
public:
  // Whether the table of the settings' time `time` over `range` is the one uploaded.
  bool Current(vtkMTimeType time, const double range[2]) const;
  bool Upload(vtkOpenGLRenderWindow* window, const std::vector<double>& values, int components,
    double minimum, double scale, vtkMTimeType time, const double range[2]);
  void Release(vtkWindow* window);
  bool Valid() const { return this->Texture != nullptr; }
  vtkMTimeType UploadTime() const { return this->Time; }
  void Bind(vtkShaderProgram* program, TextureBindings& bindings, const std::string& prefix) const;
  void SetUniforms(vtkShaderProgram* program, const std::string& prefix) const;
  double Bytes() const;

private:
  vtkSmartPointer<vtkTextureObject> Texture;
  vtkMTimeType Time = 0;
  double Range[2] = { 0.0, 0.0 };
  float Minimum = 0.0f, Scale = 0.0f;
  int Size = 2, Components = 1;
};

// sigma(s) of the scalar-opacity transfer function tabulated over the data range, uploaded again
// when the settings or the range change; nothing for a constant extinction.
class ExtinctionResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, vtkMCVolumeRenderSettings* settings,
    const double range[2], std::string& why);
  void Release(vtkWindow* window) { this->Texture.Release(window); }
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const
  {
    this->Texture.Bind(program, bindings, "uSigma");
  }
  void SetUniforms(vtkShaderProgram* program) const;
  bool Tabulated() const { return this->Texture.Valid(); }
  const ExtinctionTable& Table() const { return this->Sigma_; }
  vtkMTimeType Time() const { return this->Texture.UploadTime(); }
  double Bytes() const { return this->Texture.Bytes(); }

private:
  TableTexture Texture;
  ExtinctionTable Sigma_;
  float Sigma = 0.0f;
};

// epsilon(s) (mcv::TabulateEmission) as an RGB32F table, built again when the settings or the data
// range change; released where the plan leaves emission out.
class EmissionResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, vtkMCVolumeRenderSettings* settings,
    const double range[2], bool needed, std::string& why);
  void Release(vtkWindow* window) { this->Texture.Release(window); }
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const
  {
    this->Texture.Bind(program, bindings, "uEmission");
  }
  void SetUniforms(vtkShaderProgram* program) const
  {
    this->Texture.SetUniforms(program, "uEmission");
  }
  double Bytes() const { return this->Texture.Bytes(); }

private:
  TableTexture Texture;
};

// The empty-space skipping map (mcv::SkipDistanceMap) and the bricks' slope bounds
// (mcv::BrickSlopes) packed into one RGBA16F 3D texture (mcv::PackSkipLookup: one fetch a
// lookup), built again when the volume, the isovalues or the extinction table change; the bounds
// are kept, and rebuilt with the volume alone. Exact crossings also read the bounds with a one-cell
// apron, a second RGBA32F texture built only while `apron` asks for it.
class SkipResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, const VolumeResource& volume,
    const std::vector<float>& isovalues, const ExtinctionResource& extinction, bool apron,
    std::string& why);
  void Release(vtkWindow* window);
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const;
  double Bytes() const;

private:
  vtkSmartPointer<vtkTextureObject> Lookup, Apron;
  vtkMTimeType VolumeTime = 0, SigmaTime = 0;
  std::vector<float> Isovalues;
  int Bricks[3] = { 1, 1, 1 };
  int Slabs = 1;
  BrickGrid Ranges;          // of the volume, rebuilt with it
  std::vector<float> Slopes; // BrickSlopes of Ranges
  float SlopeScale = 1.0f;   // of the lookup's slopes (SkipLookup::SlopeScale)
};

// The per-pixel fetch counts of the counting variant (ShaderKey::CountFetches): a shader storage
// buffer of four counts per pixel, zeroed before a pass and summed after it.
class FetchCounter
{
public:
  // False where the context has no shader storage buffers.
  bool Begin(int width, int height);
  // The pass's totals: texel, filtered, map and environment fetches.
  void End(double totals[4]);
  void Release();
  ~FetchCounter() { this->Release(); }

private:
  unsigned int Buffer = 0;
  std::size_t Count = 0;
};

// Reads the depth of a viewport of the framebuffer being drawn into (the props a renderer drew
// before the volume). A multisampled framebuffer cannot be read directly: its depth is resolved
// first, by a blit into a renderbuffer of the same depth format (a blit requires it).
class SceneDepthReader
{
public:
  // Window depths in [0, 1], x fastest; false with the reason on a GL error.
  bool Read(vtkOpenGLState* state, int x, int y, int width, int height, std::vector<float>& depth,
    std::string& why);
  void Release();
  ~SceneDepthReader() { this->Release(); }

private:
  bool Resolve(vtkOpenGLState* state, unsigned int source, int x, int y, int width, int height);
  unsigned int Framebuffer = 0, Renderbuffer = 0, Format = 0;
  int W = 0, H = 0;
};

// The paper's random-direction table as a 3D texture, uploaded once while it is chosen.
class DirectionResource
{
public:
  bool Update(vtkOpenGLRenderWindow* window, bool wanted, std::string& why);
  void Release(vtkWindow* window);
  void Bind(vtkShaderProgram* program, TextureBindings& bindings) const;

private:
  vtkSmartPointer<vtkTextureObject> Table;
};
} // namespace mcv

#endif
