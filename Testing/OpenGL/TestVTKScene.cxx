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
#include "mcvShading.h"

#include "vtkActor.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkCubeSource.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeIsosurface.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMatrix3x3.h"
#include "vtkOpenGLRenderer.h"
#include "vtkPBRIrradianceTexture.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"
#include "vtkTexture.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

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

  explicit Scene(int start, bool parallel = false)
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
    camera->SetParallelProjection(parallel);
    camera->SetParallelScale(38.0);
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

// The image's extent start, and whether the camera projects in parallel.
class VTKScene : public ::testing::TestWithParam<std::tuple<int, bool>>
{
};

TEST_P(VTKScene, VolumeActorsAndBackgroundWhereVTKPutsThem)
{
  Scene scene(std::get<0>(GetParam()), std::get<1>(GetParam()));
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
    std::cout << "extent start " << std::get<0>(GetParam())
              << (std::get<1>(GetParam()) ? " parallel" : " perspective") << ", " << kClassNames[c]
              << ": VTK " << countTheirs << " pixels, ours " << countOurs << ", IoU " << iou
              << "\n";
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
  Scene scene(std::get<0>(GetParam()), std::get<1>(GetParam()));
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
// positive one; perspective and parallel cameras (window depth is linear in the latter).
INSTANTIATE_TEST_SUITE_P(
  ExtentStarts, VTKScene, ::testing::Combine(::testing::Values(-32, 0, 17), ::testing::Bool()));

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

namespace
{
// A light from direction kLight (world, +Z up) over a dim uniform sky, as an equirectangular
// image: `vtkConvention` lays it out as VTK's image-based lighting reads a texture with the
// renderer's environment up +Z and right +X (mcv::RendererEnvironmentTexCoord), otherwise as
// vtkMCVolumeEnvironment reads a map (mcvEquirectToDirection). The same light, two layouts.
const glm::dvec3 kLight = glm::normalize(glm::dvec3(1.0, -0.6, 0.5));

double LightRadiance(const glm::dvec3& d)
{
  return 0.02 + 3.0 * std::exp(25.0 * (glm::dot(d, kLight) - 1.0));
}

vtkSmartPointer<vtkImageData> LightMap(bool vtkConvention)
{
  const int width = 256, height = 128;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_FLOAT, 3);
  auto* texels = static_cast<float*>(image->GetScalarPointer());
  const glm::dvec3 up(0, 0, 1), right(1, 0, 0), front = glm::cross(right, up);
  for (int row = 0; row < height; ++row)
  {
    for (int x = 0; x < width; ++x)
    {
      const double s = (x + 0.5) / width, t = (row + 0.5) / height;
      glm::dvec3 d;
      if (vtkConvention)
      {
        // Row `row` from the bottom at t: the frame's c from (s, t), then world.
        const double theta = (s - 0.5) * 2.0 * M_PI, phi = (t - 0.5) * M_PI;
        const glm::dvec3 c(
          std::cos(phi) * std::cos(theta), std::sin(phi), std::cos(phi) * std::sin(theta));
        d = c.x * right + c.y * up + c.z * front;
      }
      else
      {
        // vtkMCVolumeEnvironment's rows run top to bottom in its parameterisation, whatever it
        // is (the shared model's mcvEquirectToDirection).
        const mcv::vec3 w = mcv::mcvEquirectToDirection(
          mcv::vec2(static_cast<float>(s), static_cast<float>(1.0 - t)), 0.0f);
        d = glm::dvec3(w.x, w.y, w.z);
      }
      for (int c = 0; c < 3; ++c)
      {
        texels[3 * (row * width + x) + c] = static_cast<float>(LightRadiance(d));
      }
    }
  }
  return image;
}

// The centroid, relative to the image centre, of the brightest 3 % of the pixels that are not the
// background colour.
std::array<double, 2> BrightCentroid(vtkRenderWindow* window)
{
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(0, 0, kSize - 1, kSize - 1, 0, rgb);
  std::vector<std::pair<double, int>> lit;
  for (int p = 0; p < kSize * kSize; ++p)
  {
    const double luma = rgb->GetValue(3 * p) + rgb->GetValue(3 * p + 1) + rgb->GetValue(3 * p + 2);
    if (luma > 3.0)
    {
      lit.emplace_back(luma, p);
    }
  }
  std::sort(lit.rbegin(), lit.rend());
  const size_t n = std::max<size_t>(1, lit.size() * 3 / 100);
  std::array<double, 2> c = { 0.0, 0.0 };
  for (size_t i = 0; i < n; ++i)
  {
    c[0] += (lit[i].second % kSize - 0.5 * kSize) / n;
    c[1] += (lit[i].second / kSize - 0.5 * kSize) / n;
  }
  return c;
}

// The light as a cube map's six faces for VTK: face f's texel (i, j), j counted from the first
// row as OpenGL receives it, looks along OpenGL's direction for that face and st (written out here,
// independent of mcvCubeMapFace), in the renderer's frame (up +Z, right +X).
vtkSmartPointer<vtkImageData> LightFace(int face, int size)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(size, size, 1);
  image->AllocateScalars(VTK_FLOAT, 3);
  auto* texels = static_cast<float*>(image->GetScalarPointer());
  const glm::dvec3 up(0, 0, 1), right(1, 0, 0), front = glm::cross(right, up);
  for (int j = 0; j < size; ++j)
  {
    for (int i = 0; i < size; ++i)
    {
      const double a = 2.0 * (i + 0.5) / size - 1.0, b = 2.0 * (j + 0.5) / size - 1.0;
      const glm::dvec3 faces[6] = { { 1, -b, -a }, { -1, -b, a }, { a, 1, b }, { a, -1, -b },
        { a, -b, 1 }, { -a, -b, -1 } };
      const glm::dvec3 c = glm::normalize(faces[face]);
      const glm::dvec3 d = c.x * right + c.y * up + c.z * front;
      for (int k = 0; k < 3; ++k)
      {
        texels[3 * (j * size + i) + k] = static_cast<float>(LightRadiance(d));
      }
    }
  }
  return image;
}
} // namespace

