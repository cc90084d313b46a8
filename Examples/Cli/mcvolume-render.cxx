// mcvolume-render -- the command-line renderer. With no arguments it renders the built-in
// procedural scene (a noisy skin-and-bone phantom under the analytic sky) and writes
// mcvolume.exr (every layer) and mcvolume.png (the tone-mapped composite).
//
// Exit status: 0 success, 1 a render or output failure, 2 bad arguments or scene.
#include "mcvLayerStatistics.h"
#include "mcvScene.h"
#include "mcvShading.h"

#include "vtkMCVolumeScene.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeMapper.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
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
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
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

// The folder of a path must exist and be writable, checked before any rendering.
bool Writable(const std::string& path, std::string& why)
{
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (::access(dir.c_str(), W_OK) != 0)
  {
    why = "cannot write '" + path + "': folder '" + dir + "' does not exist or is not writable";
    return false;
  }
  return true;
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
    this->Callback->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* m = static_cast<std::string*>(client);
      if (m->empty() && call)
      {
        std::string text = static_cast<const char*>(call);
        const size_t colon = text.rfind("): ");
        *m = colon == std::string::npos ? text : text.substr(colon + 3);
        while (!m->empty() && m->back() == '\n')
        {
          m->pop_back();
        }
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
  static void Update(vtkObject*, unsigned long, void* client, void* call)
  {
    auto* self = static_cast<ProgressBar*>(client);
    const double fraction = *static_cast<double*>(call);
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

// Figures of a layer set that both renderers' reports share: the estimated RMS error of each
// Monte-Carlo layer, sqrt(mean over hit pixels of its variance, averaged over channels), and the
// hit and flagged (zero-gradient) pixel counts.
struct LayerFigures
{
  std::map<std::string, double> RMSError;
  long HitPixels = 0;
  long FlaggedPixels = 0;
};

LayerFigures MeasureLayers(vtkImageData* layers)
{
  LayerFigures f;
  vtkPointData* pd = layers->GetPointData();
  vtkDataArray* surface = pd->GetArray("hit.surface");
  vtkDataArray* gradient = pd->GetArray("hit.gradient");
  for (vtkIdType i = 0; surface && i < surface->GetNumberOfTuples(); ++i)
  {
    const bool hit = surface->GetTuple1(i) >= 0;
    f.HitPixels += hit;
    f.FlaggedPixels += hit && gradient && gradient->GetTuple1(i) == 0.0;
  }
  for (const char* layer : { "beauty.diffuse", "beauty.specular", "ao", "sss", "composite" })
  {
    const double e = mcv::EstimatedRMSError(layers, layer);
    if (e >= 0.0)
    {
      f.RMSError[layer] = e;
    }
  }
  if (!f.RMSError.count("composite"))
  {
    f.RMSError["composite"] = 0.0;
  }
  return f;
}

SurfaceSpec SkinMaterial(double value)
{
  SurfaceSpec s;
  s.Value = value;
  s.Kd = { 0.85, 0.62, 0.52 };
  s.Ks = { 0.06, 0.06, 0.06 };
  s.Kt = { 0.9, 0.6, 0.5 };
  s.S = 12.0;
  s.Q = 3.0;
  s.F0 = 0.03;
  s.Opacity = 0.6;
  return s;
}

SurfaceSpec BoneMaterial(double value)
{
  SurfaceSpec s;
  s.Value = value;
  s.Kd = { 0.9, 0.88, 0.8 };
  s.Ks = { 0.25, 0.25, 0.25 };
  s.S = 48.0;
  return s;
}

// Writes through a temporary name so that a failure leaves no partial file.
template <typename WriteFn>
bool WriteAtomically(const std::string& path, WriteFn write, std::string& why)
{
  const std::string temporary = path + ".partial-" + std::to_string(::getpid());
  if (!write(temporary) || std::rename(temporary.c_str(), path.c_str()) != 0)
  {
    std::remove(temporary.c_str());
    why = "cannot write '" + path + "'";
    return false;
  }
  return true;
}

bool WritePNG(vtkImageData* layers, const std::string& path, double exposure, std::string& why)
{
  vtkFloatArray* composite = vtkFloatArray::SafeDownCast(layers->GetPointData()->GetArray("composite"));
  int dims[3];
  layers->GetDimensions(dims);
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], 1);
  vtkNew<vtkUnsignedCharArray> rgba;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(composite->GetNumberOfTuples());
  // Linear radiance times the exposure, clamped, then the sRGB transfer curve.
  auto encode = [&](float linear) {
    return static_cast<unsigned char>(std::lround(255.0f * mcv::mcvEncodeSRGB(linear * static_cast<float>(exposure))));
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
  return WriteAtomically(path,
    [&](const std::string& file) {
      vtkNew<vtkPNGWriter> writer;
      ErrorCatcher errors;
      errors.Watch(writer);
      writer->SetFileName(file.c_str());
      writer->SetInputData(image);
      writer->Write();
      return writer->GetErrorCode() == 0 && errors.Message.empty();
    },
    why);
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "mcvolume-render: Monte-Carlo volume raycasting of isosurfaces (Rezk-Salama), "
                "rendering the paper's layers to one OpenEXR file." };
  std::string scenePath, input, env, renderer = "auto", preset, size, estimator;
  std::string output = "mcvolume.exr", png = "mcvolume.png", reportPath;
  std::vector<double> isovalues;
  int spp = 0, threads = 0;
  long long seed = -1;
  double timeBudget = 0.0, targetError = 0.0, exposure = 1.0;
  bool explain = false, quiet = false;
  app.add_option("--scene", scenePath, "Scene description (JSON; keys in the README)");
  app.add_option("--input", input, "Volume file (.mhd .mha .nrrd .nhdr .vti) or phantom:NAME");
  app.add_option("--iso", isovalues, "Isovalue(s); replaces the scene's surface values")->expected(1, 4);
  app.add_option("--env", env, "Environment: an .hdr/.exr file, a cube-map folder, 'sky' or 'color:R,G,B'");
  app.add_option("--renderer", renderer, "auto, reference or gpu")
    ->check(CLI::IsMember({ "auto", "reference", "gpu" }));
  app.add_option("--preset", preset, "preview or final (the paper's Table 1)")
    ->check(CLI::IsMember({ "preview", "final" }));
  app.add_option("--spp", spp, "Progressive iterations, each adding the preset's samples")
    ->check(CLI::Range(1, 1 << 24));
  app.add_option("--time-budget", timeBudget, "Render until this many seconds are spent")
    ->check(CLI::Range(0.0, 1e9));
  app.add_option("--target-error", targetError,
       "Stop once the composite's estimated RMS error (from the variance) reaches this; "
       "needs --time-budget or --spp as the bound")
    ->check(CLI::Range(0.0, 1e30));
  app.add_option("--size", size, "Image size WxH");
  app.add_option("--seed", seed, "Random seed")->check(CLI::Range(0LL, 2147483647LL));
  app.add_option("--estimator", estimator, "paper or unbiased")
    ->check(CLI::IsMember({ "paper", "unbiased" }));
  app.add_option("--output", output, "OpenEXR file with every layer");
  app.add_option("--png", png, "Tone-mapped composite (PNG); 'none' to skip");
  app.add_option("--exposure", exposure, "Exposure of the PNG")->check(CLI::Range(0.0, 1e9));
  app.add_option("--report", reportPath, "JSON report: plan, samples and time per pass, error estimates");
  app.add_flag("--explain", explain, "Print the render plan (what runs, what is left out, why) and exit");
  app.add_option("--threads", threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 4096));
  app.add_flag("--quiet", quiet, "No progress bar or summary");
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
    return app.exit(e) == 0 ? 0 : 2;
  }

  // ---- scene ---------------------------------------------------------------------------------
  Scene scene;
  if (!scenePath.empty())
  {
    std::ifstream file(scenePath);
    if (!file)
    {
      return Fail(2, "cannot open scene file '" + scenePath + "'");
    }
    nlohmann::json document;
    try
    {
      file >> document;
    }
    catch (const nlohmann::json::exception& e)
    {
      return Fail(2, "scene file '" + scenePath + "' is not valid JSON: " + e.what());
    }
    std::string why;
    if (!mcvcli::ParseScene(document, scene, why))
    {
      return Fail(2, scenePath + ": " + why);
    }
    // A scene's files are found relative to the scene file, wherever it is run from.
    const std::filesystem::path sceneDir = std::filesystem::path(scenePath).parent_path();
    for (std::string* path : { &scene.VolumePath, &scene.EnvironmentPath })
    {
      if (!path->empty() && std::filesystem::path(*path).is_relative())
      {
        *path = (sceneDir / *path).lexically_normal().string();
      }
    }
  }
  if (!input.empty())
  {
    if (input.rfind("phantom:", 0) == 0)
    {
      scene.VolumePath.clear();
      scene.Phantom = input.substr(8);
      vtkNew<vtkMCVolumePhantomSource> probe;
      if (!probe->SetPhantomByName(scene.Phantom.c_str()) || scene.Phantom == "uniform")
      {
        return Fail(2, "unknown phantom '" + scene.Phantom +
            "' (sphere, skin-and-bone, trilinear, plane, corner)");
      }
    }
    else
    {
      scene.VolumePath = input;
    }
  }
  if (!preset.empty())
  {
    scene.Preset = preset;
  }
  if (!estimator.empty())
  {
    scene.Estimator = estimator;
  }
  if (seed >= 0)
  {
    scene.Seed = static_cast<unsigned>(seed);
  }
  if (spp > 0)
  {
    scene.Iterations = spp;
  }
  if (targetError > 0.0 && timeBudget <= 0.0 && spp <= 0)
  {
    return Fail(2, "--target-error needs a bound: give --time-budget S or --spp N as well");
  }
  if (!size.empty() && !mcvcli::ParseSize(size, scene.Width, scene.Height))
  {
    return Fail(2, "--size must be WxH with each side in [1, 16384], got '" + size + "'");
  }
  if (!env.empty())
  {
    if (env == "sky")
    {
      scene.EnvironmentKind = "sky";
    }
    else if (env.rfind("color:", 0) == 0)
    {
      double r, g, b;
      if (std::sscanf(env.c_str() + 6, "%lf,%lf,%lf", &r, &g, &b) != 3 || r < 0 || g < 0 || b < 0)
      {
        return Fail(2, "--env color:R,G,B needs three non-negative numbers");
      }
      scene.EnvironmentKind = "color";
      scene.EnvironmentColor = { r, g, b };
    }
    else
    {
      scene.EnvironmentKind = "file";
      scene.EnvironmentPath = env;
    }
  }
  std::string why;
  if (!Writable(output, why) || (png != "none" && !Writable(png, why)) ||
    (!reportPath.empty() && !Writable(reportPath, why)))
  {
    return Fail(2, why);
  }

  // ---- volume --------------------------------------------------------------------------------
  vtkSmartPointer<vtkImageData> volume;
  std::string volumeName;
  if (!scene.VolumePath.empty())
  {
    vtkNew<vtkMCVolumeScanReader> reader;
    reader->SetFileName(scene.VolumePath.c_str());
    if (!reader->Read())
    {
      return Fail(2, reader->GetErrorMessage());
    }
    volume = reader->GetOutput();
    volumeName = scene.VolumePath;
  }
  else
  {
    vtkNew<vtkMCVolumePhantomSource> phantom;
    phantom->SetPhantomByName(scene.Phantom.c_str());
    phantom->SetDimensions(scene.PhantomDimensions.data());
    phantom->SetSpacing(scene.PhantomSpacing.data());
    phantom->Update();
    volume = phantom->GetOutput();
    volumeName = "phantom:" + scene.Phantom;
  }

  // ---- surfaces ------------------------------------------------------------------------------
  std::vector<SurfaceSpec> surfaces = scene.Surfaces;
  if (!isovalues.empty())
  {
    // --iso sets the values; materials come from the scene where it has them, else skin for the
    // outer of several surfaces and bone for the others (or bone for a single one).
    std::vector<SurfaceSpec> chosen;
    for (size_t k = 0; k < isovalues.size(); ++k)
    {
      SurfaceSpec s = k < surfaces.size()
        ? surfaces[k]
        : (isovalues.size() > 1 && k == 0 ? SkinMaterial(0) : BoneMaterial(0));
      s.Value = isovalues[k];
      chosen.push_back(s);
    }
    surfaces = chosen;
  }
  else if (surfaces.empty())
  {
    if (!scene.VolumePath.empty())
    {
      return Fail(2, "no isosurfaces: give --iso VALUE or 'isosurfaces' in the scene");
    }
    if (scene.Phantom == "skin-and-bone")
    {
      surfaces = { SkinMaterial(500.0), BoneMaterial(1500.0) };
    }
    else
    {
      const double mid = scene.Phantom == "sphere" ? 500.0 : 0.0;
      surfaces = { BoneMaterial(mid) };
    }
  }
  if (surfaces.size() > 4)
  {
    return Fail(2, "at most 4 isosurfaces, got " + std::to_string(surfaces.size()));
  }

  // ---- settings, environment, camera ---------------------------------------------------------
  vtkNew<vtkMCVolumeRenderSettings> settings;
  settings->ApplyPreset(scene.Preset == "final" ? vtkMCVolumeRenderSettings::PRESET_FINAL
                                                : vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  if (scene.Diffuse >= 0) settings->SetDiffuseSamples(scene.Diffuse);
  if (scene.Specular >= 0) settings->SetSpecularSamples(scene.Specular);
  if (scene.AORays >= 0) settings->SetAmbientOcclusionRays(scene.AORays);
  if (scene.AOSteps >= 0) settings->SetAmbientOcclusionSteps(scene.AOSteps);
  if (scene.SSSPrimary >= 0) settings->SetSubsurfacePrimarySamples(scene.SSSPrimary);
  if (scene.SSSSecondary >= 0) settings->SetSubsurfaceSecondarySamples(scene.SSSSecondary);
  settings->SetAmbientOcclusionStepSize(scene.AOStep);
  settings->SetSubsurfaceMode(scene.SSSMode == "fast" ? vtkMCVolumeRenderSettings::SUBSURFACE_FAST
                                                      : vtkMCVolumeRenderSettings::SUBSURFACE_ACCURATE);
  settings->SetCompositeWeight(scene.CompositeWeight == "opacity"
      ? vtkMCVolumeRenderSettings::WEIGHT_OPACITY
      : vtkMCVolumeRenderSettings::WEIGHT_FRESNEL);
  settings->SetShowBackground(scene.Background);
  settings->SetRandomDirections(scene.Directions == "table" ? vtkMCVolumeRenderSettings::DIRECTIONS_TABLE
                                                            : vtkMCVolumeRenderSettings::DIRECTIONS_HASHED);
  settings->SetEstimator(scene.Estimator == "paper" ? vtkMCVolumeRenderSettings::PAPER
                                                    : vtkMCVolumeRenderSettings::UNBIASED);
  settings->SetLobeThreshold(scene.LobeThreshold);
  settings->SetStepFactor(scene.StepFactor);
  settings->SetBisectionSteps(scene.Bisection);
  settings->SetSeed(scene.Seed);
  settings->SetIterations(scene.Iterations);
  settings->SetTimeBudget(timeBudget);
  settings->SetTargetError(targetError);
  settings->SetNumberOfThreads(threads);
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
    settings->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  }

  vtkNew<vtkMCVolumeEnvironment> environment;
  if (scene.EnvironmentKind == "color")
  {
    environment->SetConstantColor(scene.EnvironmentColor[0], scene.EnvironmentColor[1],
      scene.EnvironmentColor[2]);
  }
  else if (scene.EnvironmentKind == "file")
  {
    vtkNew<vtkMCVolumeEnvironmentReader> reader;
    reader->SetFileName(scene.EnvironmentPath.c_str());
    if (!reader->Load(environment))
    {
      return Fail(2, reader->GetErrorMessage());
    }
  }
  environment->SetRotation(scene.EnvironmentRotation);
  environment->SetIntensity(scene.EnvironmentIntensity);

  vtkNew<vtkCamera> camera;
  {
    double bounds[6];
    volume->GetBounds(bounds);
    const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    // Scans are mostly air at their corners: frame the sphere around the largest side, not the
    // whole diagonal.
    const double radius =
      0.6 * std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    const double* focal = scene.HasFocalPoint ? scene.FocalPoint.data() : center;
    camera->SetFocalPoint(focal[0], focal[1], focal[2]);
    camera->SetViewUp(scene.ViewUp[0], scene.ViewUp[1], scene.ViewUp[2]);
    camera->SetViewAngle(scene.ViewAngle);
    if (scene.HasPosition)
    {
      camera->SetPosition(scene.Position.data());
    }
    else
    {
      // Frame that sphere from the front-right, slightly above.
      const double dir[3] = { 0.34, -0.9, 0.27 };
      const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      const double distance = 1.05 * radius / std::sin(0.5 * scene.ViewAngle * M_PI / 180.0);
      camera->SetPosition(focal[0] + distance * dir[0] / n, focal[1] + distance * dir[1] / n,
        focal[2] + distance * dir[2] / n);
    }
    if (scene.ParallelScale > 0.0)
    {
      camera->ParallelProjectionOn();
      camera->SetParallelScale(scene.ParallelScale);
    }
  }

  // ---- render --------------------------------------------------------------------------------
  std::string noGPU;
  vtkSmartPointer<vtkRenderWindow> window =
    renderer != "reference" ? OpenGPUWindow(scene.Width, scene.Height, noGPU) : nullptr;
  const bool useGPU = window != nullptr;
  if (renderer == "gpu" && !useGPU)
  {
    return Fail(2, "--renderer gpu: " + noGPU);
  }
  if (renderer == "auto" && !useGPU && !quiet)
  {
    std::cerr << "mcvolume-render: no GPU (" << noGPU << "); using the reference renderer\n";
  }
  const std::string rendererName = useGPU ? "gpu" : "reference";
  std::vector<vtkSmartPointer<vtkMCVolumeIsosurface>> isosurfaces;
  for (const SurfaceSpec& s : surfaces)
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
    isosurfaces.push_back(iso);
  }
  vtkNew<vtkMCVolumeReferenceRenderer> render;
  ErrorCatcher errors;
  errors.Watch(render);
  errors.Ignore(render->GetExecutive());
  render->SetInputData(volume);
  render->GetScene()->SetCamera(camera);
  render->GetScene()->SetSettings(settings);
  render->GetScene()->SetEnvironment(environment);
  render->GetScene()->SetImageSize(scene.Width, scene.Height);
  for (auto& iso : isosurfaces)
  {
    render->GetScene()->AddIsosurface(iso);
  }
  if (explain)
  {
    // Both renderers plan from the same rules; the reference also validates the whole scene.
    const std::string plan = render->ExplainPlan();
    if (plan.empty())
    {
      return Fail(2, errors.Message.empty() ? "the scene is invalid" : errors.Message);
    }
    std::cout << "renderer: " << (useGPU ? "gpu (OpenGL)" : "reference (CPU, Embree)")
              << "\nvolume: " << volumeName << "\nplan:\n" << plan;
    return 0;
  }
  vtkSmartPointer<vtkImageData> layers;
  double seconds = 0.0;
  int iterationsDone = 0;
  std::string planText, stopReason;
  std::function<double(const char*)> passTime;
  nlohmann::json planJson;
  if (useGPU)
  {
    vtkNew<vtkRenderer> viewport;
    window->AddRenderer(viewport);
    viewport->SetActiveCamera(camera);
    window->Render();
    vtkSmartPointer<vtkMCVolumeMapper> mapper = vtkSmartPointer<vtkMCVolumeMapper>::New();
    errors.Watch(mapper);
    mapper->SetInputData(volume);
    mapper->GetScene()->SetSettings(settings);
    mapper->GetScene()->SetEnvironment(environment);
    for (auto& iso : isosurfaces)
    {
      mapper->GetScene()->AddIsosurface(iso);
    }
    vtkNew<vtkVolume> actor;
    actor->SetMapper(mapper);
    // 0: the settings' iterations, time budget and target error decide, as for the reference.
    if (!mapper->RenderLayers(viewport, actor, 0))
    {
      return Fail(1, errors.Message.empty() ? "the GPU render failed" : errors.Message);
    }
    layers = mapper->GetLayers();
    seconds = mapper->GetRenderTime();
    stopReason = mapper->GetStopReason();
    passTime = [mapper](const char* pass) { return mapper->GetPassTime(pass); };
    iterationsDone = mapper->GetIterationsRendered();
    planText = mapper->GetPlanDescription();
    planJson = nlohmann::json::parse(mapper->GetPlanJSON());
  }
  else
  {
    ProgressBar progress;
    vtkNew<vtkCallbackCommand> progressCallback;
    progressCallback->SetCallback(&ProgressBar::Update);
    progressCallback->SetClientData(&progress);
    if (!quiet)
    {
      render->AddObserver(vtkCommand::ProgressEvent, progressCallback);
    }
    render->Update();
    progress.Finish();
    if (!errors.Message.empty())
    {
      return Fail(2, errors.Message);
    }
    layers = render->GetOutput();
    seconds = render->GetRenderTime();
    stopReason = render->GetStopReason();
    passTime = [&render](const char* pass) { return render->GetPassTime(pass); };
    iterationsDone = render->GetIterationsRendered();
    planText = render->GetPlanDescription();
    planJson = nlohmann::json::parse(render->GetPlanJSON());
  }

  // ---- outputs -------------------------------------------------------------------------------
  vtkNew<vtkMCVolumeEXRWriter> exr;
  ErrorCatcher exrErrors;
  exrErrors.Watch(exr);
  exr->SetFileName(output.c_str());
  exr->SetInputData(layers);
  exr->AddHeaderString("renderer", rendererName.c_str());
  exr->AddHeaderString("volume", volumeName.c_str());
  exr->AddHeaderString("estimator", scene.Estimator.c_str());
  exr->AddHeaderString("plan", planText.c_str());
  exr->Write();
  if (!exrErrors.Message.empty() || exr->GetErrorCode() != 0)
  {
    return Fail(1, exrErrors.Message.empty() ? "cannot write '" + output + "'" : exrErrors.Message);
  }
  if (png != "none" && !WritePNG(layers, png, exposure, why))
  {
    std::remove(output.c_str());
    return Fail(1, why);
  }
  nlohmann::json report;
  report["renderer"] = rendererName;
  report["volume"] = volumeName;
  report["image"] = { { "width", scene.Width }, { "height", scene.Height } };
  report["estimator"] = scene.Estimator;
  report["preset"] = scene.Preset;
  report["iterations"] = iterationsDone;
  report["stopped_by"] = stopReason;
  if (targetError > 0.0)
  {
    report["target_error"] = targetError;
  }
  report["seconds"] = seconds;
  report["plan"] = planJson;
  nlohmann::json passes;
  for (const char* pass : { "first-hit", "beauty", "ao", "sss", "composite" })
  {
    passes[pass] = { { "seconds", passTime(pass) } };
  }
  auto samples = [&](const char* name) {
    vtkDataArray* count = layers->GetFieldData()->GetArray(name);
    return count ? count->GetTuple1(0) : 0.0;
  };
  passes["beauty"]["diffuse_samples_per_pixel"] = samples("beauty.diffuse.samples");
  passes["beauty"]["specular_samples_per_pixel"] = samples("beauty.specular.samples");
  passes["ao"]["samples_per_pixel"] = samples("ao.samples");
  passes["sss"]["samples_per_pixel"] = samples("sss.samples");
  report["passes"] = passes;
  const LayerFigures figures = MeasureLayers(layers);
  nlohmann::json errorsByLayer;
  for (const auto& kv : figures.RMSError)
  {
    errorsByLayer[kv.first] = kv.second;
  }
  report["estimated_rms_error"] = errorsByLayer;
  report["hit_pixels"] = figures.HitPixels;
  double spacing[3];
  volume->GetSpacing(spacing);
  report["voxel_size"] = std::min({ spacing[0], spacing[1], spacing[2] });
  report["flagged_pixels"] = figures.FlaggedPixels;
  if (!useGPU)
  {
    report["total_internal_reflections"] = render->GetTotalInternalReflectionCount();
    report["bricks"] = { { "active", render->GetActiveBrickCount() }, { "total", render->GetBrickCount() } };
  }
  if (!reportPath.empty() &&
    !WriteAtomically(reportPath,
      [&](const std::string& file) {
        std::ofstream out(file);
        out << report.dump(2) << "\n";
        return static_cast<bool>(out);
      },
      why))
  {
    return Fail(1, why);
  }
  if (!quiet)
  {
    std::cout << "rendered " << scene.Width << "x" << scene.Height << " with the " << rendererName
              << " renderer in " << seconds << " s (" << iterationsDone
              << " iteration(s)); composite RMS error ~ " << figures.RMSError.at("composite")
              << "\nwrote " << output
              << (png != "none" ? " and " + png : std::string()) << "\n";
  }
  return 0;
}
