// mcvShaderAssembly.h -- a pass's fragment shader as the GPU mapper compiles it: the template
// with the shader key's #defines and the shared model in front (//MCV::Shading::Dec) and one
// include per concern substituted at its //MCV::<Concern>::Dec tag. The mapper and the variant
// test assemble with it. Internal; not wrapped.
//
// The fetch-counting variant (ShaderKey::CountFetches) of a pass that marches enables shader
// storage buffers and wraps the pass's main() so that every fragment stores its counts
// (mcvStoreFetchCounts in mcvVolumeFS.glsl) however the pass returns.
#ifndef mcvShaderAssembly_h
#define mcvShaderAssembly_h

#include "mcvShaderKey.h"
#include "mcvShaderSources.h"
#include "vtkShaderProgram.h"

#include <array>
#include <string>
#include <utility>

namespace mcv
{
// Each include with the mapper's helper that sets its uniforms.
// The camera and sampling includes hold the image-rows tag, so it comes after them (substituted
// everywhere; its guard keeps one copy).
inline const std::array<std::pair<const char*, const char*>, 10>& ShaderIncludes()
{
  static const std::array<std::pair<const char*, const char*>, 10> includes = { {
    { "//MCV::Quad::Dec", mcvglsl::mcvQuadFS },
    { "//MCV::Volume::Dec", mcvglsl::mcvVolumeFS },           // SetVolumeShaderParameters
    { "//MCV::Camera::Dec", mcvglsl::mcvCameraFS },           // SetCameraShaderParameters
    { "//MCV::Environment::Dec", mcvglsl::mcvEnvironmentFS }, // SetEnvironmentShaderParameters
    { "//MCV::Sampling::Dec", mcvglsl::mcvSamplingFS },       // SetSamplingShaderParameters
    { "//MCV::Light::Dec", mcvglsl::mcvLightFS },             // (environment's and sampling's)
    { "//MCV::Material::Dec", mcvglsl::mcvMaterialFS },       // SetMaterialShaderParameters
    { "//MCV::Path::Dec", mcvglsl::mcvPathFS },             // (volume's, material's, environment's)
    { "//MCV::PassInputs::Dec", mcvglsl::mcvPassInputsFS }, // BindPassInputs
    { "//MCV::ImageRows::Dec", mcvglsl::mcvImageRowsFS },   // SetImageRowsShaderParameters
  } };
  return includes;
}

inline std::string AssembleShader(const char* passTemplate, const ShaderKey& key)
{
  std::string fs = passTemplate;
  if (key.CountFetches && fs.find("//MCV::Volume::Dec") != std::string::npos)
  {
    vtkShaderProgram::Substitute(fs, "//VTK::Output::Dec",
      "#extension GL_ARB_shader_storage_buffer_object : require\n//VTK::Output::Dec");
    vtkShaderProgram::Substitute(fs, "void main()", "void mcvCountedMain()");
    fs += "\nvoid main()\n{\n  mcvCountedMain();\n  mcvStoreFetchCounts();\n}\n";
  }
  vtkShaderProgram::Substitute(fs, "//MCV::Shading::Dec", key.Defines() + mcvglsl::SharedModel);
  for (const auto& include : ShaderIncludes())
  {
    vtkShaderProgram::Substitute(fs, include.first, include.second);
  }
  return fs;
}
} // namespace mcv

#endif
