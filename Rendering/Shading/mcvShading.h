// mcvShading.h -- the C++ side of the shared shading model.
//
// The model of DESIGN.md section 1 (random numbers, warps and their pdfs, lobes, Fresnel,
// refraction, environment parameterisations, compositing) is written once, in the .glsl files of
// this folder, in a subset of C++ and GLSL that both compilers accept. This header supplies what
// GLSL has built in: the GLM types and functions, and the qualifier macros. The GPU mapper
// prepends mcvPrelude.glsl instead. Everything lands in namespace mcv.
#ifndef mcvShading_h
#define mcvShading_h

#include <cstdint>

#include <glm/glm.hpp>

namespace mcv
{
using namespace glm;
using uint = glm::uint;

#define MCV_FN inline
#define MCV_OUT(T) T&
#define MCV_INOUT(T) T&

#include "mcvMath.glsl"
#include "mcvRandom.glsl"
#include "mcvSampling.glsl"
#include "mcvLobes.glsl"
#include "mcvEnvironment.glsl"
#include "mcvComposite.glsl"
#include "mcvModel.glsl"
#include "mcvMoments.glsl"

#undef MCV_FN
#undef MCV_OUT
#undef MCV_INOUT
} // namespace mcv

#endif
