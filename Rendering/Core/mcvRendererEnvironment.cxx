#include "mcvRendererEnvironment.h"

#include "mcvShading.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkTexture.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace mcv
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

// sRGB's transfer curve, decoded (IEC 61966-2-1).
double DecodeSRGB(double c)
{
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A texture image as linear RGB, in VTK's row order (row 0 first, as OpenGL receives it).
struct LinearImage
{
  int Width = 0, Height = 0;
  std::vector<double> Rgb;

  bool Read(vtkImageData* image, bool srgb, std::string& why)
  {
    int dims[3];
    image->GetDimensions(dims);
    vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
    if (!scalars || dims[0] < 1 || dims[1] < 1 || dims[2] != 1)
    {
      why = "the renderer's environment texture has no 2D image with point scalars";
      return false;
    }
    const int components = scalars->GetNumberOfComponents();
    const bool integer = scalars->GetDataType() == VTK_UNSIGNED_CHAR;
    this->Width = dims[0];
    this->Height = dims[1];
    this->Rgb.resize(static_cast<size_t>(dims[0]) * dims[1] * 3);
    for (vtkIdType i = 0; i < static_cast<vtkIdType>(dims[0]) * dims[1]; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        double v = scalars->GetComponent(i, components >= 3 ? c : 0);
        v = integer ? v / 255.0 : v;
        v = srgb ? DecodeSRGB(v) : v;
        if (!std::isfinite(v) || v < 0.0)
        {
          why = "the renderer's environment texture has a negative or non-finite texel";
          return false;
        }
        this->Rgb[3 * static_cast<size_t>(i) + c] = v;
      }
    }
    return true;
  }

  // Bilinear at (s, t), t = 0 the first row; s wraps around where `wrap` (an equirectangular
  // map's seam), else clamps (a cube face's edge).
  void Bilinear(double s, double t, bool wrap, double rgb[3]) const
  {
    const double y = std::clamp(t * this->Height - 0.5, 0.0, this->Height - 1.0);
    const double x =
      wrap ? s * this->Width - 0.5 : std::clamp(s * this->Width - 0.5, 0.0, this->Width - 1.0);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    rgb[0] = rgb[1] = rgb[2] = 0.0;
    for (int j = 0; j < 2; ++j)
    {
      const int row = std::min(y0 + j, this->Height - 1);
      for (int i = 0; i < 2; ++i)
      {
        const int column = wrap ? ((x0 + i) % this->Width + this->Width) % this->Width
                                : std::min(x0 + i, this->Width - 1);
        const double w = (i ? fx : 1.0 - fx) * (j ? fy : 1.0 - fy);
        const double* texel = &this->Rgb[3 * (static_cast<size_t>(row) * this->Width + column)];
        for (int c = 0; c < 3; ++c)
        {
          rgb[c] += w * texel[c];
        }
      }
    }
  }
};

// The texture's image on input port `port` (a cube map's face), brought up to date; null where
// the port has none.
vtkImageData* TextureImage(vtkTexture* texture, int port)
{
  if (port >= texture->GetNumberOfInputPorts() || texture->GetNumberOfInputConnections(port) < 1)
  {
    return nullptr;
  }
  texture->GetInputAlgorithm(port, 0)->Update();
  return vtkImageData::SafeDownCast(texture->GetInputDataObject(port, 0));
}

// vtkEquirectangularToCubeMapTexture's mapping of a frame direction to texture coordinates.
glm::dvec2 EquirectTexCoord(const glm::dvec3& c)
{
  return glm::dvec2(
    0.5 + std::atan2(c.z, c.x) / (2.0 * kPi), 0.5 + std::asin(std::clamp(c.y, -1.0, 1.0)) / kPi);
}

// The texture as linear RGB images: one equirectangular map, or a cube map's six faces, square
// and of one size, in the order +X, -X, +Y, -Y, +Z, -Z of its own frame.
struct TextureImages
{
  bool Cube = false;
  std::vector<LinearImage> Images;

  bool Read(vtkTexture* texture, std::string& why)
  {
    this->Cube = texture->GetCubeMap() != 0;
    this->Images.resize(this->Cube ? 6 : 1);
    for (size_t i = 0; i < this->Images.size(); ++i)
    {
      vtkImageData* image = TextureImage(texture, static_cast<int>(i));
      if (!image)
      {
        why = this->Cube ? "the renderer's cube map has no image for face " + std::to_string(i)
                         : "the renderer's environment texture has no input image";
        return false;
      }
      if (!this->Images[i].Read(image, texture->GetUseSRGBColorSpace(), why))
      {
        return false;
      }
      const LinearImage& face = this->Images[i];
      if (this->Cube && (face.Width != face.Height || face.Width != this->Images[0].Width))
      {
        why = "the renderer's cube map faces must be square and of one size (face " +
          std::to_string(i) + " is " + std::to_string(face.Width) + "x" +
          std::to_string(face.Height) + ")";
        return false;
      }
    }
    return true;
  }

