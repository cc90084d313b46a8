// mcvShaderKey.h -- the GPU mapper's shader key: the booleans and small enums that specialise the
// pass templates by #define (DESIGN 1.9). Continuous values are uniforms, so a slider never
// recompiles. The mapper and the variant test build their keys here. Internal; not wrapped.
#ifndef mcvShaderKey_h
#define mcvShaderKey_h

#include <sstream>
#include <string>

namespace mcv
{
struct ShaderKey
{
  // What the volume texture holds: float scalars, or normalised codes of 8/16-bit integers (exact
  // reads round them back to integers).
  enum VolumeTexel
  {
    TEXEL_FLOAT = 0,
    TEXEL_INTEGER = 1
  };

  int Surfaces = 1;    // 1..4
  int Environment = 0; // 0 sky, 1 constant, 2 equirectangular map
  bool AttenuationTF = false;
  bool FastSSS = false;
  bool RunDiffuse = false, RunSpecular = false, RunAO = false, RunSSS = false;
  bool RunTranslucency = false, RunEmission = false;
  int SubsurfaceLayers = 0; // 0..4: sss, sss.1, ... (the composite reads each)
  int Texel = TEXEL_FLOAT;
  bool SkipEmpty = true;
  bool FilteredMarch = true;     // march on the texture unit's filter, refine with exact weights
  bool ExactCrossings = false;   // test steps that may hide crossings on the cells' cubics
  bool DirectionTexture = false; // the paper's pre-computed random directions
  int Strategy = 3;              // MCV_STRATEGY_* (the light a lobe gathers)
  int LobeSampler = 1;           // MCV_LOBE_SAMPLER_*
  int Sequence = 1;              // MCV_SEQUENCE_*
  bool Adaptive = false;         // adaptive sampling reads a mask of the pixels to sample
  bool CountFetches = false;     // debug variant: the marching passes count their fetches
  bool SamePixelSamples = false; // benchmark variant: every pixel draws the same numbers

  std::string Defines() const
  {
    std::ostringstream key;
    key << "#define MCV_SURFACES " << this->Surfaces << "\n#define MCV_ENVIRONMENT "
        << this->Environment << "\n#define MCV_ATTENUATION_TF " << this->AttenuationTF
        << "\n#define MCV_SSS_FAST " << this->FastSSS << "\n#define MCV_RUN_DIFFUSE "
        << this->RunDiffuse << "\n#define MCV_RUN_SPECULAR " << this->RunSpecular
        << "\n#define MCV_RUN_AO " << this->RunAO << "\n#define MCV_RUN_SSS " << this->RunSSS
        << "\n#define MCV_SSS_LAYERS " << this->SubsurfaceLayers
        << "\n#define MCV_RUN_TRANSLUCENCY " << this->RunTranslucency
        << "\n#define MCV_RUN_EMISSION " << this->RunEmission << "\n#define MCV_TEXEL_INTEGER "
        << (this->Texel == TEXEL_INTEGER) << "\n#define MCV_SKIP_EMPTY " << this->SkipEmpty
        << "\n#define MCV_FILTERED_MARCH " << this->FilteredMarch
        << "\n#define MCV_EXACT_CROSSINGS " << this->ExactCrossings
        << "\n#define MCV_DIRECTION_TEXTURE " << this->DirectionTexture << "\n#define MCV_STRATEGY "
        << this->Strategy << "\n#define MCV_LOBE_SAMPLER " << this->LobeSampler
        << "\n#define MCV_SEQUENCE " << this->Sequence << "\n#define MCV_ADAPTIVE "
        << this->Adaptive << "\n#define MCV_COUNT_FETCHES " << this->CountFetches
        << "\n#define MCV_SAME_PIXEL_SAMPLES " << this->SamePixelSamples << "\n";
    return key.str();
  }
};
} // namespace mcv

#endif
