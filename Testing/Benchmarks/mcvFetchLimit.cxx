#include "mcvFetchLimit.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace mcvbench
{
namespace
{
// Each fragment walks a ray through the volume (from its pixel's point of the bottom slice, 0.5
// voxel apart, as the march steps, wrapping around the box) and sums what it reads so that no
// fetch can be optimised away: all rays parallel (coherent, as primary rays), or each in its own
// hashed direction (incoherent, as the secondary rays of AO and SSS). UNTAKEN_BRANCH adds to each
// step a branch that no fragment takes (the codes are never negative, which the compiler cannot
// know) holding a cell's eight texel fetches, as a march's rarely needed work sits in its steps.
const char* const kFetchShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec2 texCoord;
uniform sampler3D uVolume;
uniform vec3 uDimensions;
uniform int uFetches;
void main()
{
  vec2 f = texCoord;
  vec3 p = vec3(f * (uDimensions.xy - 1.0f), 0.0f);
#if INCOHERENT
  uvec2 px = uvec2(gl_FragCoord.xy);
  uvec3 h = uvec3(px.x * 1664525u + px.y * 22695477u, px.y * 1013904223u ^ px.x, px.x ^ (px.y << 16));
  h = (h ^ (h >> 15u)) * 2246822519u;
  vec3 d = normalize(vec3(h & 0xFFFFu) / 32768.0f - 1.0f + 1e-3f) * 0.5f;
#else
  vec3 d = normalize(vec3(0.3f, 0.2f, 1.0f)) * 0.5f;
#endif
  float sum = 0.0f;
  for (int k = 0; k < uFetches; ++k)
  {
    vec3 q = mod(p + float(k) * d, uDimensions - 1.0f);
#if FILTERED
    float s = textureLod(uVolume, (q + 0.5f) / uDimensions, 0.0f).r;
#else
    float s = texelFetch(uVolume, ivec3(q), 0).r;
#endif
    sum += s;
#if UNTAKEN_BRANCH
    if (s < 0.0f)
    {
      for (int c = 0; c < 8; ++c)
      {
        sum += texelFetch(uVolume, ivec3(q) + ivec3(c & 1, (c >> 1) & 1, c >> 2), 0).r;
      }
    }
#endif
  }
  gl_FragData[0] = vec4(sum * 1e-9f);
}
)";

// The fetch shader's variant.
struct FetchPattern
{
  bool Filtered = false;
  bool Incoherent = false;
  bool UntakenBranch = false;
};

// Fetches per second of `pattern` (the untaken branch's fetches not counted).
double TimeFetches(vtkOpenGLRenderWindow* window, vtkTextureObject* texture, const int dims[3],
  FetchPattern pattern, int fetches, int repeat)
{
  auto define = [](const char* name, bool on)
  { return std::string("#define ") + name + (on ? " 1\n" : " 0\n"); };
  std::string fs = kFetchShader;
  fs.insert(fs.find("uniform sampler3D"),
    define("FILTERED", pattern.Filtered) + define("INCOHERENT", pattern.Incoherent) +
      define("UNTAKEN_BRANCH", pattern.UntakenBranch));
  vtkOpenGLQuadHelper quad(window, nullptr, fs.c_str(), "");
  if (!quad.Program || !quad.Program->GetCompiled())
  {
    return 0.0;
  }
  window->GetShaderCache()->ReadyShaderProgram(quad.Program);
  int* size = window->GetSize();
  // Drawn into a framebuffer of its own, whatever the window has bound.
  vtkNew<vtkOpenGLFramebufferObject> target;
  target->SetContext(window);
  window->GetState()->PushFramebufferBindings();
  target->PopulateFramebuffer(size[0], size[1], true, 1, VTK_FLOAT, false, 0, 0);
  target->Bind();
  target->ActivateDrawBuffers(1);
  texture->Activate();
  quad.Program->SetUniformi("uVolume", texture->GetTextureUnit());
  const float d[3] = { float(dims[0]), float(dims[1]), float(dims[2]) };
  quad.Program->SetUniform3f("uDimensions", d);
  quad.Program->SetUniformi("uFetches", fetches);
  // Through VTK's state cache (VTK leaves the scissor test on; ParaView's VTK checks the cache).
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglViewport(0, 0, size[0], size[1]);
  quad.Render();
  glFinish();
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    quad.Render();
    glFinish();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  texture->Deactivate();
  window->GetState()->PopFramebufferBindings();
  target->ReleaseGraphicsResources(window);
  std::sort(t.begin(), t.end());
  return double(size[0]) * size[1] * fetches / t[t.size() / 2];
}
} // namespace

FetchRates MeasureFetchRates(vtkRenderWindow* renderWindow, vtkImageData* volume, int repeat)
{
  FetchRates rates;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderWindow);
  vtkDataArray* scalars = volume->GetPointData()->GetScalars();
  if (!window || !scalars)
  {
    return rates;
  }
  window->MakeCurrent();
  int dims[3];
  volume->GetDimensions(dims);
  std::vector<std::uint16_t> codes(static_cast<size_t>(scalars->GetNumberOfTuples()));
  for (size_t i = 0; i < codes.size(); ++i)
  {
    codes[i] = static_cast<std::uint16_t>(std::clamp(scalars->GetTuple1(i), 0.0, 65535.0));
  }
  vtkNew<vtkTextureObject> texture;
  texture->SetContext(window);
  texture->SetInternalFormat(GL_R16);
  texture->SetFormat(GL_RED);
  texture->SetDataType(GL_UNSIGNED_SHORT);
  if (!texture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, VTK_UNSIGNED_SHORT, codes.data()))
  {
    return rates;
  }
  texture->SetMinificationFilter(vtkTextureObject::Linear);
  texture->SetMagnificationFilter(vtkTextureObject::Linear);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
  texture->SetWrapR(vtkTextureObject::ClampToEdge);
  constexpr int kFetches = 256;
  rates.Texel = TimeFetches(window, texture, dims, { false, false, false }, kFetches, repeat);
  rates.Filtered = TimeFetches(window, texture, dims, { true, false, false }, kFetches, repeat);
  rates.IncoherentTexel =
    TimeFetches(window, texture, dims, { false, true, false }, kFetches, repeat);
  rates.IncoherentFiltered =
    TimeFetches(window, texture, dims, { true, true, false }, kFetches, repeat);
  const double branching =
    TimeFetches(window, texture, dims, { true, false, true }, kFetches, repeat);
  rates.UntakenBranchCost = branching > 0.0 ? rates.Filtered / branching : 0.0;
  texture->ReleaseGraphicsResources(window);
  return rates;
}
} // namespace mcvbench
