// The GPU mapper in a VTK scene, against VTK's own mapper (Documentation/VTKMapper.md): an image
// whose extent does not start at 0, with a direction matrix and uneven spacing, in a vtkVolume
// with a position and an orientation, between a red sphere in front of it and a blue cube behind
// it, over the renderer's background colour. vtkGPUVolumeRayCastMapper (isosurface mode) draws
// the scene, then vtkMCVolumeMapper in the same vtkVolume, nothing else changed: each pixel is
// classified as background, sphere, cube or volume, and each class must cover VTK's pixels. The
// depth our hits write lies on the surface; the reference through the same scene hits inside the
// volume's world bounds, where the GPU hits. Needs an OpenGL context (xvfb-run); exits 125
// without a display.
#include "mcvGPUTestMain.h"
#include "mcvGPUTestScene.h"

#include "vtkActor.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkCubeSource.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMatrix3x3.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <vector>

using namespace mcvtest;

namespace
{
constexpr int kSize = 160;
// An off-centre ellipsoid in structured coordinates: positive inside, 0 on the surface.
constexpr double kCentre[3] = { -6.0, 4.0, -3.0 }, kAxes[3] = { 18.0, 11.0, 8.0 };

double Ellipsoid(const double ijk[3])
{
  double r = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    const double u = (ijk[a] - kCentre[a]) / kAxes[a];
    r += u * u;
  }
  return 1.0 - r;
}

// 64^3 voxels from structured coordinate `start` on each axis (the ellipsoid moves with the
// coordinates, so every start shows the same surface in index space), spacing (1, 1, 1.25), a
// direction matrix turning 30 degrees about z, origin (2, -1, 0.5).
vtkSmartPointer<vtkImageData> Field(int start)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(start, start + 63, start, start + 63, start, start + 63);
  image->SetSpacing(1.0, 1.0, 1.25);
  image->SetOrigin(2.0, -1.0, 0.5);
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  const double direction[9] = { c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0 };
  image->SetDirectionMatrix(direction);
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(image->GetScalarPointer());
  size_t n = 0;
  for (int k = 0; k < 64; ++k)
  {
    for (int j = 0; j < 64; ++j)
    {
      for (int i = 0; i < 64; ++i, ++n)
      {
        const double ijk[3] = { i - 32.0, j - 32.0, k - 32.0 };
        values[n] = static_cast<float>(Ellipsoid(ijk));
      }
    }
  }
  return image;
}

enum PixelClass
{
  BACKGROUND = 0,
  SPHERE = 1,
  CUBE = 2,
  VOLUME = 3
};
const char* const kClassNames[4] = { "background", "sphere", "cube", "volume" };
constexpr double kBackground[3] = { 0.1, 0.45, 0.15 };

// Flat colours (lighting off) make the props' pixels exact; anything else is the volume's.
std::vector<int> Classify(vtkRenderWindow* window)
{
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(0, 0, kSize - 1, kSize - 1, 0, rgb);
  std::vector<int> classes(kSize * kSize, VOLUME);
  const double flat[3][3] = { { kBackground[0], kBackground[1], kBackground[2] }, { 1, 0, 0 },
    { 0, 0, 1 } };
  for (int p = 0; p < kSize * kSize; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      bool same = true;
      for (int ch = 0; ch < 3; ++ch)
      {
        same &= std::abs(rgb->GetValue(3 * p + ch) - 255.0 * flat[c][ch]) <= 3.0;
      }
      if (same)
      {
        classes[p] = c;
        break;
      }
    }
  }
  return classes;
}

double IoU(const std::vector<int>& a, const std::vector<int>& b, int c, int& countA, int& countB)
{
  int both = 0, either = 0;
  countA = countB = 0;
  for (size_t p = 0; p < a.size(); ++p)
  {
    countA += a[p] == c;
    countB += b[p] == c;
    both += a[p] == c && b[p] == c;
    either += a[p] == c || b[p] == c;
  }
  return either ? static_cast<double>(both) / either : 1.0;
}

