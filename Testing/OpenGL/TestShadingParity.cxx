// Parity of the shared model on a real OpenGL driver: the Rendering/Shading functions, compiled
// by the driver as GLSL (the version VTK's shader cache gives them), evaluated in a fragment
// shader for 4096 inputs, against the same functions compiled as C++. The counter-based random
// numbers must agree bit for bit (integer arithmetic), refraction and TIR be decided identically,
// directions and weights to float rounding, except where a driver's built-ins are coarser (the
// tolerances below say where and why).
//
// Needs an OpenGL 3.2 context: under X run it through xvfb-run (the README's test command does);
// without a display it exits 125 (skipped) and says so.
#include "mcvGPUTestMain.h"
#include "mcvTestWindow.h"
#include "mcvShading.h"

#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkRenderWindow.h"
#include "vtkSmartPointer.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace
{
constexpr int kSize = 64;   // kSize^2 test cases
constexpr int kTargets = 8; // RGBA32F render targets
constexpr unsigned kSeed = 2024u;
const float kExponents[8] = { 0.0f, 1e-3f, 1.0f, 8.0f, 64.0f, 1e3f, 1e6f, 1e12f };

std::string ReadFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

// The same case function, compiled here as C++.
namespace mcv
{
#define MCV_FN inline
#define MCV_OUT(T) T&
#include "TestShadingParityCase.glsl"
#include "TestShadingParitySampling.glsl"
#undef MCV_FN
#undef MCV_OUT
}

namespace
{
using Outputs = std::array<std::vector<float>, kTargets>;

// Renders kSize^2 cases of `call` (the case function of `caseFile`, which writes o0..o7) on the
// driver: VTK's version line, the shared model, the case, a main writing the eight targets.
Outputs RenderOnDriver(const std::string& caseFile, const std::string& call)
{
  vtkRenderWindow* window = mcvtest::ProcessWindow(kSize, kSize);
  window->Render();
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  EXPECT_NE(gl, nullptr);
  gl->MakeCurrent();
  std::string fs = "//VTK::System::Dec\n//VTK::Output::Dec\n";
  for (const char* file :
    { "mcvPrelude.glsl", "mcvMath.glsl", "mcvRandom.glsl", "mcvSampling.glsl", "mcvLobes.glsl",
      "mcvEnvironment.glsl", "mcvComposite.glsl", "mcvModel.glsl", "mcvMoments.glsl" })
  {
    fs += ReadFile(std::string(MCV_SHADING_DIR) + "/" + file) + "\n";
  }
  fs += ReadFile(std::string(MCV_TEST_DIR) + "/" + caseFile);
  fs += R"GLSL(
uniform float uExponents[8];
void main()
{
  uint pixel = uint(gl_FragCoord.x) + 64u * uint(gl_FragCoord.y);
  vec4 o0; vec4 o1; vec4 o2; vec4 o3; vec4 o4; vec4 o5; vec4 o6; vec4 o7;
  )GLSL" +
    call + R"GLSL((pixel, uExponents[pixel % 8u], o0, o1, o2, o3, o4, o5, o6, o7);
  gl_FragData[0] = o0;
  gl_FragData[1] = o1;
  gl_FragData[2] = o2;
  gl_FragData[3] = o3;
  gl_FragData[4] = o4;
  gl_FragData[5] = o5;
  gl_FragData[6] = o6;
  gl_FragData[7] = o7;
}
)GLSL";
  Outputs gpu;
  vtkOpenGLQuadHelper quad(gl, nullptr, fs.c_str(), "");
  if (!quad.Program || !quad.Program->GetCompiled())
  {
    ADD_FAILURE() << "the shared model does not compile on this driver";
    return gpu;
  }
  gl->GetShaderCache()->ReadyShaderProgram(quad.Program);
  quad.Program->SetUniform1fv("uExponents", 8, kExponents);
  vtkNew<vtkOpenGLFramebufferObject> fbo;
  fbo->SetContext(gl);
  gl->GetState()->PushFramebufferBindings();
  EXPECT_TRUE(fbo->PopulateFramebuffer(kSize, kSize, true, kTargets, VTK_FLOAT, false, 0, 0));
  fbo->Bind();
  fbo->ActivateDrawBuffers(kTargets);
  vtkOpenGLState* state = gl->GetState();
  state->vtkglViewport(0, 0, kSize, kSize);
  state->vtkglDisable(GL_SCISSOR_TEST); // VTK leaves it on
  state->vtkglDisable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  quad.Render();
  for (int t = 0; t < kTargets; ++t)
  {
    gpu[t].resize(4 * kSize * kSize);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + t);
    glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, gpu[t].data());
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  state->PopFramebufferBindings();
  quad.ReleaseGraphicsResources(gl);
  return gpu;
}

using CxxCase = void (*)(mcv::uint, float, mcv::vec4&, mcv::vec4&, mcv::vec4&, mcv::vec4&,
  mcv::vec4&, mcv::vec4&, mcv::vec4&, mcv::vec4&);
using Skip = bool (*)(int target, int channel, float exponent);