// The renderer's image-based lighting, equirectangular (false) or a cube map (true), lights the
// volume where the scene keeps its default environment: the layers equal, within their noise,
// those under the same light given as an MCVolume environment; and the volume is lit from the side
// VTK's own PBR sphere is lit from under that texture (so meshes and volume share one light, in
// VTK's convention).
class VTKSceneLight : public ::testing::TestWithParam<bool>
{
};

TEST_P(VTKSceneLight, TheRenderersImageBasedLightingLightsTheVolume)
{
  vtkRenderWindow* window = SharedWindow(kSize, kSize);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  renderer->SetBackground(0, 0, 0);
  vtkNew<vtkTexture> texture;
  if (GetParam())
  {
    texture->CubeMapOn();
    for (int face = 0; face < 6; ++face)
    {
      texture->SetInputData(face, LightFace(face, 64));
    }
    // VTK cannot take a cube map's spherical harmonics and integrates an irradiance texture
    // instead: 55 s on llvmpipe at its default size and step, 2 s at these.
    vtkPBRIrradianceTexture* irradiance =
      vtkOpenGLRenderer::SafeDownCast(renderer)->GetEnvMapIrradiance();
    irradiance->SetIrradianceSize(16);
    irradiance->SetIrradianceStep(0.1);
  }
  else
  {
    texture->SetInputData(LightMap(true));
  }
  // HDR texels as they are (VTK's default maps non-8-bit scalars through a lookup table, and
  // for a cube map its mapping reuses one buffer for the six faces: a use after free).
  texture->SetColorModeToDirectScalars();
  texture->InterpolateOn();
  texture->MipmapOn();
  renderer->UseImageBasedLightingOn();
  renderer->SetEnvironmentTexture(texture);
  renderer->SetEnvironmentUp(0, 0, 1);
  renderer->SetEnvironmentRight(1, 0, 0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0, -150, 0);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30);

  // VTK's PBR sphere under the texture: where is it brightest?
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(25.0);
  sphere->SetThetaResolution(96);
  sphere->SetPhiResolution(96);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> pbr;
  pbr->SetMapper(sphereMapper);
  pbr->GetProperty()->SetInterpolationToPBR();
  pbr->GetProperty()->SetMetallic(0.0);
  pbr->GetProperty()->SetRoughness(1.0);
  renderer->AddActor(pbr);
  renderer->ResetCameraClippingRange();
  window->Render();
  const std::array<double, 2> vtkLit = BrightCentroid(window);
  renderer->RemoveActor(pbr);

  // Ours, on a sphere phantom of the same size, the scene's environment untouched.
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 64, 1.0);
  auto lit = vtkSmartPointer<vtkMCVolumeMapper>::New();
  lit->SetInputConnection(phantom->GetOutputPort());
  lit->GetScene()->AddIsosurface(Surface(500.0, 0.8));
  vtkMCVolumeRenderSettings* s = lit->GetScene()->GetSettings();
  s->SetDiffuseSamples(16);
  s->SetSpecularSamples(0);
  s->SetAmbientOcclusionRays(0);
  s->SetSubsurfacePrimarySamples(0);
  ASSERT_TRUE(lit->GetScene()->HasDefaultEnvironment());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(lit);
  renderer->AddVolume(volume);
  renderer->ResetCameraClippingRange();
  window->SetDesiredUpdateRate(1e-4);
  for (int i = 0; i < 4; ++i)
  {
    window->Render();
  }
  const std::array<double, 2> oursLit = BrightCentroid(window);
  std::cout << "brightest 3 % of the sphere, from the image centre: VTK's PBR actor (" << vtkLit[0]
            << ", " << vtkLit[1] << ") px, our volume (" << oursLit[0] << ", " << oursLit[1]
            << ") px; the light points right (+x) and up (+z)\n";
  // The light's direction seen from the camera: right and up of the sphere's centre.
  // A mirrored environment would put ours 125 degrees away. (How far out the highlight sits
  // differs: VTK's PBR reads a prefiltered irradiance, ours integrates the map.)
  const double angle = std::abs(std::remainder(
    std::atan2(oursLit[1], oursLit[0]) - std::atan2(vtkLit[1], vtkLit[0]), 2.0 * M_PI));
  std::cout << "their directions differ by " << angle * 180.0 / M_PI << " degrees\n";
  EXPECT_GT(vtkLit[0], 5.0);
  EXPECT_GT(vtkLit[1], 3.0);
  EXPECT_GT(std::hypot(oursLit[0], oursLit[1]), 10.0);
  EXPECT_LT(angle, 10.0 * M_PI / 180.0) << "lit from the side VTK lights its actors from";

  // Offline: the same layers as under the same light given as an MCVolume environment.
  ASSERT_TRUE(lit->RenderLayers(renderer, volume, 8));
  vtkNew<vtkImageData> underIBL;
  underIBL->DeepCopy(lit->GetLayers());
  auto given = vtkSmartPointer<vtkMCVolumeMapper>::New();
  given->SetInputConnection(phantom->GetOutputPort());
  given->GetScene()->AddIsosurface(lit->GetScene()->GetIsosurface(0));
  vtkNew<vtkMCVolumeRenderSettings> settings;
  settings->DeepCopy(s);
  settings->SetSeed(s->GetSeed() + 1);
  given->GetScene()->SetSettings(settings);
  given->GetScene()->GetEnvironment()->SetEquirectangularMap(LightMap(false));
  volume->SetMapper(given);
  ASSERT_TRUE(given->RenderLayers(renderer, volume, 8));
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(underIBL);
  compare->SetBaselineData(given->GetLayers());
  const bool same = compare->Compare();
  std::cout << "under the renderer's texture against the same light as an environment:\n"
            << compare->GetReport();
  EXPECT_TRUE(same) << compare->GetReport();

  // A texture it cannot read (no image) is named in a warning, and the sky lights the volume.
  volume->SetMapper(lit);
  vtkNew<vtkTexture> empty;
  renderer->SetEnvironmentTexture(empty);
  std::string warning;
  vtkNew<vtkCallbackCommand> catcher;
  catcher->SetClientData(&warning);
  catcher->SetCallback([](vtkObject*, unsigned long, void* data, void* text)
    { *static_cast<std::string*>(data) = static_cast<const char*>(text); });
  lit->AddObserver(vtkCommand::WarningEvent, catcher);
  EXPECT_TRUE(lit->RenderLayers(renderer, volume, 1));
  EXPECT_NE(warning.find("has no input image"), std::string::npos) << warning;
  EXPECT_NE(warning.find("lit by the sky"), std::string::npos) << warning;
  // ... and one holding a NaN, by name; the render's layers stay finite.
  auto poisoned = LightMap(true);
  static_cast<float*>(poisoned->GetScalarPointer())[7] = std::nanf("");
  vtkNew<vtkTexture> nan;
  nan->SetInputData(poisoned);
  renderer->SetEnvironmentTexture(nan);
  warning.clear();
  EXPECT_TRUE(lit->RenderLayers(renderer, volume, 1));
  EXPECT_NE(warning.find("non-finite texel"), std::string::npos) << warning;
  renderer->RemoveVolume(volume);
}

