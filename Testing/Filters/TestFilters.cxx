// Filters: the EXR layer writer (channel names, row order, header, no partial file), the
// environment's parameterisations (equirectangular orientation and rotation, cube faces), the
// environment reader's errors, and the phantoms' fields.
#include "vtkCallbackCommand.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMCVolumeEXRReader.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkMCVolumeStudioEnvironmentSource.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{
vtkSmartPointer<vtkFloatArray> Array(const char* name, int components, vtkIdType n, float base)
{
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      a->SetComponent(i, c, base + 10.0f * i + c);
    }
  }
  return a;
}

std::string TempPath(const char* name)
{
  return "/tmp/mcv-test-" + std::to_string(::getpid()) + "-" + name;
}

// An equirectangular image whose rows (top to bottom) have the values 0, 1, 2, ... in red and
// whose columns have their index in green.
vtkSmartPointer<vtkImageData> Equirect(int w, int h)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  auto rgb = vtkSmartPointer<vtkFloatArray>::New();
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(w * h);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const float v[3] = { static_cast<float>(h - 1 - y), static_cast<float>(x), 1.0f };
      rgb->SetTypedTuple(y * w + x, v); // VTK row 0 is the bottom
    }
  }
  image->GetPointData()->SetScalars(rgb);
  return image;
}
} // namespace