// The worst relative difference per output against the C++ case, printed, and held to its
// tolerance; `skip` leaves out outputs that are ill-conditioned for some exponents.
void Verdict(const Outputs& gpu, CxxCase cxx, const char* const (&names)[kTargets][4],
  const double (&tolerance)[kTargets][4], Skip skip)
{
  ASSERT_EQ(gpu[0].size(), static_cast<size_t>(4 * kSize * kSize));
  double worst[kTargets][4] = {};
  unsigned worstPixel[kTargets][4] = {};
  for (unsigned p = 0; p < kSize * kSize; ++p)
  {
    mcv::vec4 o[kTargets];
    cxx(p, kExponents[p % 8u], o[0], o[1], o[2], o[3], o[4], o[5], o[6], o[7]);
    for (int t = 0; t < kTargets; ++t)
    {
      for (int c = 0; c < 4; ++c)
      {
        const float g = gpu[t][4 * p + c];
        const float x = o[t][c];
        ASSERT_TRUE(std::isfinite(g)) << "target " << t << " channel " << c << " pixel " << p;
        if (skip(t, c, kExponents[p % 8u]))
        {
          continue;
        }
        const double e = std::abs(g - x) / std::max(1.0, std::abs(static_cast<double>(x)));
        if (e > worst[t][c])
        {
          worst[t][c] = e;
          worstPixel[t][c] = p;
        }
      }
    }
  }
  for (int t = 0; t < kTargets; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      const unsigned p = worstPixel[t][c];
      std::cout << names[t][c] << ": worst relative difference " << worst[t][c] << " (pixel " << p
                << ", s = " << kExponents[p % 8u] << ")\n";
      EXPECT_LE(worst[t][c], tolerance[t][c]) << names[t][c];
    }
  }
}
} // namespace

TEST(ShadingParity, GLSLMatchesCxx)
{
  const Outputs gpu = RenderOnDriver("TestShadingParityCase.glsl", "mcvParityCase");
  static const char* const names[kTargets][4] = { { "random u1", "random u2", "diffuse weight",
                                                    "specular weight" },
    { "specular dir x", "specular dir y", "specular dir z", "focus pdf" },
    { "1 - cos gamma_max", "alpha", "refracted", "fresnel" },
    { "sky", "equirect u", "equirect v", "signed |g|" },
    { "image plane x", "image plane y", "entry cap", "transmits" },
    { "transmission axis x", "transmission axis y", "transmission axis z", "composite weight" },
    { "composite variance", "environment frame x", "environment frame y", "environment frame z" },
    { "merged mean", "variance of the mean", "inverse focus warp", "lobe eval / C" } };
  // Tolerances, relative: float rounding (a few ulp) for the algebra; the steep specular weight
  // amplifies direction rounding; Mesa evaluates acos by a short polynomial (about 5e-5).
  const double tolerance[kTargets][4] = { { 0.0, 0.0, 2e-6, 2e-4 }, { 2e-6, 2e-6, 2e-6, 2e-4 },
    { 2e-6, 2e-6, 0.0, 2e-6 }, { 2e-6, 2e-6, 2e-4, 2e-6 }, { 2e-6, 2e-6, 0.0, 0.0 },
    { 2e-6, 2e-6, 2e-6, 2e-6 }, { 2e-6, 2e-6, 2e-6, 2e-6 }, { 2e-6, 2e-6, 1e-5, 2e-4 } };
  // The focus pdf and the warp's inverse are ill-conditioned near the rim of a narrow cone (they
  // grow like 1 / sqrt(1 - D^2 sin^2)); compare them where the lobe is wide.
  Verdict(gpu, &mcv::mcvParityCase, names, tolerance,
    [](int t, int c, float s) { return ((t == 1 && c == 3) || (t == 7 && c == 2)) && s > 64.0f; });
}

// The samplers of issue 9: the sequences bit for bit (integer arithmetic), warps and weights to
// float rounding.
TEST(ShadingParity, SamplingMatchesCxx)
{
  const Outputs gpu = RenderOnDriver("TestShadingParitySampling.glsl", "mcvParitySampling");
  static const char* const names[kTargets][4] = { { "sobol u1", "sobol u2", "random u1",
                                                    "random u2" },
    { "cosine dir x", "cosine dir y", "cosine dir z", "cosine pdf" },
    { "phong dir x", "phong dir y", "phong dir z", "phong 1 - cos" },
    { "hemisphere dir x", "hemisphere dir y", "hemisphere dir z", "power heuristic" },
    { "lobe weight", "lobe dir x", "lobe dir y", "lobe pdf / C" },
    { "mis lobe weight", "mis environment weight", "diffuse eval", "focus pdf" },
    { "cdf cell offset", "equirect pdf", "cell x", "cell y" },
    { "paper weight", "paper dir x", "paper dir y", "paper dir z" } };
  const double tolerance[kTargets][4] = { { 0.0, 0.0, 0.0, 0.0 }, { 2e-6, 2e-6, 2e-6, 2e-6 },
    { 2e-6, 2e-6, 2e-6, 2e-6 }, { 2e-6, 2e-6, 2e-6, 2e-6 }, { 2e-6, 2e-6, 2e-6, 2e-4 },
    { 2e-6, 2e-6, 2e-6, 2e-4 }, { 2e-6, 2e-6, 0.0, 0.0 }, { 2e-4, 2e-6, 2e-6, 2e-6 } };
  Verdict(gpu, &mcv::mcvParitySampling, names, tolerance, [](int, int, float) { return false; });
}
