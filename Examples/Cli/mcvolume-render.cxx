// mcvolume-render -- the command-line renderer. With no arguments it renders the built-in
// procedural scene (a noisy skin-and-bone phantom under the analytic sky) and writes
// mcvolume.exr (every layer) and mcvolume.png (the tone-mapped composite).
//
// Exit status: 0 success, 1 a render or output failure, 2 bad arguments or scene.
#include "mcvAdaptiveSampling.h"
#include "mcvInteract.h"
#include "mcvLayerStatistics.h"
#include "mcvLayerTable.h"
#include "mcvMPI.h"
#include "mcvOutputs.h"
#include "mcvResourceLimits.h"
#include "mcvScene.h"
#include "mcvSceneSnapshot.h"
#include "mcvVolumeGrid.h"
#include "mcvShading.h"

#include "vtkMCVolumeScene.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEXRReader.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeStudioEnvironmentSource.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <new>
#include <map>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
using mcvcli::Scene;
using mcvcli::SurfaceSpec;

int Fail(int code, const std::string& message)
{
  std::cerr << "mcvolume-render: error: " << message << "\n";
  return code;
}

// Collects the first VTK error an object reports, instead of printing it mid-render.
struct ErrorCatcher
{
  std::string Message;
  vtkNew<vtkCallbackCommand> Callback;
  vtkNew<vtkCallbackCommand> Silence;
  void Watch(vtkObject* object)
  {
    this->Callback->SetClientData(&this->Message);
    this->Callback->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* call)
      {
        auto* m = static_cast<std::string*>(client);
        if (m->empty() && call)
        {
          *m = mcv::ErrorEventMessage(static_cast<const char*>(call));
        }
      });
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
  }
  void Ignore(vtkObject* object) { object->AddObserver(vtkCommand::ErrorEvent, this->Silence); }
};

// A terminal progress bar, shown once a render has run for a second.
struct ProgressBar
{
  std::chrono::steady_clock::time_point Start = std::chrono::steady_clock::now();
  double LastDrawn = -1.0;
  bool Shown = false;
  bool Enabled = ::isatty(2) != 0;
  // A sequence is one bar: Done of Total frames finished, the current one's fraction on top.
  int Done = 0, Total = 1;
  static void Update(vtkObject*, unsigned long, void* client, void* call)
  {
    auto* self = static_cast<ProgressBar*>(client);
    const double fraction = (self->Done + *static_cast<double*>(call)) / self->Total;
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - self->Start).count();
    // Shown from one second on, redrawn at most ten times a second and at the end.
    if (!self->Enabled || (elapsed < 1.0 && !self->Shown) ||
      (elapsed - self->LastDrawn < 0.1 && fraction < 1.0))
    {
      return;
    }
    self->Shown = true;
    self->LastDrawn = elapsed;
    const int width = 40, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r[%s%s] %3d%% %6.1f s", std::string(filled, '#').c_str(),
      std::string(width - filled, ' ').c_str(), static_cast<int>(100 * fraction), elapsed);
    if (self->Total > 1)
    {
      std::fprintf(stderr, "  frame %d/%d", std::min(self->Done + 1, self->Total), self->Total);
    }
    std::fflush(stderr);
  }
  void Finish()
  {
    if (this->Shown)
    {
      std::fprintf(stderr, "\n");
    }
  }
};

// Opens the offscreen window the GPU mapper renders in, or says why there is none. The same
// window then serves the render: a second X connection right after closing one has failed under
// Xvfb, and VTK aborts the process when a connection fails. With an X-only VTK a missing DISPLAY
// is checked first for the same reason.
vtkSmartPointer<vtkRenderWindow> OpenGPUWindow(int width, int height, std::string& why)
{
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  if (std::string(window->GetClassName()) == "vtkXOpenGLRenderWindow" && !std::getenv("DISPLAY"))
  {
    why = "no X display (DISPLAY is unset)";
    return nullptr;
  }
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  window->Render();
  int major = 0, minor = 0;
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (gl)
  {
    gl->GetOpenGLVersion(major, minor);
  }
  if (major * 10 + minor < 32)
  {
    why = "no OpenGL 3.2 context could be created";
    return nullptr;
  }
  return window;
}

// A number flag as written: finite, nothing trailing (CLI11's own check lets NaN through).
const CLI::Validator Finite(
  [](std::string& text)
  {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    return end && *end == '\0' && !text.empty() && std::isfinite(v)
      ? std::string()
      : "must be a finite number, got '" + text + "'";
  },
  "FINITE");

// A path flag given an empty string (a shell variable that was never set) names no file: it is
// refused, not taken as the flag's absence.
const CLI::Validator Path([](std::string& text)
  { return text.empty() ? "needs a path, got an empty string" : ""; },
  "PATH");

// "16G", "512M", "2000000000": bytes, with an optional K, M, G or T suffix (powers of 1024).
bool ParseBytes(const std::string& text, std::int64_t& bytes)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!end || end == text.c_str() || !std::isfinite(v) || !(v > 0.0))
  {
    return false;
  }
  const std::string suffix = end;
  const double scale = suffix.empty() ? 1.0
    : suffix == "K"                   ? 1024.0
    : suffix == "M"                   ? 1048576.0
    : suffix == "G"                   ? 1073741824.0
    : suffix == "T"                   ? 1099511627776.0
                                      : -1.0;
  if (scale < 0.0 || v * scale >= 4.6e18)
  {
    return false;
  }
  bytes = static_cast<std::int64_t>(v * scale);
  return true;
}

bool WritePNG(vtkImageData* layers, const char* layer, const std::string& path, double exposure,
  std::string& why)
{
  vtkFloatArray* composite = vtkFloatArray::SafeDownCast(layers->GetPointData()->GetArray(layer));
  int dims[3];
  layers->GetDimensions(dims);
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], 1);
  vtkNew<vtkUnsignedCharArray> rgba;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(composite->GetNumberOfTuples());
  // Linear radiance times the exposure, clamped, then the sRGB transfer curve.
  auto encode = [&](float linear)
  {
    return static_cast<unsigned char>(
      std::lround(255.0f * mcv::mcvEncodeSRGB(linear * static_cast<float>(exposure))));
  };
  for (vtkIdType i = 0; i < composite->GetNumberOfTuples(); ++i)
  {
    float c[4];
    composite->GetTypedTuple(i, c);
    const unsigned char px[4] = { encode(c[0]), encode(c[1]), encode(c[2]),
      static_cast<unsigned char>(std::lround(255.0 * std::clamp(c[3], 0.0f, 1.0f))) };
    rgba->SetTypedTuple(i, px);
  }
  image->GetPointData()->SetScalars(rgba);
  vtkNew<vtkPNGWriter> writer;
  ErrorCatcher errors;
  errors.Watch(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !errors.Message.empty())
  {
    why = "cannot write '" + path + "'" + (errors.Message.empty() ? "" : ": " + errors.Message);
    return false;
  }
  return true;
}
// What the command line asks for; flags override the scene file.
struct Options
{
  std::string ScenePath, Input, Env, Renderer = "auto", Preset, Size, Estimator, MemoryLimitText;
  std::string Strategy, Sequence, Adaptive, LobeSampler, Compensation, March = "filtered",
                                                                       Crossings = "stepped";
  double FireflyClamp = -1.0;
  std::int64_t MemoryLimit = 0;
  std::string Output = "mcvolume.exr", Png = "mcvolume.png", ReportPath;
  std::vector<double> Isovalues;
  int Spp = 0, Threads = 0;
  long long Seed = -1;
  double TimeBudget = 0.0, TargetError = 0.0, TargetRelativeError = 0.0, Exposure = 1.0;
  std::string TargetErrorText;
  std::string Denoise; // "on", "off", or "" for the default (auto on the built-in scene, else off)
  // animation: --orbit N frames of a turn, --frames A:B of the sequence; Frame is the one rendered
  std::string Frames;
  int Orbit = 0, FirstFrame = 0, EndFrame = 0, Frame = -1;
  bool View = false;
  bool Explain = false, Quiet = false;
  // Under mpirun: the processes sharing the render, split by samples or by tiles (rows);
  // only the root prints and writes.
  mcv::RenderPartition Partition;
  bool Launched = false;
  std::string MPISplit = "samples";
};