TEST(FiltersEXRWriter, ChannelsRowOrderAndHeader)
{
  const int W = 3, H = 2;
  vtkNew<vtkImageData> layers;
  layers->SetDimensions(W, H, 1);
  layers->GetPointData()->AddArray(Array("hit.depth", 1, W * H, 0.0f));
  layers->GetPointData()->AddArray(Array("hit.normal", 3, W * H, 100.0f));
  layers->GetPointData()->AddArray(Array("beauty.diffuse.var", 3, W * H, 200.0f));
  layers->GetPointData()->AddArray(Array("composite", 4, W * H, 300.0f));
  vtkNew<vtkIntArray> samples;
  samples->SetName("ao.samples");
  samples->InsertNextValue(32);
  layers->GetFieldData()->AddArray(samples);
  const std::string path = TempPath("layers.exr");
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(layers);
  writer->AddHeaderString("renderer", "reference");
  writer->Write();
  ASSERT_EQ(writer->GetErrorCode(), 0u);

  Imf::InputFile file(path.c_str());
  std::set<std::string> names;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
  {
    names.insert(it.name());
  }
  const std::set<std::string> expected = { "hit.depth.Z", "hit.normal.X", "hit.normal.Y",
    "hit.normal.Z", "beauty.diffuse.var.R", "beauty.diffuse.var.G", "beauty.diffuse.var.B",
    "composite.R", "composite.G", "composite.B", "composite.A", "R", "G", "B", "A" };
  EXPECT_EQ(names, expected);
  EXPECT_EQ(file.header().typedAttribute<Imf::IntAttribute>("mcvolume/ao.samples").value(), 32);
  EXPECT_EQ(
    file.header().typedAttribute<Imf::StringAttribute>("mcvolume/renderer").value(), "reference");
  std::vector<float> depth(W * H), normalY(W * H);
  Imf::FrameBuffer fb;
  fb.insert("hit.depth.Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(depth.data()), 4, 4 * W));
  fb.insert(
    "hit.normal.Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(normalY.data()), 4, 4 * W));
  file.setFrameBuffer(fb);
  file.readPixels(0, H - 1);
  // EXR row 0 is the top: VTK's row H - 1.
  for (int y = 0; y < H; ++y)
  {
    for (int x = 0; x < W; ++x)
    {
      const int vtkIndex = (H - 1 - y) * W + x;
      EXPECT_FLOAT_EQ(depth[y * W + x], 10.0f * vtkIndex);
      EXPECT_FLOAT_EQ(normalY[y * W + x], 100.0f + 10.0f * vtkIndex + 1);
    }
  }
  std::remove(path.c_str());
}

TEST(FiltersEXRWriter, UnwritablePathIsAnErrorWithoutPartialFile)
{
  vtkNew<vtkImageData> layers;
  layers->SetDimensions(2, 2, 1);
  layers->GetPointData()->AddArray(Array("composite", 4, 4, 0.0f));
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetFileName("/nonexistent-mcv-dir/out.exr");
  writer->SetInputData(layers);
  writer->GlobalWarningDisplayOff();
  writer->Write();
  writer->GlobalWarningDisplayOn();
  EXPECT_NE(writer->GetErrorCode(), 0u);
  EXPECT_NE(::access("/nonexistent-mcv-dir", F_OK), 0);
  EXPECT_EQ(vtkMCVolumeEXRWriter::ChannelSuffixes("ao", 1), "Y");
  EXPECT_EQ(vtkMCVolumeEXRWriter::ChannelSuffixes("ao.bent", 3), "XYZ");
  EXPECT_EQ(vtkMCVolumeEXRWriter::ChannelSuffixes("sss.var", 3), "RGB");
}

TEST(FiltersEnvironment, EquirectangularOrientationRotationAndBilinear)
{
  vtkNew<vtkMCVolumeEnvironment> env;
  ASSERT_TRUE(env->SetEquirectangularMap(Equirect(16, 8)));
  double rgb[3];
  const double up[3] = { 0, 0, 1 }, down[3] = { 0, 0, -1 }, horizon[3] = { 1, 0, 0 };
  env->Radiance(up, rgb);
  EXPECT_DOUBLE_EQ(rgb[0], 0.0) << "the zenith is the top row";
  env->Radiance(down, rgb);
  EXPECT_DOUBLE_EQ(rgb[0], 7.0) << "the nadir is the bottom row";
  env->Radiance(horizon, rgb);
  EXPECT_NEAR(rgb[0], 3.5, 1e-9) << "the horizon lies between rows 3 and 4";
  // +X is u = 1/2: between columns 7 and 8.
  EXPECT_NEAR(rgb[1], 7.5, 1e-6);
  // Rotating the map by 90 degrees about +Z brings u = 1/2 to +Y.
  env->SetRotation(90.0);
  const double y[3] = { 0, 1, 0 };
  env->Radiance(y, rgb);
  EXPECT_NEAR(rgb[1], 7.5, 1e-6);
  env->SetIntensity(2.0);
  env->Radiance(y, rgb);
  EXPECT_NEAR(rgb[2], 2.0, 1e-12);
}

TEST(FiltersEnvironment, CubeFacesInTheirYUpFrame)
{
  vtkSmartPointer<vtkImageData> faces[6];
  vtkImageData* raw[6];
  for (int f = 0; f < 6; ++f)
  {
    faces[f] = vtkSmartPointer<vtkImageData>::New();
    faces[f]->SetDimensions(4, 4, 1);
    faces[f]->AllocateScalars(VTK_FLOAT, 3);
    auto* a = vtkFloatArray::SafeDownCast(faces[f]->GetPointData()->GetScalars());
    a->FillValue(static_cast<float>(f + 1));
    raw[f] = faces[f];
  }
  vtkNew<vtkMCVolumeEnvironment> env;
  ASSERT_TRUE(env->SetCubeMap(raw));
  // (x, y, z)_cube = (x, z, -y)_world: world +Z is the cube's +Y face (index 2), world -Y its +Z.
  const double dirs[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 0, 1 }, { 0, 0, -1 }, { 0, -1, 0 },
    { 0, 1, 0 } };
  for (int f = 0; f < 6; ++f)
  {
    double rgb[3];
    env->Radiance(dirs[f], rgb);
    EXPECT_DOUBLE_EQ(rgb[0], f + 1.0) << "face " << f;
  }
  // A face of another size is refused with an error naming it.
  faces[3]->SetDimensions(2, 2, 1);
  faces[3]->AllocateScalars(VTK_FLOAT, 3);
  env->GlobalWarningDisplayOff();
  EXPECT_FALSE(env->SetCubeMap(raw));
  env->GlobalWarningDisplayOn();
}

TEST(FiltersEnvironment, ReaderErrorsNameTheProblem)
{
  vtkNew<vtkMCVolumeEnvironment> env;
  vtkNew<vtkMCVolumeEnvironmentReader> reader;
  reader->SetFileName("/nonexistent/probe.hdr");
  EXPECT_FALSE(reader->Load(env));
  EXPECT_NE(
    std::string(reader->GetErrorMessage()).find("cannot open environment file"), std::string::npos);
  reader->SetFileName("/tmp");
  EXPECT_FALSE(reader->Load(env));
  EXPECT_NE(std::string(reader->GetErrorMessage()).find("has no face px"), std::string::npos);
  const std::string bogus = TempPath("bogus.hdr");
  FILE* f = std::fopen(bogus.c_str(), "w");
  std::fputs("not an image", f);
  std::fclose(f);
  reader->SetFileName(bogus.c_str());
  EXPECT_FALSE(reader->Load(env));
  EXPECT_NE(std::string(reader->GetErrorMessage()).find("cannot read"), std::string::npos)
    << reader->GetErrorMessage();
  std::remove(bogus.c_str());
  EXPECT_EQ(env->GetMode(), vtkMCVolumeEnvironment::SKY) << "a failed load leaves the environment";
}

// The environment reader decodes Radiance files itself and EXR through OpenEXR. Against
// OpenImageIO, through oiiotool: every shared probe (and a cube map's faces) converted to a
// float EXR must load to the same bits as the .hdr it came from, and so must small probes that
// oiiotool writes flat (7 wide) and run-length encoded (odd size, with the data window's origin
// moved), the same EXR tiled and in other codecs, and a luminance-only EXR (Y in all three
// channels).
TEST(FiltersEnvironment, ReaderDecodesTheProbesAsOpenImageIODoes)
{
  const std::string probes = std::string(MCV_DATA_DIR) + "/envmaps";
  if (!std::ifstream(probes + "/grace.hdr"))
  {
    GTEST_SKIP() << "the shared probes are missing from " << probes;
  }
  const std::filesystem::path work = TempPath("probes");
  std::filesystem::create_directories(work / "cube");
  auto oiiotool = [](const std::string& arguments)
  { return std::system((std::string(MCV_OIIOTOOL) + " " + arguments).c_str()) == 0; };
  auto texels = [](const std::string& path, std::vector<float>& rgb)
  {
    vtkNew<vtkMCVolumeEnvironment> env;
    vtkNew<vtkMCVolumeEnvironmentReader> reader;
    reader->SetFileName(path.c_str());
    int size[2] = { 0, 0 };
    const bool loaded = reader->Load(env) && env->GetEquirectangularTexels(size, rgb);
    EXPECT_TRUE(loaded) << path << ": " << reader->GetErrorMessage();
    return std::vector<int>{ size[0], size[1] };
  };
  std::vector<std::pair<std::string, std::string>> pairs; // .hdr (or folder), its EXR twin
  for (const char* name : { "grace", "uffizi", "venice_sunset_1k" })
  {
    const std::string hdr = probes + "/" + name + ".hdr", exr = (work / name).string() + ".exr";
    ASSERT_TRUE(oiiotool(hdr + " -d float -o " + exr));
    pairs.emplace_back(hdr, exr);
  }
  for (const char* face : { "px", "nx", "py", "ny", "pz", "nz" })
  {
    ASSERT_TRUE(oiiotool(probes + "/pisa_cube/" + face + ".hdr -d float -o " +
      (work / "cube" / face).string() + ".exr"));
  }
  pairs.emplace_back(probes + "/pisa_cube", (work / "cube").string());
  const std::string grace = probes + "/grace.hdr";
  for (const char* resize : { "7x4", "37x19" })
  {
    const std::string hdr = (work / resize).string() + ".hdr",
                      exr = (work / resize).string() + ".exr";
    ASSERT_TRUE(oiiotool(grace + " --resize " + resize + " -o " + hdr));
    ASSERT_TRUE(oiiotool(hdr + " -d float --origin +5+3 -o " + exr));
    pairs.emplace_back(hdr, exr);
  }
  for (const auto& pair : pairs)
  {
    std::vector<float> ours, theirs;
    EXPECT_EQ(texels(pair.first, ours), texels(pair.second, theirs)) << pair.first;
    ASSERT_EQ(ours.size(), theirs.size()) << pair.first;
    size_t differ = 0;
    for (size_t i = 0; i < ours.size(); ++i)
    {
      differ += ours[i] != theirs[i];
    }
    EXPECT_EQ(differ, 0u) << pair.first << ": of " << ours.size() << " values";
    EXPECT_GT(*std::max_element(ours.begin(), ours.end()), 0.0f) << pair.first;
  }
  // The same float pixels tiled, and in other codecs, load to the same bits.
  const std::string graceExr = (work / "grace").string() + ".exr";
  for (const char* layout :
    { "--tile 64 48", "--compression piz", "--compression rle --tile 32 32" })
  {
    const std::string exr = (work / "layout.exr").string();
    ASSERT_TRUE(oiiotool(graceExr + " " + layout + " -o " + exr));
    std::vector<float> ours, theirs;
    EXPECT_EQ(texels(exr, ours), texels(graceExr, theirs)) << layout;
    EXPECT_TRUE(ours == theirs) << layout;
  }
  const std::string grey = (work / "grey.exr").string();
  ASSERT_TRUE(oiiotool(grace + " --ch R --chnames Y -d float -o " + grey));
  std::vector<float> rgb, y;
  texels(grace, rgb);
  texels(grey, y);
  ASSERT_EQ(rgb.size(), y.size());
  for (size_t i = 0; i < y.size(); ++i)
  {
    ASSERT_EQ(y[i], rgb[i - i % 3]) << "value " << i << " of the luminance map";
  }
  // Channels the map does not use (alpha, depth): half and float RGBA load as RGB, and a half
  // luminance map among two other channels loads its Y (OpenEXR 3.1's decoder chose a
  // three-channel routine for it that wrote through the unused channels' null pointers).
  const std::string half = (work / "half.exr").string();
  ASSERT_TRUE(oiiotool(grace + " -d half -o " + half));
  std::vector<float> halfRgb;
  texels(half, halfRgb);
  const std::pair<const char*, const std::string*> extras[] = {
    { "--ch R,G,B,A=1.0 -d half", &half },
    { "--ch R,G,B,A=1.0 -d float", &graceExr },
    { "--chnames Y,A,Z -d half", &half },
  };
  for (const auto& [channels, source] : extras)
  {
    const std::string exr = (work / "extra.exr").string();
    ASSERT_TRUE(oiiotool(*source + " " + channels + " -o " + exr));
    std::vector<float> ours, theirs;
    EXPECT_EQ(texels(exr, ours), texels(*source, theirs)) << channels;
    ASSERT_EQ(ours.size(), theirs.size()) << channels;
    const bool luminance = std::string(channels).find('Y') != std::string::npos;
    size_t differ = 0;
    for (size_t i = 0; i < ours.size(); ++i)
    {
      differ += ours[i] != theirs[luminance ? i - i % 3 : i];
    }
    EXPECT_EQ(differ, 0u) << channels << ": of " << ours.size() << " values";
  }
  std::filesystem::remove_all(work);
}

TEST(FiltersPhantom, VoxelsSampleTheAnalyticField)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  for (const char* name :
    { "sphere", "skin-and-bone", "trilinear", "plane", "corner", "uniform", "trabecular" })
  {
    ASSERT_TRUE(phantom->SetPhantomByName(name)) << name;
    EXPECT_STREQ(vtkMCVolumePhantomSource::GetPhantomName(phantom->GetPhantom()), name);
    phantom->SetDimensions(9, 7, 5);
    phantom->SetSpacing(1.0, 2.0, 0.5);
    phantom->Update();
    vtkImageData* out = phantom->GetOutput();
    double origin[3];
    out->GetOrigin(origin);
    EXPECT_DOUBLE_EQ(origin[1], -6.0);
    vtkDataArray* s = out->GetPointData()->GetScalars();
    ASSERT_EQ(s->GetNumberOfTuples(), 9 * 7 * 5);
    const vtkIdType i = 3 + 9 * (2 + 7 * 4);
    EXPECT_FLOAT_EQ(s->GetTuple1(i), static_cast<float>(phantom->Evaluate(-1.0, -2.0, 1.0)))
      << name;
  }
  EXPECT_FALSE(phantom->SetPhantomByName("teapot"));
}