struct Scene
{
  vtkSmartPointer<vtkImageData> Image;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkActor> Sphere, Cube;
  vtkNew<vtkGPUVolumeRayCastMapper> VTKMapper;

  explicit Scene(int start)
    : Image(Field(start))
  {
    this->VTKMapper->SetInputData(this->Image);
    this->VTKMapper->SetBlendModeToIsoSurface();
    this->VTKMapper->AutoAdjustSampleDistancesOff();
    this->VTKMapper->SetSampleDistance(0.1);
    this->Volume->SetMapper(this->VTKMapper);
    vtkNew<vtkColorTransferFunction> colour;
    colour->AddRGBPoint(-1.0, 1.0, 1.0, 1.0);
    colour->AddRGBPoint(1.0, 1.0, 1.0, 1.0);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(-100.0, 1.0);
    opacity->AddPoint(1.0, 1.0);
    this->Property->SetColor(colour);
    this->Property->SetScalarOpacity(opacity);
    this->Property->ShadeOn();
    this->Property->SetInterpolationTypeToLinear();
    this->Property->GetIsoSurfaceValues()->SetValue(0, 0.0);
    this->Volume->SetProperty(this->Property);
    this->Volume->SetPosition(3.0, -2.0, 4.0);
    this->Volume->SetOrientation(10.0, 25.0, 0.0);
    this->Renderer->AddVolume(this->Volume);
    this->Renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
    // The volume's world centre, from VTK's own bounds (extent start, direction, transform).
    double b[6];
    this->Volume->GetBounds(b);
    const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    auto flat = [](vtkActor* actor, vtkPolyDataAlgorithm* source, double r, double g, double bl)
    {
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputConnection(source->GetOutputPort());
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(r, g, bl);
      actor->GetProperty()->LightingOff();
    };
    // The camera looks along +y at the volume's centre: the sphere sits in front of the surface,
    // off its centre so both show; the cube stands behind it, wider than it.
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(c[0] + 8.0, c[1] - 40.0, c[2] + 4.0);
    sphere->SetRadius(7.0);
    sphere->SetThetaResolution(48);
    sphere->SetPhiResolution(48);
    flat(this->Sphere, sphere, 1, 0, 0);
    vtkNew<vtkCubeSource> cube;
    cube->SetCenter(c[0] - 12.0, c[1] + 45.0, c[2] - 6.0);
    cube->SetXLength(40.0);
    cube->SetYLength(4.0);
    cube->SetZLength(30.0);
    flat(this->Cube, cube, 0, 0, 1);
    this->Renderer->AddActor(this->Sphere);
    this->Renderer->AddActor(this->Cube);
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->SetFocalPoint(c);
    camera->SetPosition(c[0] + 10.0, c[1] - 110.0, c[2] + 15.0);
    camera->SetViewUp(0, 0, 1);
    camera->SetViewAngle(35.0);
    this->Renderer->ResetCameraClippingRange();
  }
};

vtkRenderWindow* WindowWith(vtkRenderer* renderer)
{
  vtkRenderWindow* window = SharedWindow(kSize, kSize);
  window->AddRenderer(renderer);
  return window;
}

std::vector<int> RenderWithVTK(Scene& scene)
{
  vtkRenderWindow* window = WindowWith(scene.Renderer);
  scene.Volume->SetMapper(scene.VTKMapper);
  window->Render();
  return Classify(window);
}

// Ours in the same vtkVolume, lit by a constant white environment, a few iterations.
vtkSmartPointer<vtkMCVolumeMapper> OurMapper(Scene& scene)
{
  auto mapper = vtkSmartPointer<vtkMCVolumeMapper>::New();
  mapper->SetInputData(scene.Image);
  vtkMCVolumeScene* s = mapper->GetScene();
  s->GetEnvironment()->SetConstantColor(1.0, 1.0, 1.0);
  s->GetSettings()->SetDiffuseSamples(2);
  s->GetSettings()->SetSpecularSamples(1);
  s->GetSettings()->SetAmbientOcclusionRays(2);
  s->GetSettings()->SetSubsurfacePrimarySamples(1);
  scene.Volume->SetMapper(mapper);
  return mapper;
}
} // namespace