// The sampling options (issue 9): strategy, sequence, adaptive sampling, lobe sampler, MIS
// compensation, firefly clamp.
void AddSamplingOptions(CLI::App& app, Options& o)
{
  app
    .add_option("--strategy", o.Strategy,
      "How lobes gather light: paper, bsdf, environment or mis (default; paper with "
      "--estimator paper)")
    ->check(CLI::IsMember({ "paper", "bsdf", "environment", "mis" }));
  app.add_option("--sequence", o.Sequence, "random or sobol (default)")
    ->check(CLI::IsMember({ "random", "sobol" }));
  app.add_option("--adaptive", o.Adaptive, "Adaptive sampling: on (default) or off")
    ->check(CLI::IsMember({ "on", "off" }));
  app.add_option("--lobe-sampler", o.LobeSampler, "Phong lobes by focus (the paper's) or phong")
    ->check(CLI::IsMember({ "focus", "phong" }));
  app
    .add_option("--env-compensation", o.Compensation,
      "MIS compensation of the environment distribution: on (default) or off")
    ->check(CLI::IsMember({ "on", "off" }));
  app
    .add_option("--firefly-clamp", o.FireflyClamp,
      "Largest contribution of one light sample (biased; 0, the default, is off)")
    ->check(Finite & CLI::Range(0.0, 1e30));
}

// The stopping rule when none is given.
constexpr double kDefaultRelativeError = 0.05, kDefaultTimeBudget = 30.0;

// "0.01" (radiance) or "5%" (of the composite's mean over the object's pixels).
bool ParseTargetError(const std::string& text, Options& o)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  const bool percent = end && *end == '%' && end[1] == '\0';
  if (end == text.c_str() || !(percent || *end == '\0') || !std::isfinite(value) || value <= 0.0)
  {
    return false;
  }
  (percent ? o.TargetRelativeError : o.TargetError) = percent ? value / 100.0 : value;
  return true;
}

// Animations and the viewer: what is rendered besides one still.
void AddSequenceOptions(CLI::App& app, Options& o)
{
  app
    .add_option(
      "--orbit", o.Orbit, "Render a turntable: N frames of a full turn about the focal point")
    ->check(CLI::Range(1, 1000000));
  app.add_option("--frames", o.Frames,
    "Frames A:B (A to B - 1; A: or :B) of the scene's animation or the orbit, to spread a "
    "sequence over processes");
  app.add_flag("--view", o.View,
    "Open the progressive viewer on the scene instead (the GPU mapper in a window; refines while "
    "idle, restarts when the camera moves)");
}

// What is written: the EXR, the PNG, the report, and the denoised layers.
void AddOutputOptions(CLI::App& app, Options& o)
{
  app
    .add_option("--denoise", o.Denoise,
      "Add composite.denoised and beauty.denoised (Open Image Denoise) and make the PNG from them: "
      "on or off (default: on for the built-in scene where OIDN is installed, else off)")
    ->check(CLI::IsMember({ "on", "off" }));
  app.add_option("--output", o.Output, "OpenEXR file with every layer")->check(Path);
  app.add_option("--png", o.Png, "Tone-mapped composite (PNG); 'none' to skip")->check(Path);
  app.add_option("--exposure", o.Exposure, "Exposure of the PNG")
    ->check(Finite & CLI::Range(0.0, 1e9));
  app
    .add_option(
      "--report", o.ReportPath, "JSON report: plan, samples and time per pass, error estimates")
    ->check(Path);
}

// Which renderer, and how the GPU's march reads the field and finds crossings.
void AddRendererOptions(CLI::App& app, Options& o)
{
  app.add_option("--renderer", o.Renderer, "auto, reference or gpu")
    ->check(CLI::IsMember({ "auto", "reference", "gpu" }));
  app
    .add_option("--march", o.March,
      "GPU march: filtered (default; the texture unit's filter, exact refinement) or exact")
    ->check(CLI::IsMember({ "filtered", "exact" }));
  app
    .add_option("--crossings", o.Crossings,
      "GPU crossings: stepped (default; the paper's march, which steps over pairs of crossings "
      "closer than a step) or exact (every crossing the reference finds; slower)")
    ->check(CLI::IsMember({ "exact", "stepped" }));
}

// -1 to go on, else the exit status (help, or 2 for bad arguments).
int ParseArguments(int argc, char** argv, Options& o)
{
  CLI::App app{ "mcvolume-render: Monte-Carlo volume raycasting of isosurfaces (Rezk-Salama), "
                "rendering the paper's layers to one OpenEXR file." };
  app.add_option("--scene", o.ScenePath, "Scene description (JSON; keys in the README)")
    ->check(Path);
  app.add_option("--input", o.Input, "Volume file (.mhd .mha .nrrd .nhdr .vti) or phantom:NAME")
    ->check(Path);
  app.add_option("--iso", o.Isovalues, "Isovalue(s); replaces the scene's surface values")
    ->check(Finite)
    ->expected(1, 4);
  app
    .add_option("--env", o.Env,
      "Environment: an .hdr/.exr file, a cube-map folder, 'sky', 'studio' or 'color:R,G,B'")
    ->check(Path);
  AddRendererOptions(app, o);
  app.add_option("--preset", o.Preset, "preview or final (the paper's Table 1)")
    ->check(CLI::IsMember({ "preview", "final" }));
  app.add_option("--spp", o.Spp, "Progressive iterations, each adding the preset's samples")
    ->check(CLI::Range(1, 1 << 24));
  app.add_option("--time-budget", o.TimeBudget, "Render until this many seconds are spent")
    ->check(Finite & CLI::Range(0.0, 1e9));
  app.add_option("--target-error", o.TargetErrorText,
    "Stop once the composite's estimated RMS error (from the variance) reaches this: a "
    "radiance, or a percentage of the object's mean (5%); needs --time-budget or --spp as the "
    "bound");
  app.add_option("--size", o.Size, "Image size WxH");
  app.add_option("--seed", o.Seed, "Random seed")->check(CLI::Range(0LL, 2147483647LL));
  app.add_option("--estimator", o.Estimator, "paper or unbiased")
    ->check(CLI::IsMember({ "paper", "unbiased" }));
  AddSamplingOptions(app, o);
  AddOutputOptions(app, o);
  app.add_flag(
    "--explain", o.Explain, "Print the render plan (what runs, what is left out, why) and exit");
  app.add_option("--threads", o.Threads, "Worker threads (0: all cores)")
    ->check(CLI::Range(0, 4096));
  app
    .add_option("--mpi-split", o.MPISplit,
      "Under mpirun, how the ranks share the image: samples (each renders every N-th iteration "
      "of the whole image; default) or tiles (each renders every N-th row, holding 1/N of it)")
    ->check(CLI::IsMember({ "samples", "tiles" }));
  app.add_flag("--quiet", o.Quiet, "No progress bar or summary");
  AddSequenceOptions(app, o);
  app.add_option("--memory-limit", o.MemoryLimitText,
    "Memory a volume, a map or an image may take: bytes, or with K, M, G or T (default: half of "
    "the physical memory)");
  // A flag given twice takes its last value, so a wrapper's defaults can be overridden.
  for (CLI::Option* option : app.get_options())
  {
    option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }
  app.get_option("--iso")->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    if (e.get_exit_code() == 0)
    {
      return app.exit(e); // --help
    }
    std::cerr << "mcvolume-render: error: " << e.what() << " (see --help)\n";
    return 2;
  }
  if (!o.TargetErrorText.empty() && !ParseTargetError(o.TargetErrorText, o))
  {
    std::cerr << "mcvolume-render: error: --target-error must be a positive number or percentage "
                 "such as 0.01 or 5%, got '"
              << o.TargetErrorText << "'\n";
    return 2;
  }
  if (!o.MemoryLimitText.empty() && !ParseBytes(o.MemoryLimitText, o.MemoryLimit))
  {
    std::cerr << "mcvolume-render: error: --memory-limit must be a positive size such as 16G, got '"
              << o.MemoryLimitText << "'\n";
    return 2;
  }
  return -1;
}