// A phantom too large to allocate is a VTK error that names its size (VTK's arrays abort on
// one), and the source recovers.
TEST(FiltersPhantom, TooLargeToAllocateIsAnError)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  std::string errors;
  vtkNew<vtkCallbackCommand> watch;
  watch->SetClientData(&errors);
  watch->SetCallback([](vtkObject*, unsigned long, void* client, void* call)
    { *static_cast<std::string*>(client) += static_cast<const char*>(call); });
  phantom->AddObserver(vtkCommand::ErrorEvent, watch);
  phantom->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, watch);
  phantom->SetDimensions(2147483647, 2147483647, 2147483647);
  phantom->Update();
  EXPECT_NE(errors.find("Could not allocate the phantom's 2147483647x2147483647x2147483647"),
    std::string::npos)
    << errors;
  EXPECT_EQ(phantom->GetOutput()->GetPointData()->GetScalars(), nullptr);
  phantom->SetDimensions(4, 4, 4);
  phantom->Update();
  ASSERT_NE(phantom->GetOutput()->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(phantom->GetOutput()->GetPointData()->GetScalars()->GetNumberOfTuples(), 64);
}

// The main job's phantom: tissue around a bone lattice, the tissue gone for x < -0.25 R, bone
// crossing both isovalues on either side.
TEST(FiltersPhantom, TrabecularBoneShowsBareWhereTheTissueIsCutAway)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  phantom->SetPhantom(vtkMCVolumePhantomSource::TRABECULAR);
  phantom->SetDimensions(101, 101, 101);
  const double R = phantom->GetRadius();
  int pores[2] = { 0, 0 }, bones[2] = { 0, 0 };
  for (int i = 0; i < 20000; ++i)
  {
    // Points inside 0.7 R on a fixed lattice-incommensurate walk.
    const double u = 0.7 * std::sin(1.7 * i), v = 0.7 * std::sin(2.3 * i + 1.0),
                 w = 0.7 * std::sin(3.1 * i + 2.0);
    if (u * u + v * v + w * w > 0.49 || std::abs(u + 0.25) < 0.15)
    {
      continue;
    }
    const double s = phantom->Evaluate(u * R, v * R, w * R);
    const int side = u < -0.25 ? 0 : 1;
    const double k = 2.0 * vtkMath::Pi() * 1.6;
    const double gyroid = std::sin(k * u) * std::cos(k * v) + std::sin(k * v) * std::cos(k * w) +
      std::sin(k * w) * std::cos(k * u);
    if (std::abs(gyroid) > 0.9)
    {
      ++pores[side];
      EXPECT_NEAR(s, side == 0 ? 0.0 : 1000.0, 1.0) << "a pore holds air where cut, else tissue";
    }
    else if (std::abs(gyroid) < 0.15)
    {
      ++bones[side];
      EXPECT_GT(s, 1500.0) << "the lattice is bone on both sides";
    }
  }
  EXPECT_GT(pores[0], 50);
  EXPECT_GT(pores[1], 50);
  EXPECT_GT(bones[0], 20);
  EXPECT_GT(bones[1], 20);
}