INSTANTIATE_TEST_SUITE_P(Textures, VTKSceneLight, ::testing::Bool());

namespace
{
// A sphere phantom's mapper of diffuse colour `kd` under a constant white light, in a vtkVolume
// at `position`.
struct ColouredSphere
{
  vtkSmartPointer<vtkMCVolumeMapper> Mapper = vtkSmartPointer<vtkMCVolumeMapper>::New();
  vtkNew<vtkVolume> Volume;

  ColouredSphere(vtkAlgorithm* phantom, double r, double g, double b, double x, double y)
  {
    this->Mapper->SetInputConnection(phantom->GetOutputPort());
    auto surface = Surface(500.0, 0.8);
    surface->SetDiffuse(r, g, b);
    this->Mapper->GetScene()->AddIsosurface(surface);
    this->Mapper->GetScene()->GetEnvironment()->SetConstantColor(1.0, 1.0, 1.0);
    vtkMCVolumeRenderSettings* s = this->Mapper->GetScene()->GetSettings();
    s->SetDiffuseSamples(2);
    s->SetSpecularSamples(0);
    s->SetAmbientOcclusionRays(0);
    s->SetSubsurfacePrimarySamples(0);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetPosition(x, y, 0.0);
  }
};

// Pixels whose red (channel 0) or blue (channel 2) clearly dominates: which sphere they show.
std::vector<int> Dominant(vtkRenderWindow* window, int x0, int width)
{
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(x0, 0, x0 + width - 1, kSize - 1, 0, rgb);
  std::vector<int> classes(static_cast<size_t>(width) * kSize, BACKGROUND);
  for (size_t p = 0; p < classes.size(); ++p)
  {
    const int r = rgb->GetValue(3 * p), b = rgb->GetValue(3 * p + 2);
    classes[p] = r > b + 20 ? SPHERE : (b > r + 20 ? CUBE : BACKGROUND);
  }
  return classes;
}

void LookFromTheFront(vtkRenderer* renderer, double azimuth)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(6, 10, 0);
  camera->SetPosition(6, -110, 10);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(35);
  camera->Azimuth(azimuth);
  renderer->ResetCameraClippingRange();
}
} // namespace

