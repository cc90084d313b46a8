// mcvTestScene.h -- small builders shared by the reference tests: phantoms, cameras, a renderer
// set up with a few lines, and typed access to output layers.
#ifndef mcvTestScene_h
#define mcvTestScene_h

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeReferenceRenderer.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace mcvtest
{
inline vtkSmartPointer<vtkMCVolumePhantomSource> Phantom(int type, int n, double spacing = 1.0)
{
  auto p = vtkSmartPointer<vtkMCVolumePhantomSource>::New();
  p->SetPhantom(type);
  p->SetDimensions(n, n, n);
  p->SetSpacing(spacing, spacing, spacing);
  p->Update();
  return p;
}

inline vtkSmartPointer<vtkCamera> Camera(std::array<double, 3> position,
  std::array<double, 3> focal, std::array<double, 3> up, double viewAngle = 30.0,
  double parallelScale = 0.0)
{
  auto c = vtkSmartPointer<vtkCamera>::New();
  c->SetPosition(position.data());
  c->SetFocalPoint(focal.data());
  c->SetViewUp(up.data());
  c->SetViewAngle(viewAngle);
  if (parallelScale > 0.0)
  {
    c->ParallelProjectionOn();
    c->SetParallelScale(parallelScale);
  }
  return c;
}

// A volume (user) matrix: 90 degrees about x, (x, y, z) -> (x, -z, y), then `dx` along x.
inline vtkSmartPointer<vtkMatrix4x4> QuarterTurnAboutX(double dx)
{
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  m->Zero();
  m->SetElement(0, 0, 1);
  m->SetElement(1, 2, -1);
  m->SetElement(2, 1, 1);
  m->SetElement(0, 3, dx);
  m->SetElement(3, 3, 1);
  return m;
}

inline vtkSmartPointer<vtkMCVolumeIsosurface> Surface(
  double value, double kd = 0.8, double ks = 0.0, double kt = 0.0, double s = 32.0, double q = 8.0)
{
  auto iso = vtkSmartPointer<vtkMCVolumeIsosurface>::New();
  iso->SetValue(value);
  iso->SetDiffuse(kd, kd, kd);
  iso->SetSpecular(ks, ks, ks);
  iso->SetTransmission(kt, kt, kt);
  iso->SetSpecularExponent(s);
  iso->SetTransmissionExponent(q);
  return iso;
}

// A renderer with every Monte-Carlo pass off; tests turn on what they measure.
inline vtkSmartPointer<vtkMCVolumeReferenceRenderer> Renderer(
  vtkAlgorithm* volume, vtkCamera* camera, int size)
{
  auto r = vtkSmartPointer<vtkMCVolumeReferenceRenderer>::New();
  r->SetInputConnection(volume->GetOutputPort());
  r->GetScene()->SetCamera(camera);
  r->GetScene()->SetImageSize(size, size);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetDiffuseSamples(0);
  s->SetSpecularSamples(0);
  s->SetAmbientOcclusionRays(0);
  s->SetSubsurfacePrimarySamples(0);
  return r;
}

// Layered subsurface scattering in closed form: two transmissive planes of the plane phantom seen
// from above (z = 8.5: kt1 0.8; z = -4.5: kd2 0.6, kt2 0.5; weights = opacities 0.2 and 0.3), no
// attenuation, white light, the fast variant, where each lobe sample's weight is exact. Below the
// first plane the light scattered back from the second is kt1 (kt1 kd2); below the second nothing
// scatters back and the transmitted light shines through, kt2, seen through the first plane and
// the second's 1 - w: sss.1 = kt1 (1 - w2) kt2.
constexpr double kLayeredPlanesSSS = 0.8 * 0.8 * 0.6, kLayeredPlanesSSS1 = 0.8 * 0.7 * 0.5;
inline vtkSmartPointer<vtkMCVolumeReferenceRenderer> LayeredPlanes()
{
  auto plane = Phantom(vtkMCVolumePhantomSource::PLANE, 33);
  auto r = Renderer(plane, Camera({ 0, 0, 40 }, { 0, 0, 0 }, { 0, 1, 0 }, 30.0, 2.0), 5);
  r->GetScene()->AddIsosurface(Surface(-8.5, 0.0, 0.0, 0.8, 32.0, 20.0));
  r->GetScene()->AddIsosurface(Surface(4.5, 0.6, 0.0, 0.5, 32.0, 20.0));
  r->GetScene()->GetIsosurface(0)->SetOpacity(0.2);
  r->GetScene()->GetIsosurface(1)->SetOpacity(0.3);
  r->GetScene()->GetEnvironment()->SetConstantColor(1, 1, 1);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  s->SetSubsurfaceMode(vtkMCVolumeRenderSettings::SUBSURFACE_FAST);
  s->SetSubsurfacePrimarySamples(4);
  s->SetSubsurfaceSecondarySamples(2);
  s->SetTransmittance(1.0);
  return r;
}

// A small scene with every Monte-Carlo pass on at a few samples per iteration: the translucent
// skin of the head phantom, for tests of progressive rendering and its stopping rules.
inline vtkSmartPointer<vtkMCVolumeReferenceRenderer> ProgressiveScene(int size)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 32);
  auto r = Renderer(phantom, Camera({ 20.0, -60.0, 15.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0), size);
  r->GetScene()->AddIsosurface(Surface(500.0, 0.8, 0.1, 0.6, 12.0, 3.0));
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetDiffuseSamples(2);
  s->SetSpecularSamples(2);
  s->SetAmbientOcclusionRays(2);
  s->SetSubsurfacePrimarySamples(1);
  s->SetSubsurfaceSecondarySamples(1);
  return r;
}

// Collects the VTK error messages of the objects it watches (instead of printing them), so a
// test can check that bad input names its problem.
class ErrorMessages
{
public:
  ErrorMessages()
  {
    this->Callback->SetClientData(&this->Text);
    this->Callback->SetCallback([](vtkObject*, unsigned long, void* client, void* call)
      { *static_cast<std::string*>(client) += static_cast<const char*>(call); });
  }
  void Watch(vtkObject* object) { object->AddObserver(vtkCommand::ErrorEvent, this->Callback); }
  std::string Text;

private:
  vtkNew<vtkCallbackCommand> Callback;
};

inline vtkDataArray* Layer(vtkImageData* image, const char* name)
{
  return image->GetPointData()->GetArray(name);
}

// Every value of every point-data array is finite.
inline std::string FirstNonFinite(vtkImageData* image)
{
  vtkPointData* pd = image->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* arr = pd->GetArray(a);
    for (vtkIdType i = 0; i < arr->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < arr->GetNumberOfComponents(); ++c)
      {
        if (!std::isfinite(arr->GetComponent(i, c)))
        {
          return std::string(arr->GetName()) + " at pixel " + std::to_string(i);
        }
      }
    }
  }
  return "";
}
} // namespace mcvtest

#endif
