/**
 * @class vtkMCVolumeRenderSettings
 * @brief Everything a render of the MCVolume model needs besides data, camera, surfaces and
 * environment; one object drives the GPU mapper and the CPU reference alike.
 *
 * Sample counts are per progressive iteration: each iteration adds that many samples of each
 * pass to every pixel, and a render runs `Iterations` of them (or until `TimeBudget`). The
 * paper's Table 1 presets set the counts (ApplyPreset).
 */
#ifndef vtkMCVolumeRenderSettings_h
#define vtkMCVolumeRenderSettings_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeRenderSettings : public vtkObject
{
public:
  static vtkMCVolumeRenderSettings* New();
  vtkTypeMacro(vtkMCVolumeRenderSettings, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum EstimatorType
  {
    PAPER = 0,    ///< the paper's plain average of unnormalised lobes (its look; biased)
    UNBIASED = 1, ///< pdf-weighted: converges to the normalised model of DESIGN 1.6
  };
  enum SubsurfaceModeType
  {
    SUBSURFACE_ACCURATE = 0, ///< trace to the second hit, bounce, trace out (paper Fig. 6 D)
    SUBSURFACE_FAST = 1,     ///< square the attenuation to the second hit (paper Fig. 6 E)
  };
  enum CompositeWeightType
  {
    WEIGHT_FRESNEL = 0, ///< w = Schlick Fresnel of the first surface
    WEIGHT_OPACITY = 1, ///< w = the first surface's opacity
  };
  enum AttenuationModeType
  {
    ATTENUATION_CONSTANT = 0,          ///< tau per unit distance (the paper's 0.99)
    ATTENUATION_TRANSFER_FUNCTION = 1, ///< sigma(s) from ScalarOpacity and its unit distance
  };
  enum RandomDirectionsType
  {
    DIRECTIONS_HASHED = 0, ///< each direction from its own hashed key through the exact warp
    DIRECTIONS_TABLE = 1,  ///< the paper's table of 64^3 pre-computed directions (a 3D texture)
  };
  enum SamplingStrategyType
  {
    STRATEGY_PAPER = 0,       ///< the paper's hemisphere flip and focused lobes (its estimators)
    STRATEGY_BSDF = 1,        ///< each lobe's own sampler (cosine diffuse, see LobeSampler)
    STRATEGY_ENVIRONMENT = 2, ///< the environment's radiance (delta lobes by themselves)
    STRATEGY_MIS = 3,         ///< one of each per sample, combined by the power heuristic
  };
  enum LobeSamplerType
  {
    LOBE_SAMPLER_FOCUS = 0, ///< the paper's focus warp (eqs 3-6), weighted by its pdf
    LOBE_SAMPLER_PHONG = 1, ///< the truncated Phong lobe itself: f / pdf = k
  };
  enum SamplingSequenceType
  {
    SEQUENCE_RANDOM = 0, ///< hashed PCG numbers, independent per sample
    SEQUENCE_SOBOL = 1,  ///< Owen-scrambled Sobol' (0,2)-sequence per decision (Burley 2020)
  };
  enum DistributedSplitType
  {
    SPLIT_SAMPLES = 0, ///< every rank renders the whole image, every N-th iteration of its samples
    SPLIT_TILES = 1,   ///< every rank renders every N-th row of the image, all of its samples
  };
  enum PresetType
  {
    PRESET_PREVIEW = 0, ///< 16 spec + 8 diff, AO 32 x 10, SSS 4 x 4 (paper Table 1)
    PRESET_FINAL = 1,   ///< 128 spec + 64 diff, AO 128 x 20, SSS 64 x 16
  };

  /// Sets the sample counts of a preset of the paper's Table 1.
  void ApplyPreset(int preset);

  ///@{
  /// Where the uniform directions every sampler starts from come from: DIRECTIONS_HASHED
  /// (default; exactly uniform, no memory) or DIRECTIONS_TABLE (the paper's pre-computed table
  /// read at hashed coordinates: 262144 distinct directions, so estimates converge to a
  /// quadrature of the integral on that set, not to the integral; the difference is far below
  /// the noise of any practical render). Both renderers use the same table.
  vtkSetClampMacro(RandomDirections, int, DIRECTIONS_HASHED, DIRECTIONS_TABLE);
  vtkGetMacro(RandomDirections, int);
  ///@}

  ///@{
  /// Estimator, PAPER or UNBIASED. Default UNBIASED.
  vtkSetClampMacro(Estimator, int, PAPER, UNBIASED);
  vtkGetMacro(Estimator, int);
  ///@}

  ///@{
  /// How the light a lobe gathers is sampled (beauty, and SSS's bounce and second hit):
  /// STRATEGY_PAPER, STRATEGY_BSDF, STRATEGY_ENVIRONMENT or STRATEGY_MIS. Default STRATEGY_MIS.
  /// The PAPER estimator has no pdf to weigh by and needs STRATEGY_PAPER (Validate says so).
  vtkSetClampMacro(SamplingStrategy, int, STRATEGY_PAPER, STRATEGY_MIS);
  vtkGetMacro(SamplingStrategy, int);
  ///@}

  ///@{
  /// Sampler of the Phong lobes (specular, transmission) under the BSDF and MIS strategies:
  /// LOBE_SAMPLER_FOCUS or LOBE_SAMPLER_PHONG. Default LOBE_SAMPLER_PHONG (faster per second:
  /// Documentation/convergence).
  vtkSetClampMacro(LobeSampler, int, LOBE_SAMPLER_FOCUS, LOBE_SAMPLER_PHONG);
  vtkGetMacro(LobeSampler, int);
  ///@}

  ///@{
  /// The numbers every sampler draws: SEQUENCE_RANDOM or SEQUENCE_SOBOL. Default SEQUENCE_SOBOL.
  /// (RandomDirections = DIRECTIONS_TABLE replaces both by the paper's table.)
  vtkSetClampMacro(SamplingSequence, int, SEQUENCE_RANDOM, SEQUENCE_SOBOL);
  vtkGetMacro(SamplingSequence, int);
  ///@}

  ///@{
  /// Adaptive sampling: after mcv::kAdaptiveWarmup iterations, most iterations sample only the
  /// pixels whose composite has the largest estimated error of the mean (mcvAdaptiveSampling.h),
  /// each pixel staying the mean of its own samples (the `iterations` layer counts them).
  /// Default on: it reaches 5 % 1.1-1.2x sooner on CThead and engine under HDR probes, though
  /// 1.4x later on the built-in phantom under the smooth sky (Documentation/convergence).
  vtkSetMacro(AdaptiveSampling, bool);
  vtkGetMacro(AdaptiveSampling, bool);
  vtkBooleanMacro(AdaptiveSampling, bool);
  ///@}

  ///@{
  /// pbrt-v4's MIS compensation of the environment distribution (the mean radiance subtracted
  /// before sampling); used only under STRATEGY_MIS. Default on: 1.07-1.16x sooner to 5 % under
  /// the HDR probes, no change under the sky (Documentation/convergence).
  vtkSetMacro(EnvironmentCompensation, bool);
  vtkGetMacro(EnvironmentCompensation, bool);
  vtkBooleanMacro(EnvironmentCompensation, bool);
  ///@}

  ///@{
  /// Firefly clamp: each light sample's contribution is scaled down so that no channel exceeds
  /// this value (radiance units). Biased (darker where the light is bright and small); 0 is off.
  /// Range [0, 1e30]. Default 0.
  vtkSetClampMacro(FireflyClamp, double, 0.0, 1e30);
  vtkGetMacro(FireflyClamp, double);
  ///@}

  ///@{
  /// Lobe threshold T of eq 4: Phong lobes are truncated where they fall below T. Range [0, 1].
  /// Default 0.1.
  vtkSetClampMacro(LobeThreshold, double, 0.0, 1.0);
  vtkGetMacro(LobeThreshold, double);
  ///@}

  ///@{
  /// GPU march step as a fraction of the smallest spacing. Range [1e-3, 4]. Default 0.5.
  vtkSetClampMacro(StepFactor, double, 1e-3, 4.0);
  vtkGetMacro(StepFactor, double);
  ///@}

  ///@{
  /// GPU bisection refinement steps after a sign change. Range [0, 32]. Default 6.
  vtkSetClampMacro(BisectionSteps, int, 0, 32);
  vtkGetMacro(BisectionSteps, int);
  ///@}

  ///@{
  /// Seed of the counter-based random numbers. Default 0.
  vtkSetMacro(Seed, unsigned int);
  vtkGetMacro(Seed, unsigned int);
  ///@}

  ///@{
  /// Beauty-pass samples per iteration. Range [0, 65536]. Defaults 8 diffuse, 16 specular.
  vtkSetClampMacro(DiffuseSamples, int, 0, 65536);
  vtkGetMacro(DiffuseSamples, int);
  vtkSetClampMacro(SpecularSamples, int, 0, 65536);
  vtkGetMacro(SpecularSamples, int);
  ///@}

  ///@{
  /// Ambient occlusion: rays per iteration (0 leaves the pass out), march steps, and step length
  /// in multiples of the smallest spacing. The occlusion radius is R = steps * step * spacing.
  /// Defaults 32 rays, 10 steps, 2 voxels.
  vtkSetClampMacro(AmbientOcclusionRays, int, 0, 65536);
  vtkGetMacro(AmbientOcclusionRays, int);
  vtkSetClampMacro(AmbientOcclusionSteps, int, 1, 4096);
  vtkGetMacro(AmbientOcclusionSteps, int);
  vtkSetClampMacro(AmbientOcclusionStepSize, double, 1e-3, 1e3);
  vtkGetMacro(AmbientOcclusionStepSize, double);
  ///@}

  ///@{
  /// Subsurface scattering: mode, primary (transmitted) rays per iteration (0 leaves the pass
  /// out) and secondary rays per primary at the second hit. Defaults ACCURATE, 4, 4.
  vtkSetClampMacro(SubsurfaceMode, int, SUBSURFACE_ACCURATE, SUBSURFACE_FAST);
  vtkGetMacro(SubsurfaceMode, int);
  vtkSetClampMacro(SubsurfacePrimarySamples, int, 0, 65536);
  vtkGetMacro(SubsurfacePrimarySamples, int);
  vtkSetClampMacro(SubsurfaceSecondarySamples, int, 1, 65536);
  vtkGetMacro(SubsurfaceSecondarySamples, int);
  ///@}

  ///@{
  /// Layered subsurface scattering (paper 6.4): the most subsurface layers a render computes,
  /// one below each transmissive crossing of the eye path in depth order (sss below the first
  /// hit, then sss.1, sss.2, sss.3), composited back to front with each crossing's weight; each
  /// costs one more SSS pass. 0 (the default) gives a layer for each transmissive surface of the
  /// scene; 1 keeps only the first hit's. Range [0, 4].
  vtkSetClampMacro(SubsurfaceLayers, int, 0, 4);
  vtkGetMacro(SubsurfaceLayers, int);
  ///@}

  ///@{
  /// Compositing weight, WEIGHT_FRESNEL or WEIGHT_OPACITY. Default WEIGHT_FRESNEL.
  vtkSetClampMacro(CompositeWeight, int, WEIGHT_FRESNEL, WEIGHT_OPACITY);
  vtkGetMacro(CompositeWeight, int);
  ///@}

  ///@{
  /// Whether pixels that hit no surface show the environment (alpha 1) or are transparent
  /// black (alpha 0), for compositing over other plates. Default off, VTK's convention: in a
  /// render window the misses keep the renderer's background (colour, gradient, texture,
  /// skybox) and the props drawn before the volume, and the environment only lights the volume
  /// (Documentation/VTKMapper.md). The command line and the scene file turn it on
  /// ("passes.composite.background", default true).
  vtkSetMacro(ShowBackground, bool);
  vtkGetMacro(ShowBackground, bool);
  vtkBooleanMacro(ShowBackground, bool);
  ///@}

  ///@{
  /// Attenuation between surfaces (eq 7). Constant: transmittance tau per unit distance, range
  /// (0, 1], default 0.99. Transfer function: sigma(s) = -ln(1 - min(alpha(s), 1 - 1e-7)) / d_u
  /// with alpha from ScalarOpacity and d_u = AttenuationUnitDistance (world units, default 1).
  vtkSetClampMacro(AttenuationMode, int, ATTENUATION_CONSTANT, ATTENUATION_TRANSFER_FUNCTION);
  vtkGetMacro(AttenuationMode, int);
  vtkSetClampMacro(Transmittance, double, 1e-300, 1.0);
  vtkGetMacro(Transmittance, double);
  vtkSetClampMacro(AttenuationUnitDistance, double, 1e-12, 1e12);
  vtkGetMacro(AttenuationUnitDistance, double);
  void SetScalarOpacity(vtkPiecewiseFunction* function);
  vtkPiecewiseFunction* GetScalarOpacity();
  ///@}

  ///@{
  /// Volume emission (the paper's future work, section 7): epsilon(s), RGB radiance emitted per
  /// unit world length, piecewise linear in the data value and held at its end points outside
  /// them; components >= 0, any magnitude. The emitted light is attenuated by the medium on its
  /// way to the eye, along the eye ray in front of the first hit and along the path through
  /// transmissive surfaces behind it (layer "emission", added to the composite). Default none
  /// (null, or a function that is 0 everywhere, leaves the step out).
  void SetEmission(vtkColorTransferFunction* function);
  vtkColorTransferFunction* GetEmission();
  /// Whether the emission function is set and positive somewhere.
  bool HasEmission();
  /// epsilon(s) for a data value (0 without an emission function).
  void EmissionAt(double scalar, double rgb[3]);
  ///@}

  ///@{
  /// Backlit translucency (section 7): eye rays continue through every transmissive surface
  /// behind the first hit, each filtering by its kt (and its compositing weight), refracting
  /// where its index of refraction is not 1, through the medium to the environment behind
  /// (layer "translucency", composited with the first surface's weight). Runs only where some
  /// surface transmits. Default off.
  vtkSetMacro(Translucency, bool);
  vtkGetMacro(Translucency, bool);
  vtkBooleanMacro(Translucency, bool);
  ///@}

  ///@{
  /// Progressive iterations of a render, at least 1. Default 1.
  vtkSetClampMacro(Iterations, int, 1, 1 << 24);
  vtkGetMacro(Iterations, int);
  ///@}

  ///@{
  /// Wall-clock budget in seconds; when > 0 iterations continue until it is spent (at least one
  /// runs), and Iterations is then ignored. Default 0 (off).
  vtkSetClampMacro(TimeBudget, double, 0.0, 1e9);
  vtkGetMacro(TimeBudget, double);
  ///@}

  ///@{
  /// Target for the composite's estimated RMS error (its per-pixel standard error, RMS over hit
  /// pixels, in radiance units): when > 0 a render stops as soon as the estimate reaches it,
  /// still bounded by Iterations or TimeBudget. The estimate is the variance's: it measures the
  /// noise, not the `paper` estimator's bias, and with a handful of samples per pixel it is low
  /// (pixels whose few samples agree show no variance), so set targets that need several
  /// iterations. Default 0 (off).
  vtkSetClampMacro(TargetError, double, 0.0, 1e30);
  vtkGetMacro(TargetError, double);
  ///@}

  ///@{
  /// Target for the same estimate as a fraction of the composite's mean over hit pixels (0.05:
  /// the noise is 5 % of the object's brightness), the figure that means the same on a dark scan
  /// and a bright one. With TargetError also set, a render stops when both are reached. Default 0
  /// (off).
  vtkSetClampMacro(TargetRelativeError, double, 0.0, 1e30);
  vtkGetMacro(TargetRelativeError, double);
  ///@}

  ///@{
  /// Worker threads of the CPU reference; 0 uses every core. Results do not depend on it.
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Bytes a render may take for its image (the reference's per-pixel hits, running moments and
  /// layers, about 800 bytes a pixel; the GPU's float targets, 400); a larger image is refused
  /// with its size. 0 (the default) for half of the physical memory. Range [0, 2^62].
  vtkSetClampMacro(MemoryLimit, vtkTypeInt64, 0, vtkTypeInt64(1) << 62);
  vtkGetMacro(MemoryLimit, vtkTypeInt64);
  ///@}

  ///@{
  /// How the processes of a controller share a render (Documentation/Distributed.md):
  /// SPLIT_SAMPLES (the default) has every rank hold the whole image and draw every N-th
  /// iteration, merged by moments; SPLIT_TILES gives rank r the rows r, r + N, r + 2N, ... with
  /// all of their samples (interleaved, so that each gets its share of the object), so each
  /// holds 1/N of the image's render state, and the root gathers the rows. Either gives the
  /// render of one process: exactly with adaptive sampling off (with it on, a rank's adaptive
  /// choices follow its own pixels' errors). Ignored in one process.
  vtkSetClampMacro(DistributedSplit, int, SPLIT_SAMPLES, SPLIT_TILES);
  vtkGetMacro(DistributedSplit, int);
  ///@}

  /// Copies every setting; the scalar opacity function is deep-copied, so the two objects can
  /// then be changed independently (e.g. the reference's settings handed to a GPU mapper).
  void DeepCopy(vtkMCVolumeRenderSettings* source);

  /// Extinction sigma(s) per unit world length for a data value, by the attenuation mode.
  double Extinction(double scalar);

  /// The scene-file name of a sampling strategy ("paper", "bsdf", "environment", "mis").
  static const char* StrategyName(int strategy);

  /// Checks every parameter; on failure names it in `why` and returns false.
  bool Validate(std::string& why);

  vtkMTimeType GetMTime() override;

protected:
  vtkMCVolumeRenderSettings();
  ~vtkMCVolumeRenderSettings() override;

  int Estimator = UNBIASED;
  int RandomDirections = DIRECTIONS_HASHED;
  int SamplingStrategy = STRATEGY_MIS;
  int LobeSampler = LOBE_SAMPLER_PHONG;
  int SamplingSequence = SEQUENCE_SOBOL;
  bool AdaptiveSampling = true;
  bool EnvironmentCompensation = true;
  double FireflyClamp = 0.0;
  double LobeThreshold = 0.1;
  double StepFactor = 0.5;
  int BisectionSteps = 6;
  unsigned int Seed = 0;
  int DiffuseSamples = 8;
  int SpecularSamples = 16;
  int AmbientOcclusionRays = 32;
  int AmbientOcclusionSteps = 10;
  double AmbientOcclusionStepSize = 2.0;
  int SubsurfaceMode = SUBSURFACE_ACCURATE;
  int SubsurfacePrimarySamples = 4;
  int SubsurfaceSecondarySamples = 4;
  int SubsurfaceLayers = 0;
  int CompositeWeight = WEIGHT_FRESNEL;
  bool ShowBackground = false;
  int AttenuationMode = ATTENUATION_CONSTANT;
  double Transmittance = 0.99;
  double AttenuationUnitDistance = 1.0;
  vtkSmartPointer<vtkPiecewiseFunction> ScalarOpacity;
  vtkSmartPointer<vtkColorTransferFunction> Emission;
  bool Translucency = false;
  int Iterations = 1;
  double TimeBudget = 0.0;
  double TargetError = 0.0;
  double TargetRelativeError = 0.0;
  int NumberOfThreads = 0;
  vtkTypeInt64 MemoryLimit = 0;
  int DistributedSplit = SPLIT_SAMPLES;

private:
  vtkMCVolumeRenderSettings(const vtkMCVolumeRenderSettings&) = delete;
  void operator=(const vtkMCVolumeRenderSettings&) = delete;
};

#endif
