#include "vtkMCVolumeEnvironment.h"

#include "mcvShading.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkMCVolumeEnvironment);

void vtkMCVolumeEnvironment::SetModeToSky()
{
  this->Mode = SKY;
  this->Modified();
}

void vtkMCVolumeEnvironment::SetConstantColor(double r, double g, double b)
{
  this->ConstantColor[0] = r;
  this->ConstantColor[1] = g;
  this->ConstantColor[2] = b;
  this->Mode = CONSTANT;
  this->Modified();
}

void vtkMCVolumeEnvironment::SetRotation(double degrees)
{
  // remainder() is exact, so a wrapped angle turns the map exactly as the one given.
  const double wrapped = std::isfinite(degrees) ? std::remainder(degrees, 360.0) : degrees;
  if (!(wrapped == this->Rotation))
  {
    this->Rotation = wrapped;
    this->Modified();
  }
}

bool vtkMCVolumeEnvironment::Validate(std::string& why) const
{
  for (int c = 0; c < 3; ++c)
  {
    if (this->Mode == CONSTANT &&
      !(std::isfinite(this->ConstantColor[c]) && this->ConstantColor[c] >= 0.0))
    {
      std::ostringstream text;
      text << "the constant colour must be finite and >= 0, got " << this->ConstantColor[c];
      why = text.str();
      return false;
    }
  }
  if (!std::isfinite(this->Rotation) || !std::isfinite(this->Intensity))
  {
    why = "the rotation and the intensity must be finite numbers";
    return false;
  }
  return true;
}

bool vtkMCVolumeEnvironment::CopyImage(vtkImageData* image, Texture& texture, std::string& why)
{
  if (!image)
  {
    why = "no image";
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars || dims[0] < 1 || dims[1] < 1 || dims[2] != 1)
  {
    why = "the image must be a 2D image with point scalars";
    return false;
  }
  const int nc = scalars->GetNumberOfComponents();
  if (nc != 3 && nc != 4)
  {
    why = "the image must have 3 or 4 components (RGB or RGBA), not " + std::to_string(nc);
    return false;
  }
  texture.Width = dims[0];
  texture.Height = dims[1];
  texture.Rgb.resize(static_cast<size_t>(dims[0]) * dims[1] * 3);
  for (int y = 0; y < dims[1]; ++y)
  {
    for (int x = 0; x < dims[0]; ++x)
    {
      const vtkIdType src = static_cast<vtkIdType>(y) * dims[0] + x;
      const size_t dst = (static_cast<size_t>(dims[1] - 1 - y) * dims[0] + x) * 3;
      for (int c = 0; c < 3; ++c)
      {
        const double value = scalars->GetComponent(src, c);
        if (!std::isfinite(value) || value < 0.0)
        {
          why = "the image has a negative or non-finite value at pixel (" + std::to_string(x) +
            ", " + std::to_string(y) + ")";
          return false;
        }
        texture.Rgb[dst + c] = static_cast<float>(value);
      }
    }
  }
  return true;
}

bool vtkMCVolumeEnvironment::SetEquirectangularMap(vtkImageData* image)
{
  std::string why;
  Texture texture;
  if (!CopyImage(image, texture, why))
  {
    vtkErrorMacro("Equirectangular environment: " << why);
    return false;
  }
  this->Equirect = std::move(texture);
  this->Mode = EQUIRECTANGULAR;
  this->Modified();
  return true;
}

bool vtkMCVolumeEnvironment::SetCubeMap(vtkImageData* faces[6])
{
  static const char* names[6] = { "+X", "-X", "+Y", "-Y", "+Z", "-Z" };
  Texture textures[6];
  for (int f = 0; f < 6; ++f)
  {
    std::string why;
    if (!CopyImage(faces[f], textures[f], why))
    {
      vtkErrorMacro("Cube map face " << names[f] << ": " << why);
      return false;
    }
    if (textures[f].Width != textures[f].Height || textures[f].Width != textures[0].Width)
    {
      vtkErrorMacro("Cube map face " << names[f] << " is " << textures[f].Width << "x"
                                     << textures[f].Height
                                     << "; all faces must be square and of one size");
      return false;
    }
  }
  for (int f = 0; f < 6; ++f)
  {
    this->Faces[f] = std::move(textures[f]);
  }
  this->Mode = CUBE_MAP;
  this->Modified();
  return true;
}

