// One regression image per pass of the GPU mapper, as a VTK application guards what its users
// see: the skin-and-bone phantom rendered progressively in a render window with a fixed seed and
// sample count, the pass's layer shown by Render(), compared by vtkRegressionTestImage with the
// baseline Testing/Data/Baseline/gpu-<pass>.png. `section-7` is the composite of the rest of the
// paper's model: a translucent skull below the skin (a second subsurface layer), backlit
// translucency and an emissive skull.
//
// Usage: TestRegressionImages <first-hit|beauty|ao|sss|composite|section-7> -V <baseline.png>
//        -T <dir>
// Without the baseline, vtkTesting fails and writes the image it rendered into <dir>; that is how
// a baseline is made (after checking it by eye). Exits 125 without a display.
#include "mcvTestScene.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMCVolumeMapper.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkVolume.h"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

int main(int argc, char* argv[])
{
  vtkNew<vtkRenderWindow> probe;
  if (std::string(probe->GetClassName()) == "vtkXOpenGLRenderWindow" && !std::getenv("DISPLAY"))
  {
    std::cout << "SKIPPED: no DISPLAY for VTK's X render window; run under xvfb-run -a\n";
    return 125;
  }
  const std::map<std::string, int> layers = { { "first-hit", vtkMCVolumeMapper::DISPLAY_NORMAL },
    { "beauty", vtkMCVolumeMapper::DISPLAY_BEAUTY },
    { "ao", vtkMCVolumeMapper::DISPLAY_AMBIENT_OCCLUSION },
    { "sss", vtkMCVolumeMapper::DISPLAY_SUBSURFACE },
    { "composite", vtkMCVolumeMapper::DISPLAY_COMPOSITE },
    { "section-7", vtkMCVolumeMapper::DISPLAY_COMPOSITE } };
  auto layer = argc > 1 ? layers.find(argv[1]) : layers.end();
  if (layer == layers.end())
  {
    std::cerr << "usage: TestRegressionImages <first-hit|beauty|ao|sss|composite|section-7> -V "
                 "baseline.png -T dir\n";
    return 2;
  }
  auto volume = mcvtest::Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 40);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(128, 128);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.1, 0.1, 0.12);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(22, -62, 18);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(32);

  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputConnection(volume->GetOutputPort());
  mapper->GetScene()->AddIsosurface(mcvtest::Surface(500.0, 0.85, 0.08, 0.7, 12.0, 3.0));
  const bool section7 = layer->first == "section-7";
  mapper->GetScene()->AddIsosurface(
    mcvtest::Surface(1500.0, 0.9, 0.25, section7 ? 0.3 : 0.0, 48.0, 3.0));
  vtkMCVolumeRenderSettings* s = mapper->GetScene()->GetSettings();
  s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  s->ShowBackgroundOn(); // the baselines show the sky behind the phantom
  s->SetSeed(7);
  if (section7)
  {
    s->SetTranslucency(true);
    vtkNew<vtkColorTransferFunction> emission;
    emission->AddRGBPoint(1200.0, 0.0, 0.0, 0.0);
    emission->AddRGBPoint(2000.0, 0.08, 0.03, 0.005);
    s->SetEmission(emission);
  }
  mapper->SetDisplayLayer(layer->second);
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  renderer->AddVolume(actor);
  // Four progressive iterations: each Render() adds one.
  for (int i = 0; i < 4; ++i)
  {
    window->Render();
  }
  if (mapper->GetStatistics()->GetIterations() != 4)
  {
    std::cerr << "expected 4 accumulated iterations, got "
              << mapper->GetStatistics()->GetIterations() << "\n";
    return 1;
  }
  const int result = vtkRegressionTestImage(window);
  return result == vtkTesting::PASSED || result == vtkTesting::DO_INTERACTOR ? 0 : 1;
}