// Two volumes in one renderer hide each other by depth, in either drawing order: the front
// sphere (red) shows whole, the one behind (blue) only where the front one does not cover it.
TEST(VTKSceneViews, TwoVolumesHideEachOtherByDepth)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 33);
  auto render = [&](bool redFirst, bool withBlue, bool withRed)
  {
    ColouredSphere red(phantom, 0.9, 0.1, 0.1, 0.0, 0.0), blue(phantom, 0.1, 0.1, 0.9, 12.0, 25.0);
    vtkRenderWindow* window = SharedWindow(kSize, kSize);
    vtkNew<vtkRenderer> renderer;
    window->AddRenderer(renderer);
    renderer->SetBackground(0, 0, 0);
    for (ColouredSphere* s : redFirst ? std::array<ColouredSphere*, 2>{ &red, &blue }
                                      : std::array<ColouredSphere*, 2>{ &blue, &red })
    {
      if ((s == &red && withRed) || (s == &blue && withBlue))
      {
        renderer->AddVolume(s->Volume);
      }
    }
    LookFromTheFront(renderer, 0.0);
    window->SetDesiredUpdateRate(kStillRate);
    window->Render();
    window->Render();
    return Dominant(window, 0, kSize);
  };
  const std::vector<int> redThenBlue = render(true, true, true);
  const std::vector<int> blueThenRed = render(false, true, true);
  const std::vector<int> redAlone = render(true, false, true);
  const std::vector<int> blueAlone = render(true, true, false);
  int a = 0, b = 0;
  const double orderRed = IoU(redThenBlue, blueThenRed, SPHERE, a, b);
  const double orderBlue = IoU(redThenBlue, blueThenRed, CUBE, a, b);
  const double wholeRed = IoU(redThenBlue, redAlone, SPHERE, a, b);
  int blueShown = 0, blueWhole = 0;
  IoU(redThenBlue, blueAlone, CUBE, blueShown, blueWhole);
  std::cout << "two volumes: red IoU between drawing orders " << orderRed << ", blue " << orderBlue
            << "; red against red alone " << wholeRed << "; blue shows " << blueShown << " of its "
            << blueWhole << " pixels\n";
  EXPECT_GE(orderRed, 0.99);
  EXPECT_GE(orderBlue, 0.99);
  EXPECT_GE(wholeRed, 0.99) << "the front volume is never drawn over";
  EXPECT_LT(blueShown, blueWhole * 9 / 10) << "the one behind is partly hidden";
  EXPECT_GT(blueShown, blueWhole / 4);
}