class VTKScene : public ::testing::TestWithParam<int>
{
};

TEST_P(VTKScene, VolumeActorsAndBackgroundWhereVTKPutsThem)
{
  Scene scene(GetParam());
  const std::vector<int> theirs = RenderWithVTK(scene);
  auto mapper = OurMapper(scene);
  vtkRenderWindow* window = WindowWith(scene.Renderer);
  std::cout << "window multisamples: " << window->GetMultiSamples() << "\n";
  for (int i = 0; i < 2; ++i)
  {
    window->Render();
  }
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 2) << "a still scene accumulates";
  const std::vector<int> ours = Classify(window);
  for (int c = BACKGROUND; c <= VOLUME; ++c)
  {
    int countTheirs = 0, countOurs = 0;
    const double iou = IoU(theirs, ours, c, countTheirs, countOurs);
    std::cout << "extent start " << GetParam() << ", " << kClassNames[c] << ": VTK " << countTheirs
              << " pixels, ours " << countOurs << ", IoU " << iou << "\n";
    EXPECT_GT(countTheirs, 150) << kClassNames[c] << " should show in VTK's render";
    EXPECT_GE(iou, 0.95) << kClassNames[c];
  }

  // The depth our hits write lies on the surface: unprojected through the renderer, carried back
  // through the volume's matrix and the image's geometry, the field there is 0 within a voxel.
  vtkNew<vtkFloatArray> z;
  window->GetZbufferData(0, 0, kSize - 1, kSize - 1, z);
  vtkNew<vtkMatrix4x4> toVolume;
  vtkMatrix4x4::Invert(scene.Volume->GetMatrix(), toVolume);
  int checked = 0, off = 0;
  double worst = 0.0;
  for (int y = 0; y < kSize; ++y)
  {
    for (int x = 0; x < kSize; ++x)
    {
      const int p = y * kSize + x;
      // Inside the volume's pixels: at an edge, a multisampled prop's pixel blends into one that
      // reads as the volume's, and its depth may be the prop's.
      bool inside = x > 0 && y > 0 && x + 1 < kSize && y + 1 < kSize;
      for (int dy = -1; inside && dy <= 1; ++dy)
      {
        for (int dx = -1; dx <= 1; ++dx)
        {
          inside &= ours[p + dy * kSize + dx] == VOLUME && theirs[p + dy * kSize + dx] == VOLUME;
        }
      }
      if (!inside)
      {
        continue;
      }
      scene.Renderer->SetDisplayPoint(x + 0.5, y + 0.5, z->GetValue(p));
      scene.Renderer->DisplayToWorld();
      const double* w = scene.Renderer->GetWorldPoint();
      const double world[4] = { w[0] / w[3], w[1] / w[3], w[2] / w[3], 1.0 };
      double local[4];
      toVolume->MultiplyPoint(world, local);
      double ijk[3];
      scene.Image->TransformPhysicalPointToContinuousIndex(local, ijk);
      // Ellipsoid() takes coordinates relative to the voxels' middle (index 32 from the start).
      int* extent = scene.Image->GetExtent();
      const double centred[3] = { ijk[0] - extent[0] - 32.0, ijk[1] - extent[2] - 32.0,
        ijk[2] - extent[4] - 32.0 };
      // |f| over |grad f| is the distance to the surface in index units, to first order.
      double gradient = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        const double g = 2.0 * (centred[a] - kCentre[a]) / (kAxes[a] * kAxes[a]);
        gradient += g * g;
      }
      const double distance = std::abs(Ellipsoid(centred)) / std::sqrt(gradient);
      worst = std::max(worst, distance);
      ++checked;
      off += distance > 0.5;
    }
  }
  std::cout << "written depth: " << checked << " volume pixels, " << off
            << " more than 0.5 voxel off the surface, worst " << worst << " voxel\n";
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(off, 0);

  // Asked to show the environment, ours replaces the background colour and nothing else: the
  // props stay where they were.
  mapper->GetScene()->GetSettings()->ShowBackgroundOn();
  window->Render();
  const std::vector<int> shown = Classify(window);
  for (int c : { SPHERE, CUBE })
  {
    int countOurs = 0, countShown = 0;
    const double iou = IoU(ours, shown, c, countOurs, countShown);
    EXPECT_GE(iou, 0.99) << kClassNames[c] << " with the environment shown";
  }
  int backgroundLeft = 0, unused = 0;
  IoU(shown, shown, BACKGROUND, backgroundLeft, unused);
  EXPECT_EQ(backgroundLeft, 0) << "the environment (white) covers the renderer's background";
}

