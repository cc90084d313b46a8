// mcvShaderAssembly.h -- a pass's fragment shader as the GPU mapper compiles it: the template
// with the shader key's #defines and the shared model in front (//MCV::Shading::Dec) and one
// include per concern substituted at its //MCV::<Concern>::Dec tag. The mapper and the variant
// test assemble with it. Internal; not wrapped.
#ifndef mcvShaderAssembly_h
#define mcvShaderAssembly_h

#include "mcvShaderSources.h"
#include "vtkShaderProgram.h"

#include <array>
#include <string>
#include <utility>

namespace mcv
{
// Each include with the mapper's helper that sets its uniforms.
inline const std::array<std::pair<const char*, const char*>, 8>& ShaderIncludes()
{
  static const std::array<std::pair<const char*, const char*>, 8> includes = { {
    { "//MCV::Quad::Dec", mcvglsl::mcvQuadFS },
    { "//MCV::Volume::Dec", mcvglsl::mcvVolumeFS },           // SetVolumeShaderParameters
    { "//MCV::Camera::Dec", mcvglsl::mcvCameraFS },           // SetCameraShaderParameters
    { "//MCV::Environment::Dec", mcvglsl::mcvEnvironmentFS }, // SetEnvironmentShaderParameters
    { "//MCV::Sampling::Dec", mcvglsl::mcvSamplingFS },       // SetSamplingShaderParameters
    { "//MCV::Light::Dec", mcvglsl::mcvLightFS },             // (environment's and sampling's)
    { "//MCV::Material::Dec", mcvglsl::mcvMaterialFS },       // SetMaterialShaderParameters
    { "//MCV::PassInputs::Dec", mcvglsl::mcvPassInputsFS },   // BindPassInputs
  } };
  return includes;
}

inline std::string AssembleShader(const char* passTemplate, const std::string& keyDefines)
{
  std::string fs = passTemplate;
  vtkShaderProgram::Substitute(fs, "//MCV::Shading::Dec", keyDefines + mcvglsl::SharedModel);
  for (const auto& include : ShaderIncludes())
  {
    vtkShaderProgram::Substitute(fs, include.first, include.second);
  }
  return fs;
}
} // namespace mcv

#endif