// The studio probe's map is the radiance function at its pixel centres, in the environment's
// orientation: read back through vtkMCVolumeEnvironment, the key light is where it is defined.
TEST(FiltersEnvironment, StudioProbeHasItsLightsWhereTheyAreDefined)
{
  vtkNew<vtkMCVolumeStudioEnvironmentSource> studio;
  studio->Update();
  vtkNew<vtkMCVolumeEnvironment> env;
  ASSERT_TRUE(env->SetEquirectangularMap(studio->GetOutput()));
  const double key[3] = { -0.3, -1.0, 0.8 }, rim[3] = { 0.9, 0.6, 0.3 },
               backdrop[3] = { 0.0, 1.0, 0.2 }, floor[3] = { 0.3, 0.2, -0.9 };
  double rgb[3], expected[3];
  for (const double* direction : { key, rim, backdrop, floor })
  {
    double w[3] = { direction[0], direction[1], direction[2] };
    vtkMath::Normalize(w);
    env->Radiance(w, rgb);
    vtkMCVolumeStudioEnvironmentSource::Radiance(w, expected);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(rgb[c], expected[c], 0.02 * expected[c] + 1e-3) << "channel " << c;
    }
  }
  vtkMCVolumeStudioEnvironmentSource::Radiance(key, rgb);
  EXPECT_GT(rgb[0], 8.0) << "the key light's centre";
  vtkMCVolumeStudioEnvironmentSource::Radiance(rim, rgb);
  EXPECT_GT(rgb[2], rgb[0]) << "the rim light is cool";
  vtkMCVolumeStudioEnvironmentSource::Radiance(backdrop, rgb);
  EXPECT_LT(rgb[0], 0.2) << "a dark backdrop away from the lights";
  vtkMCVolumeStudioEnvironmentSource::Radiance(floor, rgb);
  EXPECT_LT(rgb[2], rgb[0]) << "a warm floor";
}