// The reference renders the same vtkVolume's scene (its matrix, the property's surface): its hits
// lie inside the volume's world bounds, where the GPU's lie.
TEST_P(VTKScene, ReferenceHitsWhereTheGPUHitsInsideTheWorldBounds)
{
  Scene scene(GetParam());
  auto mapper = OurMapper(scene);
  vtkRenderWindow* window = WindowWith(scene.Renderer);
  window->Render();
  auto reference = vtkSmartPointer<vtkMCVolumeReferenceRenderer>::New();
  reference->SetInputData(scene.Image);
  reference->SetVolumeProperty(scene.Property);
  reference->SetVolumeMatrix(scene.Volume->GetMatrix());
  reference->GetScene()->SetEnvironment(mapper->GetScene()->GetEnvironment());
  reference->GetScene()->SetSettings(mapper->GetScene()->GetSettings());
  reference->GetScene()->SetCamera(scene.Renderer->GetActiveCamera());
  reference->GetScene()->SetImageSize(kSize, kSize);
  reference->Update();
  ASSERT_TRUE(mapper->RenderLayers(scene.Renderer, scene.Volume, 1));
  vtkImageData* ref = reference->GetOutput();
  double bounds[6];
  scene.Volume->GetBounds(bounds);
  vtkDataArray* position = ref->GetPointData()->GetArray("hit.position");
  vtkDataArray* surface = ref->GetPointData()->GetArray("hit.surface");
  int hits = 0, outside = 0;
  for (vtkIdType p = 0; p < surface->GetNumberOfTuples(); ++p)
  {
    if (surface->GetTuple1(p) < 0)
    {
      continue;
    }
    ++hits;
    const double* x = position->GetTuple3(p);
    for (int a = 0; a < 3; ++a)
    {
      outside += x[a] < bounds[2 * a] - 1e-6 || x[a] > bounds[2 * a + 1] + 1e-6;
    }
  }
  std::cout << "reference: " << hits << " hits, " << outside << " coordinates outside bounds ("
            << bounds[0] << ".." << bounds[1] << ", " << bounds[2] << ".." << bounds[3] << ", "
            << bounds[4] << ".." << bounds[5] << ")\n";
  EXPECT_GT(hits, 2000);
  EXPECT_EQ(outside, 0);
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(mapper->GetLayers());
  compare->SetBaselineData(ref);
  compare->SetVoxelSize(1.0);
  EXPECT_TRUE(compare->CompareHits());
  std::cout << "GPU against reference: " << compare->GetNumberOfComparedPixels()
            << " hits, p99 position error " << compare->GetPositionErrorQuantile(0.99) << " voxel, "
            << compare->GetNumberOfMismatchedPixels() << " mismatched\n";
  EXPECT_GT(compare->GetNumberOfComparedPixels(), 2000);
  EXPECT_LT(compare->GetPositionErrorQuantile(0.99), 0.01);
  EXPECT_LE(compare->GetNumberOfMismatchedPixels(), compare->GetNumberOfComparedPixels() / 100);
}

