// Every GLSL specialisation the GPU mapper's shader key can produce compiles: each pass template,
// assembled as the mapper does (mcv::AssembleShader), for every surface
// count, environment kind, attenuation kind and SSS variant, with each pass's switches on and off,
// is handed to glslangValidator (the version line and outputs written as VTK's shader cache
// writes them). The real driver compiles the variants the other OpenGL tests use.
#include "mcvShaderAssembly.h"
#include "mcvShaderKey.h"
#include "mcvShaderSources.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace
{
void Replace(std::string& text, const std::string& from, const std::string& to)
{
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
  {
    text.replace(at, from.size(), to);
  }
}

// What vtkOpenGLShaderCache does with a fragment shader, for GLSL 1.50 core.
std::string AsVTKWould(std::string fs)
{
  std::string outputs;
  for (int i = 0; i < 8; ++i)
  {
    const std::string from = "gl_FragData[" + std::to_string(i) + "]";
    if (fs.find(from) == std::string::npos)
    {
      break;
    }
    Replace(fs, from, "fragOutput" + std::to_string(i));
    outputs += "out vec4 fragOutput" + std::to_string(i) + ";\n";
  }
  Replace(fs, "//VTK::System::Dec", "#version 150");
  Replace(fs, "//VTK::Output::Dec", outputs);
  return fs;
}
} // namespace

TEST(ShaderVariants, EveryKeyCompiles)
{
  const std::string dir = "/tmp/mcv-variants-" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  // The key's parts and which passes read them: the surface count (loop bounds; 1 and 4 cover
  // 2 and 3), environment and attenuation kinds (every pass), the SSS variant (sss), and the run
  // switches (beauty, composite and the eye path's translucency and emission).
  int compiled = 0;
  auto compile = [&](const char* name, const char* source, int surfaces, int env, int tf, int fast,
                   int runs, int texel = mcv::ShaderKey::TEXEL_FLOAT, bool directions = false,
                   bool filtered = true, bool counting = false)
  {
    mcv::ShaderKey key;
    key.Surfaces = surfaces;
    key.Environment = env;
    key.AttenuationTF = tf != 0;
    key.FastSSS = fast != 0;
    key.RunDiffuse = (runs & 1) != 0;
    key.RunSpecular = (runs & 2) != 0;
    key.RunAO = (runs & 4) != 0;
    key.RunSSS = (runs & 8) != 0;
    key.RunTranslucency = (runs & 0x10) != 0;
    key.RunEmission = (runs & 0x20) != 0;
    key.Texel = texel;
    key.DirectionTexture = directions;
    key.FilteredMarch = filtered;
    key.CountFetches = counting;
    const std::string fs = mcv::AssembleShader(source, key);
    const std::string file = dir + "/variant.frag";
    std::ofstream(file) << AsVTKWould(fs);
    const std::string command =
      std::string(GLSLANG_VALIDATOR) + " -S frag " + file + " > " + dir + "/log 2>&1";
    ++compiled;
    if (std::system(command.c_str()) == 0)
    {
      return true;
    }
    std::ifstream log(dir + "/log");
    std::stringstream text;
    text << log.rdbuf();
    ADD_FAILURE() << name << " does not compile with\n" << key.Defines() << text.str();
    return false;
  };
  for (int surfaces : { 1, 4 })
  {
    for (int env = 0; env < 3; ++env)
    {
      for (int tf = 0; tf < 2; ++tf)
      {
        bool ok = compile("first-hit", mcvglsl::mcvFirstHitFS, surfaces, env, tf, 0, 0xF) &&
          compile("ao", mcvglsl::mcvAmbientOcclusionFS, surfaces, env, tf, 0, 0xF);
        for (int fast = 0; ok && fast < 2; ++fast)
        {
          ok = compile("sss", mcvglsl::mcvSubsurfaceFS, surfaces, env, tf, fast, 0xF);
        }
        for (int runs : { 0xF, 0x1, 0x2, 0x0, 0x5, 0xA, 0x3F })
        {
          ok = ok && compile("beauty", mcvglsl::mcvBeautyFS, surfaces, env, tf, 0, runs) &&
            compile("composite", mcvglsl::mcvCompositeFS, surfaces, env, tf, 0, runs);
        }
        for (int runs : { 0x10, 0x20, 0x30 })
        {
          ok = ok && compile("eye-path", mcvglsl::mcvEyePathFS, surfaces, env, tf, 0, runs);
        }
        ASSERT_TRUE(ok);
      }
    }
  }
  // The volume's texel kinds, the exact march and the random-direction texture, on every pass
  // that reads them.
  for (bool filtered : { true, false })
  {
    const int texel = mcv::ShaderKey::TEXEL_INTEGER;
    ASSERT_TRUE(
      compile("first-hit", mcvglsl::mcvFirstHitFS, 2, 0, 0, 0, 0xF, texel, false, filtered));
    ASSERT_TRUE(compile("sss", mcvglsl::mcvSubsurfaceFS, 2, 2, 1, 0, 0xF, texel, false, filtered));
  }
  for (const auto& pass : { std::make_pair("beauty", mcvglsl::mcvBeautyFS),
         std::make_pair("ao", mcvglsl::mcvAmbientOcclusionFS),
         std::make_pair("sss", mcvglsl::mcvSubsurfaceFS) })
  {
    ASSERT_TRUE(
      compile(pass.first, pass.second, 2, 2, 0, 0, 0xF, mcv::ShaderKey::TEXEL_FLOAT, true));
  }
  // The fetch-counting variant of the passes that march (and of one that does not).
  for (const auto& pass : { std::make_pair("first-hit", mcvglsl::mcvFirstHitFS),
         std::make_pair("ao", mcvglsl::mcvAmbientOcclusionFS),
         std::make_pair("sss", mcvglsl::mcvSubsurfaceFS),
         std::make_pair("eye-path", mcvglsl::mcvEyePathFS),
         std::make_pair("beauty", mcvglsl::mcvBeautyFS) })
  {
    ASSERT_TRUE(compile(
      pass.first, pass.second, 2, 2, 1, 0, 0x3F, mcv::ShaderKey::TEXEL_INTEGER, false, true, true));
  }
  ASSERT_TRUE(compile("display", mcvglsl::mcvDisplayFS, 1, 0, 0, 0, 0xF));
  std::system(("rm -rf " + dir).c_str());
  std::cout << compiled << " shader variants compiled\n";
}