TEST(FiltersEXRReader, RoundTripsTheWriter)
{
  const int W = 4, H = 3;
  vtkNew<vtkImageData> layers;
  layers->SetDimensions(W, H, 1);
  layers->GetPointData()->AddArray(Array("hit.depth", 1, W * H, 1.0f));
  layers->GetPointData()->AddArray(Array("ao.bent", 3, W * H, 5.0f));
  layers->GetPointData()->AddArray(Array("composite", 4, W * H, 9.0f));
  vtkNew<vtkIntArray> samples;
  samples->SetName("ao.samples");
  samples->InsertNextValue(17);
  layers->GetFieldData()->AddArray(samples);
  const std::string path = TempPath("roundtrip.exr");
  vtkNew<vtkMCVolumeEXRWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(layers);
  writer->Write();
  vtkNew<vtkMCVolumeEXRReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  ASSERT_STREQ(reader->GetErrorMessage(), "");
  vtkImageData* back = reader->GetOutput();
  EXPECT_EQ(back->GetPointData()->GetNumberOfArrays(), 3) << "plain R G B A fold into composite";
  for (const char* name : { "hit.depth", "ao.bent", "composite" })
  {
    vtkDataArray* a = layers->GetPointData()->GetArray(name);
    vtkDataArray* b = back->GetPointData()->GetArray(name);
    ASSERT_NE(b, nullptr) << name;
    ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents()) << name;
    for (vtkIdType i = 0; i < W * H; ++i)
    {
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        EXPECT_EQ(a->GetComponent(i, c), b->GetComponent(i, c)) << name;
      }
    }
  }
  EXPECT_EQ(back->GetFieldData()->GetArray("ao.samples")->GetTuple1(0), 17.0);
  std::remove(path.c_str());
  reader->SetFileName("/nonexistent.exr");
  reader->GlobalWarningDisplayOff();
  reader->Update();
  reader->GlobalWarningDisplayOn();
  EXPECT_NE(std::string(reader->GetErrorMessage()).find("cannot read EXR"), std::string::npos);
}