// A negative extent start (vtkRTAnalyticSource, vtkExtractVOI, ParaView's pieces), one at 0 and a
// positive one.
INSTANTIATE_TEST_SUITE_P(ExtentStarts, VTKScene, ::testing::Values(-32, 0, 17));

namespace
{
// vtkRenderWindowInteractor's rates are 15 frames/s while dragging and 0.0001 when still; a
// desired rate of a million frames/s makes every frame interactive whatever the machine's speed.
constexpr double kStillRate = 1e-4, kDraggingRate = 1e6;

std::vector<unsigned char> Pixels(vtkRenderWindow* window)
{
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(0, 0, kSize - 1, kSize - 1, 0, rgb);
  return std::vector<unsigned char>(rgb->GetPointer(0), rgb->GetPointer(0) + 3 * kSize * kSize);
}
} // namespace

// While the window asks for more frames than a full iteration allows, each frame is an
// interactive one (a reduced plan at a reduced size) with the props where they were; a press
// without a move shows the still accumulation as it is; back at the still rate the full plan
// starts again and accumulates exactly as a mapper that never saw the interaction.
TEST(VTKSceneInteraction, InteractiveFramesThenTheStillPlanAsBefore)
{
  Scene scene(-32);
  auto mapper = OurMapper(scene);
  vtkRenderWindow* window = WindowWith(scene.Renderer);
  window->SetDesiredUpdateRate(kStillRate);
  window->Render();
  window->Render();
  EXPECT_FALSE(mapper->GetLastFrameInteractive());
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 2);
  const std::vector<int> still = Classify(window);

  window->SetDesiredUpdateRate(kDraggingRate);
  window->Render();
  EXPECT_FALSE(mapper->GetLastFrameInteractive()) << "nothing moved: the still frame stands";
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 2);

  vtkCamera* camera = scene.Renderer->GetActiveCamera();
  for (int frame = 0; frame < 6; ++frame)
  {
    camera->Azimuth(frame % 2 ? 4.0 : -4.0); // ends where it began
    window->Render();
    EXPECT_TRUE(mapper->GetLastFrameInteractive()) << "frame " << frame;
    EXPECT_GE(mapper->GetLastFrameScale(), 1.0);
    EXPECT_LE(mapper->GetLastFrameScale(), 8.0);
  }
  EXPECT_NE(mapper->GetStatistics()->GetPlanDescription().find("ao: left out"), std::string::npos)
    << mapper->GetStatistics()->GetPlanDescription();
  const std::vector<int> interactive = Classify(window);
  int theirs = 0, ours = 0;
  const double sphere = IoU(still, interactive, SPHERE, theirs, ours);
  const double volume = IoU(still, interactive, VOLUME, theirs, ours);
  std::cout << "interactive frame at scale " << mapper->GetLastFrameScale() << ": sphere IoU "
            << sphere << ", volume IoU " << volume << " against the still frame\n";
  EXPECT_GE(sphere, 0.99) << "the prop in front is never drawn over";
  EXPECT_GE(volume, 0.85) << "the volume's silhouette at the reduced size";

  window->SetDesiredUpdateRate(kStillRate);
  for (int i = 0; i < 3; ++i)
  {
    window->Render();
    EXPECT_FALSE(mapper->GetLastFrameInteractive());
  }
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 3) << "the full plan, from scratch";
  EXPECT_NE(mapper->GetStatistics()->GetPlanDescription().find("ao: runs"), std::string::npos);
  const std::vector<unsigned char> after = Pixels(window);

  // A mapper that never saw the interaction, three still frames of the same view.
  auto fresh = OurMapper(scene);
  for (int i = 0; i < 3; ++i)
  {
    window->Render();
  }
  const std::vector<unsigned char> plain = Pixels(window);
  int differ = 0;
  for (size_t i = 0; i < plain.size(); ++i)
  {
    differ += std::abs(plain[i] - after[i]) > 1;
  }
  EXPECT_EQ(differ, 0) << "the still accumulation after the interaction is the plain one";
}