// Two viewports of one window, each with its own mapper over one shared scene: both accumulate,
// and each shows what a window of its own shows.
TEST(VTKSceneViews, TwoViewportsAccumulateSideBySide)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 33);
  ColouredSphere left(phantom, 0.9, 0.1, 0.1, 0.0, 0.0), right(phantom, 0.9, 0.1, 0.1, 0.0, 0.0);
  right.Mapper->SetScene(left.Mapper->GetScene());
  vtkRenderWindow* window = SharedWindow(2 * kSize, kSize);
  vtkNew<vtkRenderer> leftView, rightView;
  leftView->SetViewport(0.0, 0.0, 0.5, 1.0);
  rightView->SetViewport(0.5, 0.0, 1.0, 1.0);
  leftView->AddVolume(left.Volume);
  rightView->AddVolume(right.Volume);
  LookFromTheFront(leftView, 0.0);
  LookFromTheFront(rightView, 40.0);
  window->AddRenderer(leftView);
  window->AddRenderer(rightView);
  window->SetDesiredUpdateRate(kStillRate);
  for (int i = 0; i < 3; ++i)
  {
    window->Render();
  }
  EXPECT_EQ(left.Mapper->GetStatistics()->GetIterations(), 3);
  EXPECT_EQ(right.Mapper->GetStatistics()->GetIterations(), 3);
  const std::vector<int> shared[2] = { Dominant(window, 0, kSize), Dominant(window, kSize, kSize) };
  for (int side = 0; side < 2; ++side)
  {
    ColouredSphere alone(phantom, 0.9, 0.1, 0.1, 0.0, 0.0);
    vtkRenderWindow* own = SharedWindow(kSize, kSize);
    vtkNew<vtkRenderer> view;
    view->AddVolume(alone.Volume);
    LookFromTheFront(view, side ? 40.0 : 0.0);
    own->AddRenderer(view);
    for (int i = 0; i < 3; ++i)
    {
      own->Render();
    }
    int a = 0, b = 0;
    const double iou = IoU(shared[side], Dominant(own, 0, kSize), SPHERE, a, b);
    std::cout << (side ? "right" : "left") << " viewport against a window of its own: IoU " << iou
              << " (" << a << " and " << b << " pixels)\n";
    EXPECT_GE(iou, 0.99);
    EXPECT_GT(a, 1000);
  }
}

// A layered renderer (layer 1) over a renderer of meshes (layer 0): VTK clears only the upper
// layer's depth, so the volume overlays the lower layer, whose pixels stay wherever the volume
// misses.
TEST(VTKSceneViews, ALayeredRendererOverlaysTheLayerBelow)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 33);
  vtkRenderWindow* window = SharedWindow(kSize, kSize);
  window->SetNumberOfLayers(2);
  vtkNew<vtkRenderer> below;
  below->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  vtkNew<vtkCubeSource> slab;
  slab->SetCenter(6, 10, 0);
  slab->SetXLength(30);
  slab->SetYLength(2);
  slab->SetZLength(8);
  vtkNew<vtkPolyDataMapper> slabMapper;
  slabMapper->SetInputConnection(slab->GetOutputPort());
  vtkNew<vtkActor> bar;
  bar->SetMapper(slabMapper);
  bar->GetProperty()->SetColor(0, 0, 1);
  bar->GetProperty()->LightingOff();
  below->AddActor(bar);
  LookFromTheFront(below, 0.0);
  window->AddRenderer(below);
  window->SetDesiredUpdateRate(kStillRate);
  window->Render();
  const std::vector<int> alone = Classify(window);

  ColouredSphere sphere(phantom, 0.9, 0.9, 0.9, 6.0, 10.0);
  vtkNew<vtkRenderer> above;
  above->SetLayer(1);
  above->SetActiveCamera(below->GetActiveCamera());
  above->AddVolume(sphere.Volume);
  window->AddRenderer(above);
  window->Render();
  window->Render();
  EXPECT_EQ(sphere.Mapper->GetStatistics()->GetIterations(), 2);
  const std::vector<int> layered = Classify(window);
  int volume = 0, kept = 0, changed = 0, covered = 0;
  for (size_t p = 0; p < layered.size(); ++p)
  {
    if (layered[p] == VOLUME)
    {
      ++volume;
      covered += alone[p] == CUBE;
    }
    else
    {
      kept += layered[p] == alone[p];
      changed += layered[p] != alone[p];
    }
  }
  std::cout << "layered: " << volume << " volume pixels (" << covered << " over the bar), " << kept
            << " of the layer below kept, " << changed << " changed\n";
  EXPECT_GT(volume, 1000);
  EXPECT_GT(covered, 50) << "the upper layer is drawn over the lower one's props";
  EXPECT_EQ(changed, 0);
  window->SetNumberOfLayers(1);
}

