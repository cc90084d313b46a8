// TestShadingParitySampling.glsl -- the parity test's second evaluation (issue 9's samplers), in
// the C++/GLSL common subset: the sequences, the cosine, uniform-hemisphere and Phong-cone warps,
// the lobe sampler and its pdfs, the power heuristic and the strategy weights, the environment
// distribution's cell arithmetic.
#ifndef MCV_PARITY_SAMPLING_GLSL
#define MCV_PARITY_SAMPLING_GLSL
MCV_FN void mcvParitySampling(uint pixel, float s, MCV_OUT(vec4) o0, MCV_OUT(vec4) o1,
  MCV_OUT(vec4) o2, MCV_OUT(vec4) o3, MCV_OUT(vec4) o4, MCV_OUT(vec4) o5, MCV_OUT(vec4) o6,
  MCV_OUT(vec4) o7)
{
  vec2 sobol = mcvSequence2D(MCV_SEQUENCE_SOBOL, pixel / 64u, pixel, 6u, 2024u);
  vec2 random = mcvSequence2D(MCV_SEQUENCE_RANDOM, pixel, 9u, 6u, 2024u);
  o0 = vec4(sobol, random);
  vec3 n = mcvSampleUniformSphere(random.x, random.y);
  vec3 v = mcvSampleUniformHemisphere(mcvSequence2D(MCV_SEQUENCE_SOBOL, pixel, 1u, 8u, 7u), n);
  vec3 c = mcvSampleCosineHemisphere(sobol, n);
  o1 = vec4(c, mcvCosineHemispherePdf(c, n));
  vec3 h = mcvReflect(n, v);
  vec3 p = mcvSamplePhongCone(sobol, h, s, 0.1f);
  o2 = vec4(p, 1.0f - dot(p, h));
  vec3 uh = mcvSampleUniformHemisphere(sobol, n);
  o3 = vec4(uh, mcvPowerHeuristic(sobol.x, random.y));
  McvLobe specular = mcvSpecularLobe(n, v, vec3(0.6f), s, 0.1f);
  McvLobe diffuse = mcvDiffuseLobe(n, vec3(0.7f));
  vec3 dir;
  float pdf;
  vec3 w = mcvLobeSample(specular, MCV_LOBE_SAMPLER_PHONG, sobol, dir, pdf);
  o4 = vec4(w.x, dir.x, dir.y, pdf / max(mcvPhongNormalization(s, 0.1f), 1e-30f));
  vec3 envDir = mcvSampleUniformSphere(random.y, random.x);
  vec3 lobeOut;
  vec3 envOut;
  mcvStrategyWeights(MCV_STRATEGY_MIS, MCV_LOBE_SAMPLER_PHONG, diffuse, vec3(0.7f),
    mcvCosineHemispherePdf(c, n), 0.5f * random.x, envDir, 0.1f + random.y, lobeOut, envOut);
  o5 = vec4(lobeOut.x, envOut.x, mcvLobeEval(diffuse, envDir).x,
    mcvLobePdf(specular, MCV_LOBE_SAMPLER_FOCUS, mcvSampleFocus(mcvSampleUniformSphere(sobol.x, sobol.y), h, 0.5f, uh)));
  ivec2 cell = mcvEquirectCell(sobol, ivec2(256, 128));
  o6 = vec4(mcvCdfCellOffset(random.x, 0.2f, 0.7f, 3, 16), mcvEquirectSolidAnglePdf(4.0f * random.y, sobol.x),
    float(cell.x), float(cell.y));
  vec3 paperDir;
  vec3 paper = mcvPaperLobeSample(specular, mcvSampleUniformSphere(sobol.x, sobol.y), MCV_ESTIMATOR_PAPER, paperDir);
  o7 = vec4(paper.x, paperDir);
}
#endif