TEST(FiltersLayerComparison, PassesNoiseCatchesShiftsAndMissingLayers)
{
  // A Monte-Carlo layer: baseline and test are independent noisy estimates of the same image,
  // each with its variance; then the test is shifted by half a sigma everywhere (bias), then one
  // pixel is moved by 50 sigma (outlier), then a layer goes missing.
  const int W = 64, H = 64, N = W * H;
  const double sigma = 0.1;
  auto make = [&](unsigned seed, double shift)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(W, H, 1);
    auto value = Array("sss", 3, N, 0.0f);
    auto var = Array("sss.var", 3, N, 0.0f);
    auto depth = Array("hit.depth", 1, N, 0.0f);
    unsigned state = seed;
    auto gauss = [&]()
    {
      // Box-Muller from an LCG: enough for a test of a test.
      state = state * 1664525u + 1013904223u;
      const double u1 = (state >> 8) / 16777216.0 + 1e-9;
      state = state * 1664525u + 1013904223u;
      const double u2 = (state >> 8) / 16777216.0;
      return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    };
    for (int i = 0; i < N; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        value->SetComponent(i, c, 1.0 + shift + sigma * gauss());
        var->SetComponent(i, c, sigma * sigma);
      }
    }
    image->GetPointData()->AddArray(value);
    image->GetPointData()->AddArray(var);
    image->GetPointData()->AddArray(depth);
    return image;
  };
  auto baseline = make(1, 0.0);
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetBaselineData(baseline);
  compare->SetTestData(make(2, 0.0));
  EXPECT_TRUE(compare->Compare()) << compare->GetReport();
  compare->SetTestData(make(2, 0.5 * sigma));
  EXPECT_FALSE(compare->Compare()) << "a shift of half a sigma on every pixel is a bias";
  // The same noise again, moved by a millionth of a sigma (float rounding): identical in
  // distribution, whatever its t statistic.
  auto rounded = make(1, 0.0);
  for (int i = 0; i < N; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      rounded->GetPointData()->GetArray("sss")->SetComponent(
        i, c, baseline->GetPointData()->GetArray("sss")->GetComponent(i, c) + 1e-6 * sigma);
    }
  }
  compare->SetTestData(rounded);
  EXPECT_TRUE(compare->Compare()) << compare->GetReport();
  auto outlier = make(2, 0.0);
  outlier->GetPointData()->GetArray("sss")->SetComponent(100, 1, 1.0 + 50 * sigma);
  compare->SetOutlierFraction(0.0);
  compare->SetTestData(outlier);
  EXPECT_FALSE(compare->Compare()) << compare->GetReport();
  compare->SetOutlierFraction(0.002);
  EXPECT_TRUE(compare->Compare()) << compare->GetReport();
  auto missing = make(2, 0.0);
  missing->GetPointData()->RemoveArray("hit.depth");
  compare->SetTestData(missing);
  EXPECT_FALSE(compare->Compare());
  EXPECT_NE(std::string(compare->GetReport()).find("hit.depth: missing"), std::string::npos);
}