namespace
{
// A camera at the origin looking along +X with +Z up: its right is -Y, the way a view turns
// when it turns right (clockwise seen from above).
vtkSmartPointer<vtkCamera> HorizonCamera()
{
  return Camera({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, 60.0);
}

// Only the environment: a sphere phantom far behind the camera, the environment shown.
vtkSmartPointer<vtkMCVolumeReferenceRenderer> BackgroundOnly(vtkMCVolumeEnvironment* light)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SPHERE, 9);
  auto ref = Renderer(phantom, HorizonCamera(), 64);
  ref->GetScene()->AddIsosurface(Surface(500.0));
  ref->GetScene()->GetSettings()->ShowBackgroundOn();
  ref->GetScene()->SetEnvironment(light);
  vtkNew<vtkMatrix4x4> behind;
  behind->SetElement(0, 3, -1000.0);
  ref->SetVolumeMatrix(behind);
  return ref;
}

// The image column (0 left) where the composite's channel `c` peaks along the middle row.
int PeakColumn(vtkImageData* layers, int c)
{
  vtkDataArray* composite = layers->GetPointData()->GetArray("composite");
  int best = -1;
  double peak = 0.0;
  for (int x = 0; x < 64; ++x)
  {
    const double v = composite->GetComponent(32 * 64 + x, c);
    if (v > peak)
    {
      peak = v;
      best = x;
    }
  }
  return best;
}
} // namespace

// Probes as photographed (Documentation/Model.md, "Environment"): seen from inside, a panorama
// reads left to right as the view turns right. A map with a red mark right of its middle column
// and a green one left of it, seen along +X (the middle column): both renderers show the red mark
// right of the image's centre and the green one left of it. And a shared probe's horizon, as
// rendered, follows the file's columns in that order, not their mirror.
TEST(VTKSceneLight, ProbesAsPhotographed)
{
  const int width = 128, height = 64;
  vtkNew<vtkImageData> map;
  map->SetDimensions(width, height, 1);
  map->AllocateScalars(VTK_FLOAT, 3);
  auto* texels = static_cast<float*>(map->GetScalarPointer());
  std::fill(texels, texels + 3 * width * height, 0.0f);
  for (int row = height / 2 - 3; row < height / 2 + 3; ++row)
  {
    for (int dx = -2; dx <= 2; ++dx)
    {
      texels[3 * (row * width + width / 2 + 10 + dx)] = 50.0f;     // red, right of the middle
      texels[3 * (row * width + width / 2 - 10 + dx) + 1] = 50.0f; // green, left of it
    }
  }
  vtkNew<vtkMCVolumeEnvironment> marks;
  ASSERT_TRUE(marks->SetEquirectangularMap(map));
  auto ref = BackgroundOnly(marks);
  ref->Update();
  std::string error;
  auto gpu = RenderOnGPU(ref, 1, 0, error);
  ASSERT_TRUE(gpu) << error;
  for (vtkImageData* layers : { ref->GetOutput(), gpu.Get() })
  {
    const int red = PeakColumn(layers, 0), green = PeakColumn(layers, 1);
    std::cout << (layers == gpu.Get() ? "GPU" : "reference") << ": red mark at column " << red
              << ", green at " << green << " of 64\n";
    EXPECT_GT(red, 32) << "the mark right of the map's middle shows right of the view";
    EXPECT_GE(green, 0);
    EXPECT_LT(green, 32);
  }

  // Grace's horizon: the rendered middle row against the file's horizon row at each pixel's
  // azimuth phi, read as photographed (u = 1/2 - phi / 2pi) and mirrored (u = 1/2 + phi / 2pi).
  vtkNew<vtkMCVolumeEnvironment> grace;
  vtkNew<vtkMCVolumeEnvironmentReader> reader;
  reader->SetFileName((std::string(MCV_DATA_DIR) + "/envmaps/grace.hdr").c_str());
  if (!reader->Load(grace))
  {
    GTEST_SKIP() << reader->GetErrorMessage();
  }
  int size[2];
  std::vector<float> rgb;
  ASSERT_TRUE(grace->GetEquirectangularTexels(size, rgb));
  auto probe = BackgroundOnly(grace);
  probe->Update();
  vtkDataArray* composite = probe->GetOutput()->GetPointData()->GetArray("composite");
  const double half = std::tan(30.0 * M_PI / 180.0);
  double photographed = 0.0, mirrored = 0.0, total = 0.0;
  for (int x = 0; x < 64; ++x)
  {
    // The pixel's ray: forward +X, right -Y.
    const double across = ((x + 0.5) / 64.0 * 2.0 - 1.0) * half;
    const double phi = std::atan2(-across, 1.0);
    auto fileAt = [&](double u)
    {
      const int column = std::clamp(static_cast<int>(u * size[0]), 0, size[0] - 1);
      return rgb[3 * (static_cast<size_t>(size[1] / 2) * size[0] + column) + 1];
    };
    const double shown = composite->GetComponent(32 * 64 + x, 1);
    photographed += std::abs(shown - fileAt(0.5 - phi / (2.0 * M_PI)));
    mirrored += std::abs(shown - fileAt(0.5 + phi / (2.0 * M_PI)));
    total += shown;
  }
  std::cout << "grace's horizon: mean |rendered - file| " << photographed / 64
            << " as photographed, " << mirrored / 64 << " mirrored (mean radiance " << total / 64
            << ")\n";
  EXPECT_LT(photographed, 0.5 * mirrored);
}