// Bilinear lookup between texel centres; u wraps (equirectangular longitude) or clamps.
void vtkMCVolumeEnvironment::Texture::Bilinear(double u, double v, bool wrapU, double rgb[3]) const
{
  const double x = u * this->Width - 0.5;
  const double y = std::clamp(v * this->Height - 0.5, 0.0, this->Height - 1.0);
  const double x0f = std::floor(x);
  const double y0f = std::floor(y);
  const double fx = x - x0f;
  const double fy = y - y0f;
  auto column = [&](int i)
  {
    return wrapU ? ((i % this->Width) + this->Width) % this->Width
                 : std::clamp(i, 0, this->Width - 1);
  };
  const int x0 = column(static_cast<int>(x0f));
  const int x1 = column(static_cast<int>(x0f) + 1);
  const int y0 = static_cast<int>(y0f);
  const int y1 = std::min(y0 + 1, this->Height - 1);
  for (int c = 0; c < 3; ++c)
  {
    auto at = [&](int xi, int yi) {
      return static_cast<double>(this->Rgb[(static_cast<size_t>(yi) * this->Width + xi) * 3 + c]);
    };
    rgb[c] = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
      fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
  }
}

void vtkMCVolumeEnvironment::Radiance(const double direction[3], double rgb[3]) const
{
  const double rotation = vtkMath::RadiansFromDegrees(this->Rotation);
  switch (this->Mode)
  {
    case CONSTANT:
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = this->ConstantColor[c];
      }
      break;
    case EQUIRECTANGULAR:
    {
      const mcv::vec2 uv = mcv::mcvDirectionToEquirect(
        mcv::vec3(direction[0], direction[1], direction[2]), static_cast<float>(rotation));
      this->Equirect.Bilinear(uv.x, uv.y, true, rgb);
      break;
    }
    case CUBE_MAP:
    {
      const mcv::vec3 d = mcv::mcvEnvironmentFrame(
        mcv::vec3(direction[0], direction[1], direction[2]), static_cast<float>(rotation));
      mcv::vec2 st;
      const int face = mcv::mcvCubeFace(d, st);
      this->Faces[face].Bilinear(st.x, st.y, false, rgb);
      break;
    }
    default:
    {
      const mcv::vec3 sky = mcv::mcvSkyRadiance(mcv::mcvEnvironmentFrame(
        mcv::vec3(direction[0], direction[1], direction[2]), static_cast<float>(rotation)));
      rgb[0] = sky.x;
      rgb[1] = sky.y;
      rgb[2] = sky.z;
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] *= this->Intensity;
  }
}

bool vtkMCVolumeEnvironment::GetEquirectangularTexels(int size[2], std::vector<float>& rgb) const
{
  if (this->Mode == EQUIRECTANGULAR)
  {
    size[0] = this->Equirect.Width;
    size[1] = this->Equirect.Height;
    rgb = this->Equirect.Rgb;
    return true;
  }
  if (this->Mode != CUBE_MAP)
  {
    return false;
  }
  size[0] = 4 * this->Faces[0].Width;
  size[1] = 2 * this->Faces[0].Width;
  rgb.resize(static_cast<size_t>(size[0]) * size[1] * 3);
  for (int y = 0; y < size[1]; ++y)
  {
    for (int x = 0; x < size[0]; ++x)
    {
      const mcv::vec2 uv((x + 0.5f) / size[0], (y + 0.5f) / size[1]);
      mcv::vec2 st;
      const int face = mcv::mcvCubeFace(mcv::mcvEquirectToDirection(uv, 0.0f), st);
      double texel[3];
      this->Faces[face].Bilinear(st.x, st.y, false, texel);
      for (int c = 0; c < 3; ++c)
      {
        rgb[(static_cast<size_t>(y) * size[0] + x) * 3 + c] = static_cast<float>(texel[c]);
      }
    }
  }
  return true;
}

double vtkMCVolumeEnvironment::GetMaximumRadiance() const
{
  auto maxOf = [](const Texture& t)
  {
    return t.Rgb.empty() ? 0.0 : static_cast<double>(*std::max_element(t.Rgb.begin(), t.Rgb.end()));
  };
  double peak = 0.0;
  switch (this->Mode)
  {
    case CONSTANT:
      peak = std::max({ this->ConstantColor[0], this->ConstantColor[1], this->ConstantColor[2] });
      break;
    case EQUIRECTANGULAR:
      peak = maxOf(this->Equirect);
      break;
    case CUBE_MAP:
      for (const Texture& face : this->Faces)
      {
        peak = std::max(peak, maxOf(face));
      }
      break;
    default:
    {
      const mcv::vec3 sun = mcv::mcvSkyRadiance(mcv::mcvSkySunDirection());
      peak = std::max({ sun.x, sun.y, sun.z });
    }
  }
  return peak * this->Intensity;
}

void vtkMCVolumeEnvironment::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* modes[] = { "sky", "constant", "equirectangular", "cube map" };
  os << indent << "Mode: " << modes[this->Mode] << "\n";
  os << indent << "ConstantColor: " << this->ConstantColor[0] << " " << this->ConstantColor[1]
     << " " << this->ConstantColor[2] << "\n";
  os << indent << "Equirectangular: " << this->Equirect.Width << "x" << this->Equirect.Height
     << "\n";
  os << indent << "CubeFaceSize: " << this->Faces[0].Width << "\n";
  os << indent << "Rotation: " << this->Rotation << "\n";
  os << indent << "Intensity: " << this->Intensity << "\n";
}