// The hit comparison: positions in voxels and normal angles where both hit the same surface, and
// the pixels that hit another surface or miss on one side only.
TEST(FiltersLayerComparison, CompareHitsMeasuresPositionsNormalsAndMismatches)
{
  const int N = 100;
  auto make = [&](double offset, double tilt)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(N, 1, 1);
    auto position = Array("hit.position", 3, N, 0.0f);
    auto normal = Array("hit.normal", 3, N, 0.0f);
    auto surface = Array("hit.surface", 1, N, 0.0f);
    for (int i = 0; i < N; ++i)
    {
      // Pixel i moves by offset * i / N along x; the normal tilts by `tilt` radians.
      position->SetTuple3(i, i + offset * i / N, 2.0, 3.0);
      normal->SetTuple3(i, std::sin(tilt), 0.0, std::cos(tilt));
      surface->SetTuple1(i, i < 90 ? 0.0 : (i < 95 ? 1.0 : -1.0));
    }
    image->GetPointData()->AddArray(position);
    image->GetPointData()->AddArray(normal);
    image->GetPointData()->AddArray(surface);
    return image;
  };
  auto baseline = make(0.0, 0.0);
  auto test = make(0.5, M_PI / 180.0);
  // Two pixels hit the other surface in the test, one misses there.
  test->GetPointData()->GetArray("hit.surface")->SetTuple1(10, 1.0);
  test->GetPointData()->GetArray("hit.surface")->SetTuple1(91, 0.0);
  test->GetPointData()->GetArray("hit.surface")->SetTuple1(20, -1.0);
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetBaselineData(baseline);
  compare->SetTestData(test);
  compare->SetVoxelSize(0.5);
  ASSERT_TRUE(compare->CompareHits());
  EXPECT_EQ(compare->GetNumberOfMismatchedPixels(), 3);
  EXPECT_EQ(compare->GetNumberOfComparedPixels(), 95 - 3);
  // Errors offset * i / N / voxel = i / 100 voxel over the compared pixels: the largest is 0.94.
  EXPECT_NEAR(compare->GetPositionErrorQuantile(1.0), 0.94, 1e-5);
  EXPECT_NEAR(compare->GetPositionErrorQuantile(0.5), 0.48, 0.02);
  EXPECT_NEAR(compare->GetNormalErrorQuantile(0.5), 1.0, 1e-3);
  EXPECT_GT(compare->GetPositionRMSError(), 0.5);
  // A set without the hit layers is refused.
  auto bare = vtkSmartPointer<vtkImageData>::New();
  bare->SetDimensions(N, 1, 1);
  compare->SetTestData(bare);
  compare->GlobalWarningDisplayOff();
  EXPECT_FALSE(compare->CompareHits());
  compare->GlobalWarningDisplayOn();
}