// An interactive frame of a translucent skin over bone (the presets) is about as bright as the
// still frames: its plan keeps one sample of the light beneath the skin, without which the skin
// shows only its Fresnel share of beauty (nearly black).
TEST(VTKSceneInteraction, ATranslucentSkinKeepsItsBrightnessWhileDragging)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 48);
  vtkNew<vtkMCVolumeMapper> mapper;
  mapper->SetInputConnection(phantom->GetOutputPort());
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkMCVolumeIsosurface> surface;
    surface->ApplyPreset(vtkMCVolumeIsosurface::DefaultPreset(k, 2));
    surface->SetValue(k ? 1500.0 : 500.0);
    mapper->GetScene()->AddIsosurface(surface);
  }
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  vtkRenderWindow* window = SharedWindow(kSize, kSize);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  window->AddRenderer(renderer);
  LookFromTheFront(renderer, 0.0);
  renderer->GetActiveCamera()->SetFocalPoint(0, 0, 0);
  renderer->ResetCameraClippingRange();
  auto brightness = [&]
  {
    vtkNew<vtkUnsignedCharArray> rgb;
    window->GetPixelData(0, 0, kSize - 1, kSize - 1, 0, rgb);
    double sum = 0.0;
    int lit = 0;
    for (vtkIdType p = 0; p < kSize * kSize; ++p)
    {
      const int v = rgb->GetValue(3 * p) + rgb->GetValue(3 * p + 1) + rgb->GetValue(3 * p + 2);
      sum += v;
      lit += v > 0;
    }
    return std::make_pair(sum / std::max(lit, 1), lit);
  };
  window->SetDesiredUpdateRate(kStillRate);
  window->Render();
  window->Render();
  const auto still = brightness();
  window->SetDesiredUpdateRate(kDraggingRate);
  renderer->GetActiveCamera()->Azimuth(3.0);
  window->Render();
  ASSERT_TRUE(mapper->GetLastFrameInteractive());
  const auto dragged = brightness();
  std::cout << "translucent skin: mean of the volume's pixels " << still.first << " still, "
            << dragged.first << " in an interactive frame at scale " << mapper->GetLastFrameScale()
            << "\n";
  ASSERT_GT(still.second, 500);
  EXPECT_GT(dragged.first, 0.75 * still.first);
  EXPECT_LT(dragged.first, 1.33 * still.first);
}