  // The radiance VTK's image-based lighting reads for direction c of the environment's frame.
  void Lookup(const glm::dvec3& c, double rgb[3]) const
  {
    if (!this->Cube)
    {
      const glm::dvec2 st = EquirectTexCoord(c);
      this->Images[0].Bilinear(st.x, st.y, true, rgb);
      return;
    }
    vec2 st;
    const int face = mcvCubeMapFace(vec3(c.x, c.y, c.z), st);
    this->Images[face].Bilinear(st.x, st.y, false, rgb);
  }

  // The resampled map's width: the equirectangular map's, or four faces.
  int Width() const { return this->Cube ? 4 * this->Images[0].Width : this->Images[0].Width; }
};

glm::dvec3 Vector(const double* v)
{
  return glm::dvec3(v[0], v[1], v[2]);
}
} // namespace

glm::dvec3 RendererEnvironmentFrame(
  const glm::dvec3& d, const glm::dvec3& up, const glm::dvec3& right)
{
  return glm::dvec3(glm::dot(d, right), glm::dot(d, up), glm::dot(d, glm::cross(right, up)));
}

glm::dvec2 RendererEnvironmentTexCoord(
  const glm::dvec3& d, const glm::dvec3& up, const glm::dvec3& right)
{
  return EquirectTexCoord(RendererEnvironmentFrame(d, up, right));
}

bool ResampleRendererEnvironment(vtkRenderer* renderer, vtkImageData* out, std::string& why)
{
  TextureImages source;
  if (!source.Read(renderer->GetEnvironmentTexture(), why))
  {
    return false;
  }
  const glm::dvec3 up = glm::normalize(Vector(renderer->GetEnvironmentUp()));
  const glm::dvec3 right = glm::normalize(Vector(renderer->GetEnvironmentRight()));
  const int width = std::max(source.Width(), 2), height = std::max(width / 2, 1);
  out->SetDimensions(width, height, 1);
  out->AllocateScalars(VTK_FLOAT, 3);
  auto* texels = static_cast<float*>(out->GetScalarPointer());
  for (int row = 0; row < height; ++row)
  {
    for (int x = 0; x < width; ++x)
    {
      // VTK's row `row` from the bottom is the parameterisation's row height - 1 - row from the
      // top.
      const vec2 uv((x + 0.5f) / width, (height - row - 0.5f) / height);
      const vec3 w = mcvEquirectToDirection(uv, 0.0f);
      double rgb[3];
      source.Lookup(RendererEnvironmentFrame(glm::dvec3(w.x, w.y, w.z), up, right), rgb);
      for (int c = 0; c < 3; ++c)
      {
        texels[3 * (static_cast<size_t>(row) * width + x) + c] = static_cast<float>(rgb[c]);
      }
    }
  }
  return true;
}

vtkMCVolumeEnvironment* RendererEnvironment::Update(vtkRenderer* renderer, std::string& why)
{
  vtkTexture* texture = renderer ? renderer->GetEnvironmentTexture() : nullptr;
  if (!texture || !renderer->GetUseImageBasedLighting())
  {
    this->Key.clear();
    this->Environment = nullptr;
    return nullptr;
  }
  std::ostringstream key;
  key.precision(17);
  key << texture << "|" << texture->GetMTime();
  for (int port = 0; port < (texture->GetCubeMap() ? 6 : 1); ++port)
  {
    vtkImageData* image = TextureImage(texture, port);
    key << "|" << image << ":" << (image ? image->GetMTime() : 0);
  }
  const double* up = renderer->GetEnvironmentUp();
  const double* right = renderer->GetEnvironmentRight();
  key << "|" << up[0] << "," << up[1] << "," << up[2] << "|" << right[0] << "," << right[1] << ","
      << right[2];
  if (key.str() != this->Key)
  {
    this->Key = key.str();
    this->Environment = nullptr;
    this->Failure.clear();
    vtkNew<vtkImageData> map;
    if (ResampleRendererEnvironment(renderer, map, this->Failure))
    {
      this->Environment = vtkSmartPointer<vtkMCVolumeEnvironment>::New();
      this->Environment->SetEquirectangularMap(map);
    }
  }
  why = this->Failure;
  return this->Environment;
}
} // namespace mcv