namespace
{
// Writes `bytes` to a file of a temporary folder (where detached data files are found) and
// returns its path.
const std::string& ScanFolder()
{
  static const std::string folder = []
  {
    const std::string f = TempPath("scans");
    ::mkdir(f.c_str(), 0755);
    return f;
  }();
  return folder;
}

std::string WriteFile(const char* name, const std::string& bytes)
{
  const std::string path = ScanFolder() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

vtkSmartPointer<vtkImageData> ReadScan(const std::string& path)
{
  vtkNew<vtkMCVolumeScanReader> reader;
  reader->SetFileName(path.c_str());
  EXPECT_TRUE(reader->Read()) << reader->GetErrorMessage();
  auto image = vtkSmartPointer<vtkImageData>::New();
  if (reader->GetOutput())
  {
    image->ShallowCopy(reader->GetOutput());
  }
  return image;
}

std::string Bytes(const std::vector<std::int16_t>& values, bool bigEndian)
{
  std::string out;
  for (std::int16_t v : values)
  {
    const auto u = static_cast<std::uint16_t>(v);
    const char lo = static_cast<char>(u & 0xff), hi = static_cast<char>(u >> 8);
    out += bigEndian ? std::string{ hi, lo } : std::string{ lo, hi };
  }
  return out;
}

std::string Gzip(const std::string& data, bool gzipHeader)
{
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, gzipHeader ? 16 + MAX_WBITS : MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, data.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(&out[0]);
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}
} // namespace

// The strict MetaImage and NRRD readers on every encoding they support: raw and zlib/gzip, both
// byte orders, attached and detached data, a 4D volume whose component axis has size 1, an
// 8x8x8 volume (a first axis of at most 8 is not taken for components), spacing from space
// directions with their direction matrix.
TEST(FiltersScanReader, ReadsMetaImageAndNrrdInEveryEncoding)
{
  std::vector<std::int16_t> values(4 * 3 * 2);
  for (size_t i = 0; i < values.size(); ++i)
  {
    values[i] = static_cast<std::int16_t>(100 * static_cast<int>(i) - 900);
  }
  auto check = [&](const std::string& path, const double spacing[3])
  {
    vtkSmartPointer<vtkImageData> image = ReadScan(path);
    int dims[3];
    image->GetDimensions(dims);
    ASSERT_EQ(dims[0] * 100 + dims[1] * 10 + dims[2], 432) << path;
    ASSERT_EQ(image->GetScalarType(), VTK_SHORT) << path;
    for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
    {
      ASSERT_EQ(image->GetPointData()->GetScalars()->GetTuple1(i), values[i])
        << path << " voxel " << i;
    }
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_DOUBLE_EQ(image->GetSpacing()[a], spacing[a]) << path;
    }
  };
  const double spacing[3] = { 0.5, 1, 2 };
  const std::string mhdHeader =
    "NDims = 3\nDimSize = 4 3 2\nElementSpacing = 0.5 1 2\nElementType = MET_SHORT\n";
  WriteFile("scan-le.raw", Bytes(values, false));
  check(WriteFile("scan-le.mhd", mhdHeader + "ElementDataFile = scan-le.raw\n"), spacing);
  WriteFile("scan-be.raw", Bytes(values, true));
  check(WriteFile(
          "scan-be.mhd", mhdHeader + "ElementByteOrderMSB = True\nElementDataFile = scan-be.raw\n"),
    spacing);
  check(WriteFile("scan-z.mha",
          mhdHeader + "CompressedData = True\nElementDataFile = LOCAL\n" +
            Gzip(Bytes(values, false), false)),
    spacing);
  const std::string nrrd = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 1 2\n";
  check(
    WriteFile("scan.nrrd", nrrd + "encoding: raw\nendian: big\n\n" + Bytes(values, true)), spacing);
  check(WriteFile("scan-gz.nrrd",
          nrrd + "encoding: gzip\nendian: little\n\n" + Gzip(Bytes(values, false), true)),
    spacing);
  WriteFile("scan-detached.raw", "skip this line\n" + Bytes(values, false));
  check(
    WriteFile("scan.nhdr", nrrd + "encoding: raw\nline skip: 1\ndata file: scan-detached.raw\n"),
    spacing);
  // Attached voxels: the skips count from the header's end, lines first, then bytes (Teem's
  // order); a byte skip of -1 puts the voxels at the file's end, whatever the lines.
  check(WriteFile("scan-skips.nrrd",
          nrrd + "encoding: raw\nline skip: 2\nbyte skip: 3\n\nline one\nline two\nxyz" +
            Bytes(values, false)),
    spacing);
  check(WriteFile("scan-end.nrrd",
          nrrd + "encoding: raw\nline skip: 1\nbyte skip: -1\n\n\njunk" + Bytes(values, false)),
    spacing);
  WriteFile("scan-skips.raw", "one line\nab" + Bytes(values, false));
  check(WriteFile("scan-skips.nhdr",
          nrrd + "encoding: raw\nline skip: 1\nbyte skip: 2\ndata file: scan-skips.raw\n"),
    spacing);
  check(
    WriteFile("scan-4d.nrrd",
      "NRRD0004\ntype: int16\ndimension: 4\nsizes: 1 4 3 2\nkinds: scalar domain domain domain\n"
      "spacings: nan 0.5 1 2\nencoding: raw\n\n" +
        Bytes(values, false)),
    spacing);
  // Space directions give the spacing (their lengths) and the direction matrix.
  vtkSmartPointer<vtkImageData> turned = ReadScan(WriteFile("scan-dir.nrrd",
    "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspace dimension: 3\n"
    "space directions: (0,0.5,0) (-1,0,0) (0,0,2)\nspace origin: (1,2,3)\nencoding: raw\n\n" +
      Bytes(values, false)));
  EXPECT_DOUBLE_EQ(turned->GetSpacing()[0], 0.5);
  EXPECT_DOUBLE_EQ(turned->GetDirectionMatrix()->GetElement(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(turned->GetDirectionMatrix()->GetElement(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(turned->GetOrigin()[2], 3.0);
  // 8x8x8 bytes: three spatial axes, not eight components.
  vtkSmartPointer<vtkImageData> cube = ReadScan(WriteFile("scan8.nrrd",
    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\n\n" +
      std::string(512, '\x07')));
  EXPECT_EQ(cube->GetNumberOfPoints(), 512);
  EXPECT_EQ(cube->GetPointData()->GetScalars()->GetNumberOfComponents(), 1);
  std::filesystem::remove_all(ScanFolder());
}