// The scene file, its relative paths resolved against its folder.
bool ReadSceneFile(const std::string& path, Scene& scene, std::string& why)
{
  std::ifstream file(path);
  if (!file)
  {
    why = "cannot open scene file '" + path + "'";
    return false;
  }
  nlohmann::json document;
  try
  {
    file >> document;
  }
  catch (const nlohmann::json::exception& e)
  {
    why = "scene file '" + path + "' is not valid JSON: " + e.what();
    return false;
  }
  if (!mcvcli::ParseScene(document, scene, why))
  {
    why = path + ": " + why;
    return false;
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (std::string* p : { &scene.VolumePath, &scene.EnvironmentPath })
  {
    if (!p->empty() && std::filesystem::path(*p).is_relative())
    {
      *p = (folder / *p).lexically_normal().string();
    }
  }
  return true;
}

bool OverrideInput(const std::string& input, Scene& scene, std::string& why)
{
  if (input.rfind("phantom:", 0) != 0)
  {
    scene.VolumePath = input;
    return true;
  }
  scene.VolumePath.clear();
  scene.Phantom = input.substr(8);
  vtkNew<vtkMCVolumePhantomSource> probe;
  if (!probe->SetPhantomByName(scene.Phantom.c_str()) || scene.Phantom == "uniform")
  {
    why = "unknown phantom '" + scene.Phantom +
      "' (sphere, skin-and-bone, trilinear, plane, corner, trabecular)";
    return false;
  }
  return true;
}

bool OverrideEnvironment(const std::string& env, Scene& scene, std::string& why)
{
  if (env == "sky" || env == "studio")
  {
    scene.EnvironmentKind = env;
  }
  else if (env.rfind("color:", 0) == 0)
  {
    // Three finite non-negative numbers separated by commas, nothing else.
    const std::string text = env.substr(6);
    const char* at = text.c_str();
    for (int c = 0; c < 3; ++c)
    {
      char* end = nullptr;
      const double v = std::strtod(at, &end);
      const char expected = c < 2 ? ',' : '\0';
      if (end == at || !std::isfinite(v) || v < 0.0 || *end != expected)
      {
        why = "--env color:R,G,B needs three finite non-negative numbers, got 'color:" + text + "'";
        return false;
      }
      scene.EnvironmentColor[c] = v;
      at = end + 1;
    }
    scene.EnvironmentKind = "color";
  }
  else
  {
    scene.EnvironmentKind = "file";
    scene.EnvironmentPath = env;
  }
  return true;
}

std::vector<std::string> Outputs(const Options& o)
{
  std::vector<std::string> outputs = { o.Output };
  if (o.Png != "none")
  {
    outputs.push_back(o.Png);
  }
  if (!o.ReportPath.empty())
  {
    outputs.push_back(o.ReportPath);
  }
  return outputs;
}

// --orbit and --frames on top of the scene's animation: the frames to render, [FirstFrame,
// EndFrame).
bool ResolveFrames(Options& o, Scene& scene, std::string& why)
{
  if (o.Orbit > 0)
  {
    scene.Frames = o.Orbit;
    scene.OrbitDegrees = 360.0;
    scene.Keyframes.clear();
  }
  if (!o.Frames.empty() && scene.Frames == 0)
  {
    why = "--frames needs an animation: 'animation' in the scene, or --orbit N";
    return false;
  }
  o.FirstFrame = 0;
  o.EndFrame = scene.Frames;
  if (!o.Frames.empty() &&
    !mcvcli::ParseFrameRange(o.Frames, scene.Frames, o.FirstFrame, o.EndFrame))
  {
    why = "--frames must be A:B with 0 <= A < B <= " + std::to_string(scene.Frames) +
      " (the animation's frames), got '" + o.Frames + "'";
    return false;
  }
  return true;
}

// The options of frame f: its outputs NAME.ffff.EXT.
Options FrameOptions(const Options& o, int f)
{
  Options frame = o;
  frame.Frame = f;
  frame.Output = mcvcli::FramePath(o.Output, f);
  frame.Png = o.Png == "none" ? o.Png : mcvcli::FramePath(o.Png, f);
  frame.ReportPath = o.ReportPath.empty() ? o.ReportPath : mcvcli::FramePath(o.ReportPath, f);
  return frame;
}

// The scene file with the flags on top, and the outputs checked safe, before any work.
bool LoadScene(Options& o, Scene& scene, std::string& why)
{
  if ((!o.ScenePath.empty() && !ReadSceneFile(o.ScenePath, scene, why)) ||
    (!o.Input.empty() && !OverrideInput(o.Input, scene, why)) ||
    (!o.Env.empty() && !OverrideEnvironment(o.Env, scene, why)))
  {
    return false;
  }
  scene.Preset = o.Preset.empty() ? scene.Preset : o.Preset;
  scene.Estimator = o.Estimator.empty() ? scene.Estimator : o.Estimator;
  scene.Strategy = o.Strategy.empty() ? scene.Strategy : o.Strategy;
  scene.Sequence = o.Sequence.empty() ? scene.Sequence : o.Sequence;
  scene.Adaptive = o.Adaptive.empty() ? scene.Adaptive : o.Adaptive == "on";
  scene.LobeSampler = o.LobeSampler.empty() ? scene.LobeSampler : o.LobeSampler;
  scene.EnvironmentCompensation =
    o.Compensation.empty() ? scene.EnvironmentCompensation : o.Compensation == "on";
  scene.FireflyClamp = o.FireflyClamp >= 0.0 ? o.FireflyClamp : scene.FireflyClamp;
  mcvcli::FinishSampling(scene);
  scene.Seed = o.Seed >= 0 ? static_cast<unsigned>(o.Seed) : scene.Seed;
  scene.Iterations = o.Spp > 0 ? o.Spp : scene.Iterations;
  if (!o.TargetErrorText.empty() && o.TimeBudget <= 0.0 && o.Spp <= 0)
  {
    why = "--target-error needs a bound: give --time-budget S or --spp N as well";
    return false;
  }
  if (o.TargetErrorText.empty() && o.TimeBudget <= 0.0 && o.Spp <= 0 && !scene.IterationsGiven)
  {
    // No stopping rule given: render until the noise is 5 % of the object's brightness, a picture
    // that looks finished, but never much longer than the main job's 10 s.
    o.TargetRelativeError = kDefaultRelativeError;
    o.TimeBudget = kDefaultTimeBudget;
  }
  if (!o.Size.empty() && !mcvcli::ParseSize(o.Size, scene.Width, scene.Height))
  {
    why = "--size must be WxH with each side in [1, 16384], got '" + o.Size + "'";
    return false;
  }
  if (!ResolveFrames(o, scene, why))
  {
    return false;
  }
  // Every frame's outputs are checked before the first is rendered.
  const std::vector<std::string> inputs = { o.ScenePath, scene.VolumePath, scene.EnvironmentPath };
  if (scene.Frames == 0)
  {
    return mcvcli::CheckOutputs(Outputs(o), inputs, why);
  }
  for (int f = o.FirstFrame; f < o.EndFrame; ++f)
  {
    if (!mcvcli::CheckOutputs(Outputs(FrameOptions(o, f)), inputs, why))
    {
      return false;
    }
  }
  return true;
}

// The scan (its data file checked against the outputs too), or the phantom within the memory limit.
bool LoadVolume(const Scene& scene, const Options& o, vtkSmartPointer<vtkImageData>& volume,
  std::string& name, std::string& why)
{
  if (!scene.VolumePath.empty())
  {
    vtkNew<vtkMCVolumeScanReader> reader;
    reader->SetFileName(scene.VolumePath.c_str());
    reader->SetMemoryLimit(o.MemoryLimit);
    if (!reader->Read() || !mcvcli::CheckOutputs(Outputs(o), { reader->GetDataFile() }, why))
    {
      why = why.empty() ? reader->GetErrorMessage() : why;
      return false;
    }
    volume = reader->GetOutput();
    name = scene.VolumePath;
    // The model's checks of the volume (DESIGN 1.1) before the camera frames it: a singular
    // matrix or a single slice is named as such, not as a camera problem.
    mcv::VolumeGrid grid;
    if (!grid.Check(volume, nullptr, why))
    {
      why = "Input volume: " + why;
      return false;
    }
    return true;
  }
  const std::array<int, 3>& d = scene.PhantomDimensions;
  if (!mcv::WithinMemoryLimit(12.0 * d[0] * d[1] * d[2], o.MemoryLimit,
        "the phantom of " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
          std::to_string(d[2]) + " voxels",
        "raise it with --memory-limit", why))
  {
    return false;
  }
  vtkNew<vtkMCVolumePhantomSource> phantom;
  phantom->SetPhantomByName(scene.Phantom.c_str());
  phantom->SetDimensions(scene.PhantomDimensions.data());
  phantom->SetSpacing(scene.PhantomSpacing.data());
  phantom->Update();
  volume = phantom->GetOutput();
  name = "phantom:" + scene.Phantom;
  return true;
}

vtkSmartPointer<vtkMCVolumeIsosurface> MakeSurface(const SurfaceSpec& s)
{
  auto iso = vtkSmartPointer<vtkMCVolumeIsosurface>::New();
  iso->SetValue(s.Value);
  iso->SetDiffuse(s.Kd.data());
  iso->SetSpecular(s.Ks.data());
  iso->SetTransmission(s.Kt.data());
  iso->SetSpecularExponent(s.S);
  iso->SetTransmissionExponent(s.Q);
  iso->SetIndexOfRefraction(s.Ior);
  iso->SetFresnelF0(s.F0);
  iso->SetOpacity(s.Opacity);
  iso->SetSpecularExponentGradientScale(s.SGradientScale);
  return iso;
}

vtkSmartPointer<vtkMCVolumeIsosurface> MakePreset(int preset, double value)
{
  auto iso = vtkSmartPointer<vtkMCVolumeIsosurface>::New();
  iso->ApplyPreset(preset);
  iso->SetValue(value);
  return iso;
}

// The scene's surfaces; --iso replaces their values, taking the scene's materials where it has
// them, else skin for the outer of several surfaces and bone for the others. Without any, the
// phantom's own (skin 500 + bone 1500 on the built-in scene).
bool AddSurfaces(const Scene& scene, const Options& o, vtkMCVolumeScene* out, std::string& why)
{
  const int skin = vtkMCVolumeIsosurface::PRESET_SKIN, bone = vtkMCVolumeIsosurface::PRESET_BONE;
  const size_t count = o.Isovalues.empty() ? scene.Surfaces.size() : o.Isovalues.size();
  if (count > 4)
  {
    why = "at most 4 isosurfaces, got " + std::to_string(count);
    return false;
  }
  for (size_t k = 0; k < count; ++k)
  {
    const bool fromScene = k < scene.Surfaces.size();
    auto iso = fromScene
      ? MakeSurface(scene.Surfaces[k])
      : MakePreset(
          vtkMCVolumeIsosurface::DefaultPreset(static_cast<int>(k), static_cast<int>(count)), 0.0);
    iso->SetValue(o.Isovalues.empty() ? scene.Surfaces[k].Value : o.Isovalues[k]);
    out->AddIsosurface(iso);
  }
  if (count > 0)
  {
    return true;
  }
  if (!scene.VolumePath.empty())
  {
    why = "no isosurfaces: give --iso VALUE or 'isosurfaces' in the scene";
    return false;
  }
  if (scene.Phantom == "skin-and-bone")
  {
    out->AddIsosurface(MakePreset(skin, 500.0));
    out->AddIsosurface(MakePreset(bone, 1500.0));
  }
  else
  {
    out->AddIsosurface(MakePreset(bone, scene.Phantom == "sphere" ? 500.0 : 0.0));
  }
  return true;
}

void ApplySettings(const Scene& scene, const Options& o, vtkMCVolumeRenderSettings* settings)
{
  using S = vtkMCVolumeRenderSettings;
  settings->ApplyPreset(scene.Preset == "final" ? S::PRESET_FINAL : S::PRESET_PREVIEW);
  auto set = [settings](int value, void (S::*setter)(int))
  {
    if (value >= 0)
    {
      (settings->*setter)(value);
    }
  };
  set(scene.Diffuse, &S::SetDiffuseSamples);
  set(scene.Specular, &S::SetSpecularSamples);
  set(scene.AORays, &S::SetAmbientOcclusionRays);
  set(scene.AOSteps, &S::SetAmbientOcclusionSteps);
  set(scene.SSSPrimary, &S::SetSubsurfacePrimarySamples);
  set(scene.SSSSecondary, &S::SetSubsurfaceSecondarySamples);
  settings->SetAmbientOcclusionStepSize(scene.AOStep);
  settings->SetSubsurfaceMode(
    scene.SSSMode == "fast" ? S::SUBSURFACE_FAST : S::SUBSURFACE_ACCURATE);
  settings->SetCompositeWeight(
    scene.CompositeWeight == "opacity" ? S::WEIGHT_OPACITY : S::WEIGHT_FRESNEL);
  settings->SetShowBackground(scene.Background);
  settings->SetTranslucency(scene.Translucency);
  settings->SetSubsurfaceLayers(scene.SSSLayers);
  settings->SetRandomDirections(
    scene.Directions == "table" ? S::DIRECTIONS_TABLE : S::DIRECTIONS_HASHED);
  settings->SetEstimator(scene.Estimator == "paper" ? S::PAPER : S::UNBIASED);
  static const std::map<std::string, int> strategies = { { "paper", S::STRATEGY_PAPER },
    { "bsdf", S::STRATEGY_BSDF }, { "environment", S::STRATEGY_ENVIRONMENT },
    { "mis", S::STRATEGY_MIS } };
  settings->SetSamplingStrategy(strategies.at(scene.Strategy));
  settings->SetSamplingSequence(
    scene.Sequence == "random" ? S::SEQUENCE_RANDOM : S::SEQUENCE_SOBOL);
  settings->SetAdaptiveSampling(scene.Adaptive);
  settings->SetLobeSampler(
    scene.LobeSampler == "focus" ? S::LOBE_SAMPLER_FOCUS : S::LOBE_SAMPLER_PHONG);
  settings->SetEnvironmentCompensation(scene.EnvironmentCompensation);
  settings->SetFireflyClamp(scene.FireflyClamp);
  settings->SetLobeThreshold(scene.LobeThreshold);
  settings->SetStepFactor(scene.StepFactor);
  settings->SetBisectionSteps(scene.Bisection);
  settings->SetSeed(scene.Seed);
  settings->SetIterations(scene.Iterations);
  settings->SetTimeBudget(o.TimeBudget);
  settings->SetTargetError(o.TargetError);
  settings->SetTargetRelativeError(o.TargetRelativeError);
  settings->SetNumberOfThreads(o.Threads);
  settings->SetDistributedSplit(o.MPISplit == "tiles" ? S::SPLIT_TILES : S::SPLIT_SAMPLES);
  settings->SetMemoryLimit(o.MemoryLimit);
  settings->SetTransmittance(scene.Tau);
  settings->SetAttenuationUnitDistance(scene.UnitDistance);
  if (scene.AttenuationFromOpacity)
  {
    vtkNew<vtkPiecewiseFunction> opacity;
    for (const auto& p : scene.OpacityPoints)
    {
      opacity->AddPoint(p.first, p.second);
    }
    settings->SetScalarOpacity(opacity);
    settings->SetAttenuationMode(S::ATTENUATION_TRANSFER_FUNCTION);
  }
  if (!scene.EmissionPoints.empty())
  {
    vtkNew<vtkColorTransferFunction> emission;
    for (const auto& p : scene.EmissionPoints)
    {
      emission->AddRGBPoint(p[0], p[1], p[2], p[3]);
    }
    settings->SetEmission(emission);
  }
}

bool LoadEnvironment(const Scene& scene, std::int64_t memoryLimit,
  vtkMCVolumeEnvironment* environment, std::string& why)
{
  if (scene.EnvironmentKind == "color")
  {
    environment->SetConstantColor(
      scene.EnvironmentColor[0], scene.EnvironmentColor[1], scene.EnvironmentColor[2]);
  }
  else if (scene.EnvironmentKind == "studio")
  {
    vtkNew<vtkMCVolumeStudioEnvironmentSource> studio;
    studio->Update();
    environment->SetEquirectangularMap(studio->GetOutput());
  }
  else if (scene.EnvironmentKind == "file")
  {
    vtkNew<vtkMCVolumeEnvironmentReader> reader;
    reader->SetFileName(scene.EnvironmentPath.c_str());
    reader->SetMemoryLimit(memoryLimit);
    if (!reader->Load(environment))
    {
      why = reader->GetErrorMessage();
      return false;
    }
  }
  environment->SetRotation(scene.EnvironmentRotation);
  environment->SetIntensity(scene.EnvironmentIntensity);
  return true;
}

// The library's framing of the volume, then whatever the scene fixes of the camera.
void PlaceCamera(const Scene& scene, vtkImageData* volume, vtkMCVolumeScene* out)
{
  vtkCamera* camera = out->GetCamera();
  camera->SetViewAngle(scene.ViewAngle);
  double bounds[6];
  volume->GetBounds(bounds);
  out->FrameBounds(bounds);
  if (scene.HasFocalPoint)
  {
    // Framed around the given focal point: the same offset from it.
    const double* f = camera->GetFocalPoint();
    const double* p = camera->GetPosition();
    const double offset[3] = { p[0] - f[0], p[1] - f[1], p[2] - f[2] };
    camera->SetFocalPoint(scene.FocalPoint.data());
    camera->SetPosition(scene.FocalPoint[0] + offset[0], scene.FocalPoint[1] + offset[1],
      scene.FocalPoint[2] + offset[2]);
  }
  if (scene.HasPosition)
  {
    camera->SetPosition(scene.Position.data());
  }
  camera->SetViewUp(scene.ViewUp.data());
  if (scene.ParallelScale > 0.0)
  {
    camera->ParallelProjectionOn();
    camera->SetParallelScale(scene.ParallelScale);
  }
}

vtkSmartPointer<vtkMCVolumeScene> BuildScene(
  const Scene& scene, const Options& o, vtkImageData* volume, std::string& why)
{
  auto out = vtkSmartPointer<vtkMCVolumeScene>::New();
  if (!AddSurfaces(scene, o, out, why) ||
    !LoadEnvironment(scene, o.MemoryLimit, out->GetEnvironment(), why))
  {
    return nullptr;
  }
  ApplySettings(scene, o, out->GetSettings());
  // The image's memory is refused here, before either renderer starts: a GPU render would open a
  // window of the image's size first (OpenGL out-of-memory errors and a minute's wait at 16384²).
  if (!mcv::CheckImageMemory(out->GetSettings(), scene.Width, scene.Height, why))
  {
    return nullptr;
  }
  PlaceCamera(scene, volume, out);
  out->SetImageSize(scene.Width, scene.Height);
  return out;
}

// One render by either backend: its layers and its statistics.
struct Rendered
{
  vtkSmartPointer<vtkImageData> Layers;
  vtkSmartPointer<vtkMCVolumeRenderStatistics> Statistics;
  long ActiveBricks = -1, Bricks = -1;
  double DenoiseSeconds = -1.0; // >= 0 once denoised
  vtkCamera* Camera = nullptr;  // the scene's, as rendered
};

// mcvolume-denoise's exit status when Open Image Denoise cannot be loaded.
constexpr int kDenoiserUnavailable = 3;

// mcvolume-denoise beside this executable (the build's bin/ or the install's), "" when absent.
std::string DenoiserPath()
{
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const auto tool = exe.parent_path() / "mcvolume-denoise";
  return !error && std::filesystem::exists(tool, error) ? tool.string() : std::string();
}

// Runs a program (no shell), its output on ours or, when quiet, nowhere; its exit status, or -1
// when it could not be started or died by a signal.
int RunProgram(const std::vector<std::string>& arguments, bool quiet)
{
  std::vector<char*> argv;
  argv.reserve(arguments.size() + 1);
  for (const std::string& a : arguments)
  {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child == 0)
  {
    if (quiet)
    {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (child < 0 || ::waitpid(child, &status, 0) != child || !WIFEXITED(status))
  {
    return -1;
  }
  return WEXITSTATUS(status);
}

// The denoiser this render runs, "" for none: --denoise on needs it (an error names what is
// missing); by default only the built-in scene is denoised, where OIDN is installed.
bool ResolveDenoiser(const Options& o, std::string& denoiser, std::string& why)
{
  const bool builtIn = o.ScenePath.empty() && o.Input.empty();
  if (!(o.Denoise == "on" || (o.Denoise.empty() && builtIn)))
  {
    return true;
  }
  denoiser = DenoiserPath();
  if (o.Denoise.empty())
  {
    return true; // by default the denoiser itself says after the render whether OIDN is there
  }
  // Asked for: checked before any work, so a render is not spent on a failure.
  if (denoiser.empty() || RunProgram({ denoiser, "--check" }, true) != 0)
  {
    why = denoiser.empty()
      ? "--denoise on: no mcvolume-denoise beside mcvolume-render (a build without Python)"
      : "--denoise on: Open Image Denoise is not installed (scripts/setup.sh installs pyoidn in "
        ".venv; or set MCVOLUME_PYTHON to a Python that has it)";
    return false;
  }
  return true;
}

// Runs the denoiser on the staged EXR in place (it adds its layers); `shown` becomes the layers
// read back with them. By default (no --denoise) a missing OIDN leaves the render as it is.
bool DenoiseStaged(Rendered& r, const Options& o, const std::string& denoiser,
  const std::string& exrPath, vtkSmartPointer<vtkImageData>& shown, std::string& why)
{
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> command = { denoiser, exrPath, exrPath };
  if (o.Denoise.empty())
  {
    command.insert(command.begin() + 1, "--if-available");
  }
  const int status = RunProgram(command, false);
  if (status == kDenoiserUnavailable && o.Denoise.empty())
  {
    return true;
  }
  vtkNew<vtkMCVolumeEXRReader> reader;
  reader->SetFileName(exrPath.c_str());
  reader->Update();
  if (status != 0 || *reader->GetErrorMessage())
  {
    why = "denoising failed (mcvolume-denoise exit status " + std::to_string(status) + ")";
    return false;
  }
  r.DenoiseSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  shown = reader->GetOutput();
  return true;
}

bool RenderOnGPU(vtkRenderWindow* window, vtkImageData* volume, vtkMCVolumeScene* scene,
  const Options& o, Rendered& out, std::string& why)
{
  vtkNew<vtkRenderer> viewport;
  window->AddRenderer(viewport);
  viewport->SetActiveCamera(scene->GetCamera());
  window->Render();
  auto mapper = vtkSmartPointer<vtkMCVolumeMapper>::New();
  ErrorCatcher errors;
  errors.Watch(mapper);
  mapper->SetInputData(volume);
  mapper->SetScene(scene);
  mapper->SetFilteredMarching(o.March == "filtered");
  mapper->SetExactCrossings(o.Crossings == "exact");
  mapper->SetController(o.Partition.Controller);
  if (o.Explain)
  {
    why = mapper->ExplainPlan();
    return !why.empty() || (why = errors.Message, false);
  }
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  // 0: the settings' iterations, time budget and target error decide, as for the reference.
  if (!mapper->RenderLayers(viewport, actor, 0))
  {
    why = errors.Message.empty() ? "the GPU render failed" : errors.Message;
    return false;
  }
  out.Layers = mapper->GetLayers();
  out.Statistics = mapper->GetStatistics();
  window->RemoveRenderer(viewport);
  return true;
}

bool RenderOnReference(vtkImageData* volume, vtkMCVolumeScene* scene, const Options& o,
  bool explain, ProgressBar* progress, Rendered& out, std::string& why)
{
  auto render = vtkSmartPointer<vtkMCVolumeReferenceRenderer>::New();
  render->SetController(o.Partition.Controller);
  ErrorCatcher errors;
  errors.Watch(render);
  errors.Ignore(render->GetExecutive());
  render->SetInputData(volume);
  render->SetScene(scene);
  if (explain)
  {
    why = render->ExplainPlan();
    return !why.empty() || (why = errors.Message, false);
  }
  vtkNew<vtkCallbackCommand> progressCallback;
  progressCallback->SetCallback(&ProgressBar::Update);
  progressCallback->SetClientData(progress);
  if (progress)
  {
    render->AddObserver(vtkCommand::ProgressEvent, progressCallback);
  }
  render->Update();
  if (!errors.Message.empty())
  {
    why = errors.Message;
    return false;
  }
  out.Layers = render->GetOutput();
  out.Statistics = render->GetStatistics();
  out.ActiveBricks = render->GetActiveBrickCount();
  out.Bricks = render->GetBrickCount();
  return true;
}

// Where the camera was (a frame of an animation is placed by its path).
nlohmann::json CameraReport(vtkCamera* camera)
{
  const double* p = camera->GetPosition();
  const double* f = camera->GetFocalPoint();
  const double* u = camera->GetViewUp();
  return { { "position", { p[0], p[1], p[2] } }, { "focal_point", { f[0], f[1], f[2] } },
    { "view_up", { u[0], u[1], u[2] } } };
}

// Seconds and samples per pixel of every pass.
nlohmann::json PassesReport(const Rendered& r)
{
  vtkMCVolumeRenderStatistics* stats = r.Statistics;
  nlohmann::json passes;
  for (int pass = 0; pass < mcv::kPassCount; ++pass)
  {
    const char* name = mcv::PassName(static_cast<mcv::Pass>(pass));
    passes[name] = { { "seconds", stats->GetPassTime(name) } };
  }
  auto samples = [&](mcv::Layer layer)
  {
    vtkDataArray* count = r.Layers->GetFieldData()->GetArray(mcv::SamplesName(layer).c_str());
    return count ? count->GetTuple1(0) : 0.0;
  };
  const char* beauty = mcv::PassName(mcv::Pass::Beauty);
  passes[beauty]["diffuse_samples_per_pixel"] = samples(mcv::Layer::BeautyDiffuse);
  passes[beauty]["specular_samples_per_pixel"] = samples(mcv::Layer::BeautySpecular);
  passes[mcv::PassName(mcv::Pass::AmbientOcclusion)]["samples_per_pixel"] =
    samples(mcv::Layer::AmbientOcclusion);
  passes[mcv::PassName(mcv::Pass::Subsurface)]["samples_per_pixel"] =
    samples(mcv::Layer::Subsurface);
  return passes;
}

// The estimated RMS error of every Monte-Carlo layer, and the composite's relative to its mean.
void ErrorReport(const Rendered& r, nlohmann::json& report)
{
  nlohmann::json errors = nlohmann::json::object();
  for (const mcv::LayerInfo& info : mcv::Layers())
  {
    const double e = r.Statistics->GetEstimatedRMSError(info.Name);
    if (e >= 0.0 && (info.CountsSamples || info.Id == mcv::Layer::Composite))
    {
      errors[info.Name] = e;
    }
  }
  const char* composite = mcv::Name(mcv::Layer::Composite);
  if (!errors.contains(composite))
  {
    errors[composite] = 0.0;
  }
  report["estimated_rms_error"] = errors;
  const double mean = mcv::HitMean(r.Layers, composite);
  if (mean > 0.0)
  {
    // The figure --target-error P% compares with: the error as a fraction of the object's mean.
    report["estimated_relative_error"] = errors[composite].get<double>() / mean;
  }
}

nlohmann::json Report(const Rendered& r, const Scene& scene, const Options& o,
  const std::string& volumeName, vtkImageData* volume)
{
  vtkMCVolumeRenderStatistics* stats = r.Statistics;
  nlohmann::json report;
  report["renderer"] = stats->GetRenderer();
  report["volume"] = volumeName;
  report["image"] = { { "width", scene.Width }, { "height", scene.Height } };
  if (r.Camera)
  {
    report["camera"] = CameraReport(r.Camera);
  }
  report["estimator"] = scene.Estimator;
  report["sampling"] = { { "strategy", scene.Strategy }, { "sequence", scene.Sequence },
    { "adaptive", scene.Adaptive }, { "lobe_sampler", scene.LobeSampler },
    { "environment_compensation", scene.EnvironmentCompensation },
    { "firefly_clamp", scene.FireflyClamp } };
  report["preset"] = scene.Preset;
  if (o.Frame >= 0)
  {
    report["frame"] = o.Frame;
  }
  report["iterations"] = stats->GetIterations();
  report["stopped_by"] = stats->GetStopReason();
  if (o.TargetError > 0.0)
  {
    report["target_error"] = o.TargetError;
  }
  if (o.TargetRelativeError > 0.0)
  {
    report["target_relative_error"] = o.TargetRelativeError;
  }
  report["seconds"] = stats->GetRenderTime();
  if (o.Launched)
  {
    std::vector<double> samples;
    samples.reserve(stats->GetRanks());
    for (int rank = 0; rank < stats->GetRanks(); ++rank)
    {
      samples.push_back(stats->GetSamplesOfRank(rank));
    }
    report["mpi"] = { { "ranks", stats->GetRanks() }, { "split", o.MPISplit },
      { "samples_per_rank", samples }, { "merges", stats->GetMerges() },
      { "bytes_per_merge", stats->GetMergeBytes() },
      { "merge_seconds", stats->GetPassTime(mcv::kMergeTime) } };
  }
  report["plan"] = nlohmann::json::parse(stats->GetPlanJSON());
  report["passes"] = PassesReport(r);
  if (r.DenoiseSeconds >= 0.0)
  {
    report["denoised"] = { { "denoiser", "Open Image Denoise (RT, HDR, albedo + normal)" },
      { "layers", { "composite.denoised", "beauty.denoised" } }, { "seconds", r.DenoiseSeconds } };
  }
  if (stats->GetRenderer() == "gpu")
  {
    report["gpu_memory_bytes"] = nlohmann::json::parse(stats->GetGPUMemoryJSON());
    report["march"] = { { "samples", o.March }, { "crossings", o.Crossings } };
  }
  if (scene.Adaptive)
  {
    // Choosing the pixels of adaptive iterations (and, on the GPU, reading the variance back).
    report["adaptive_selection_seconds"] = stats->GetPassTime(mcv::kAdaptiveSelectionTime);
  }
  ErrorReport(r, report);
  report["hit_pixels"] = stats->GetHitPixelCount();
  double spacing[3];
  volume->GetSpacing(spacing);
  report["voxel_size"] = std::min({ spacing[0], spacing[1], spacing[2] });
  report["flagged_pixels"] = stats->GetFlaggedPixelCount();
  if (stats->GetTotalInternalReflectionCount() >= 0)
  {
    report["total_internal_reflections"] = stats->GetTotalInternalReflectionCount();
  }
  if (r.Bricks >= 0)
  {
    report["bricks"] = { { "active", r.ActiveBricks }, { "total", r.Bricks } };
  }
  return report;
}

// The EXR with every layer, the PNG and the report, all written under temporary names and renamed
// only once every one is written: a failure leaves every existing file as it was.
bool WriteOutputs(Rendered& r, const Scene& scene, const Options& o, const std::string& denoiser,
  const std::string& volumeName, vtkImageData* volume, std::string& why)
{
  mcvcli::StagedOutputs staged;
  vtkNew<vtkMCVolumeEXRWriter> exr;
  ErrorCatcher exrErrors;
  exrErrors.Watch(exr);
  const std::string exrPath = staged.Stage(o.Output);
  exr->SetFileName(exrPath.c_str());
  exr->SetInputData(r.Layers);
  exr->AddHeaderString("renderer", r.Statistics->GetRenderer().c_str());
  exr->AddHeaderString("volume", volumeName.c_str());
  exr->AddHeaderString("estimator", scene.Estimator.c_str());
  const std::string sampling = scene.Strategy + ", " + scene.Sequence +
    (scene.Adaptive ? ", adaptive" : "") +
    (scene.FireflyClamp > 0.0 ? ", firefly clamp " + std::to_string(scene.FireflyClamp) : "");
  exr->AddHeaderString("sampling", sampling.c_str());
  exr->AddHeaderString("plan", r.Statistics->GetPlanDescription().c_str());
  exr->Write();
  if (!exrErrors.Message.empty() || exr->GetErrorCode() != 0)
  {
    why = exrErrors.Message.empty() ? "cannot write '" + o.Output + "'" : exrErrors.Message;
    return false;
  }
  vtkSmartPointer<vtkImageData> shown = r.Layers;
  if (!denoiser.empty() && !DenoiseStaged(r, o, denoiser, exrPath, shown, why))
  {
    return false;
  }
  const char* picture =
    r.DenoiseSeconds >= 0.0 ? "composite.denoised" : mcv::Name(mcv::Layer::Composite);
  if (o.Png != "none" && !WritePNG(shown, picture, staged.Stage(o.Png), o.Exposure, why))
  {
    return false;
  }
  if (!o.ReportPath.empty())
  {
    std::ofstream out(staged.Stage(o.ReportPath));
    out << Report(r, scene, o, volumeName, volume).dump(2) << "\n";
    if (!out.flush())
    {
      why = "cannot write '" + o.ReportPath + "'";
      return false;
    }
  }
  return staged.Commit(why);
}

// The GPU when a context can be had (or is asked for), else the reference.
bool ChooseRenderer(
  const Options& o, const Scene& scene, vtkSmartPointer<vtkRenderWindow>& window, std::string& why)
{
  std::string noGPU;
  if (o.View && o.Renderer == "reference")
  {
    why = "--view needs the GPU mapper, not --renderer reference";
    return false;
  }
  window = o.Renderer != "reference" ? OpenGPUWindow(scene.Width, scene.Height, noGPU) : nullptr;
  if ((o.Renderer == "gpu" || o.View) && !window)
  {
    why = (o.View ? "--view: " : "--renderer gpu: ") + noGPU;
    return false;
  }
  if (o.Renderer == "auto" && !window && !o.Quiet)
  {
    std::cerr << "mcvolume-render: no GPU (" << noGPU << "); using the reference renderer\n";
  }
  return true;
}
} // namespace

namespace
{
// What a finished render prints: size, renderer, time, iterations, why it stopped, its error
// (also as a fraction of the object's mean), the denoiser's time, and what was written.
void PrintSummary(const Rendered& rendered, const Scene& scene, const Options& o)
{
  vtkMCVolumeRenderStatistics* stats = rendered.Statistics;
  const char* composite = mcv::Name(mcv::Layer::Composite);
  const double error = std::max(0.0, stats->GetEstimatedRMSError(composite));
  const double mean = mcv::HitMean(rendered.Layers, composite);
  std::cout << (o.Frame >= 0 ? "frame " + std::to_string(o.Frame) + ": " : std::string())
            << "rendered " << scene.Width << "x" << scene.Height << " with the "
            << stats->GetRenderer() << " renderer in " << stats->GetRenderTime() << " s ("
            << stats->GetIterations() << " iteration(s), stopped by " << stats->GetStopReason()
            << "); composite RMS error ~ " << error;
  if (mean > 0.0)
  {
    std::cout << " (" << std::setprecision(2) << 100.0 * error / mean << " % of the object's mean)"
              << std::setprecision(6);
  }
  if (rendered.DenoiseSeconds >= 0.0)
  {
    std::cout << "\ndenoised with Open Image Denoise in " << std::setprecision(3)
              << rendered.DenoiseSeconds << " s (composite.denoised"
              << (o.Png != "none" ? ", in the PNG)" : ")") << std::setprecision(6);
  }
  std::cout << "\nwrote " << o.Output << (o.Png != "none" ? " and " + o.Png : std::string())
            << "\n";
}

// Renders and writes one frame (or the still, o.Frame < 0); the exit status, 0 on success.
int RenderFrame(vtkRenderWindow* window, vtkImageData* volume, vtkMCVolumeScene* built,
  const Scene& scene, const Options& o, const std::string& denoiser, const std::string& volumeName,
  ProgressBar* progress)
{
  Rendered rendered;
  rendered.Camera = built->GetCamera();
  std::string why;
  const bool ok = window ? RenderOnGPU(window, volume, built, o, rendered, why)
                         : RenderOnReference(volume, built, o, false, progress, rendered, why);
  // Under mpirun every rank renders (the root holds the merged layers); only the root writes, and
  // every rank exits with the first failure's status.
  why = mcv::FirstFailure(
    o.Partition, ok ? std::string() : (why.empty() ? "the scene is invalid" : why));
  if (!why.empty())
  {
    return Fail(window ? 1 : 2, why);
  }
  if (o.Partition.IsRoot() && !WriteOutputs(rendered, scene, o, denoiser, volumeName, volume, why))
  {
    why = why.empty() ? "cannot write the outputs" : why;
  }
  why = mcv::FirstFailure(o.Partition, why);
  if (!why.empty())
  {
    return Fail(1, why);
  }
  if (!o.Quiet)
  {
    PrintSummary(rendered, scene, o);
  }
  return 0;
}

// The frames [FirstFrame, EndFrame) of the animation: each its camera on the path, its own seed
// (the scene's + the frame, so frames are independent and any slice renders the same frames),
// the same stopping rule, its outputs NAME.ffff.EXT; one progress bar over the sequence.
int RenderSequence(vtkRenderWindow* window, vtkImageData* volume, vtkMCVolumeScene* built,
  const Scene& scene, const Options& o, const std::string& denoiser, const std::string& volumeName)
{
  vtkCamera* camera = built->GetCamera();
  const mcvcli::Vec3 position{ camera->GetPosition()[0], camera->GetPosition()[1],
    camera->GetPosition()[2] };
  const mcvcli::Vec3 focal{ camera->GetFocalPoint()[0], camera->GetFocalPoint()[1],
    camera->GetFocalPoint()[2] };
  const mcvcli::Vec3 up{ camera->GetViewUp()[0], camera->GetViewUp()[1], camera->GetViewUp()[2] };
  ProgressBar progress;
  progress.Total = o.EndFrame - o.FirstFrame;
  for (int f = o.FirstFrame; f < o.EndFrame; ++f, ++progress.Done)
  {
    mcvcli::Vec3 p, fp, u;
    mcvcli::AnimationCamera(scene, f, position, focal, up, p, fp, u);
    camera->SetPosition(p.data());
    camera->SetFocalPoint(fp.data());
    camera->SetViewUp(u.data());
    built->GetSettings()->SetSeed(scene.Seed + static_cast<unsigned>(f));
    const int status = RenderFrame(window, volume, built, scene, FrameOptions(o, f), denoiser,
      volumeName, o.Quiet ? nullptr : &progress);
    if (status != 0)
    {
      return status;
    }
  }
  progress.Finish();
  return 0;
}

// The scene in the progressive viewer: the GPU's window shown on screen, refined while idle.
int View(vtkRenderWindow* window, vtkImageData* volume, vtkMCVolumeScene* built)
{
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputData(volume);
  mapper->SetScene(built);
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(actor);
  renderer->SetActiveCamera(built->GetCamera());
  window->AddRenderer(renderer);
  window->SetOffScreenRendering(0);
  window->SetWindowName("mcvolume-render --view");
  mcvcli::Interact(window);
  return 0;
}

// Under mpirun, which renderer every rank uses: the GPU only where each rank has a context (with
// --renderer auto, one rank without makes them all use the reference; --renderer gpu has already
// failed there).
void AgreeOnRenderer(const Options& o, vtkSmartPointer<vtkRenderWindow>& window)
{
  const std::vector<double> has = mcv::GatherFromEveryRank(o.Partition, window ? 1.0 : 0.0);
  if (window && std::count(has.begin(), has.end(), 0.0) > 0)
  {
    if (!o.Quiet)
    {
      std::cerr << "mcvolume-render: a rank has no GPU; every rank uses the reference renderer\n";
    }
    window = nullptr;
  }
}

int Run(int argc, char** argv, const mcvcli::MPISession& mpi)
{
  Options o;
  const int parsed = ParseArguments(argc, argv, o);
  if (parsed >= 0)
  {
    return parsed;
  }
  o.Partition = mpi.Partition();
  o.Launched = mpi.Launched();
  o.Quiet = o.Quiet || !o.Partition.IsRoot();
  if (!mpi.Failure().empty())
  {
    return Fail(2, mpi.Failure());
  }
  if (o.View && o.Partition.Distributed())
  {
    return Fail(
      2, "--view runs in one process, not under mpirun -np " + std::to_string(o.Partition.Ranks));
  }
  Scene scene = o.ScenePath.empty() && o.Input.empty() ? mcvcli::BuiltInScene() : Scene{};
  vtkSmartPointer<vtkImageData> volume;
  std::string volumeName, why;
  vtkSmartPointer<vtkMCVolumeScene> built;
  vtkSmartPointer<vtkRenderWindow> window;
  std::string denoiser;
  const bool loaded = LoadScene(o, scene, why) && ResolveDenoiser(o, denoiser, why) &&
    LoadVolume(scene, o, volume, volumeName, why) && (built = BuildScene(scene, o, volume, why)) &&
    ChooseRenderer(o, scene, window, why);
  // Under mpirun a rank that cannot read its input stops every rank with its message.
  why = mcv::FirstFailure(o.Partition, loaded ? std::string() : why);
  if (!why.empty())
  {
    return Fail(2, why);
  }
  AgreeOnRenderer(o, window);
  if (o.Explain)
  {
    Rendered unused;
    if (!(window ? RenderOnGPU(window, volume, built, o, unused, why)
                 : RenderOnReference(volume, built, o, true, nullptr, unused, why)))
    {
      return Fail(2, why.empty() ? "the scene is invalid" : why);
    }
    std::cout << "renderer: " << (window ? "gpu (OpenGL)" : "reference (CPU, Embree)")
              << "\nvolume: " << volumeName << "\nplan:\n"
              << why;
    return 0;
  }
  if (o.View)
  {
    return View(window, volume, built);
  }
  if (scene.Frames > 0)
  {
    return RenderSequence(window, volume, built, scene, o, denoiser, volumeName);
  }
  ProgressBar progress;
  const int status = RenderFrame(
    window, volume, built, scene, o, denoiser, volumeName, o.Quiet ? nullptr : &progress);
  progress.Finish();
  return status;
}
} // namespace

// Anything thrown (a memory bomb's bad_alloc, a library's exception) is a message and a non-zero
// exit, never a crash; outputs are written under temporary names, so none is left half-written.
// Under mpirun a rank that throws prints its message and stops every rank (MPI_Abort), so none
// waits forever for it; only the root prints anything else.
int main(int argc, char** argv)
{
  mcvcli::MPISession mpi(&argc, &argv);
  std::streambuf* errors = std::cerr.rdbuf();
  if (!mpi.Partition().IsRoot())
  {
    std::cout.rdbuf(nullptr);
    std::cerr.rdbuf(nullptr);
  }
  try
  {
    return Run(argc, argv, mpi);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr.rdbuf(errors);
    std::cerr << "mcvolume-render: error: out of memory\n";
  }
  catch (const std::exception& e)
  {
    std::cerr.rdbuf(errors);
    std::cerr << "mcvolume-render: error: " << e.what() << "\n";
  }
  if (mpi.Partition().Distributed())
  {
    mpi.Abort(1);
  }
  return 1;
}
