#include "vtkMCVolumeIsosurface.h"

#include "mcvSceneSnapshot.h"

#include "vtkObjectFactory.h"

#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkMCVolumeIsosurface);

int vtkMCVolumeIsosurface::DefaultPreset(int k, int count)
{
  return k == 0 && count > 1 ? PRESET_SKIN : PRESET_BONE;
}

void vtkMCVolumeIsosurface::ApplyPreset(int preset)
{
  const bool skin = preset == PRESET_SKIN;
  this->SetDiffuse(skin ? 0.85 : 0.9, skin ? 0.62 : 0.88, skin ? 0.52 : 0.8);
  const double ks = skin ? 0.06 : 0.25;
  this->SetSpecular(ks, ks, ks);
  this->SetSpecularExponent(skin ? 12.0 : 48.0);
  this->SetTransmission(skin ? 0.9 : 0.0, skin ? 0.6 : 0.0, skin ? 0.5 : 0.0);
  this->SetTransmissionExponent(skin ? 3.0 : 8.0);
  this->SetIndexOfRefraction(1.0);
  this->SetFresnelF0(skin ? 0.03 : 0.04);
  this->SetOpacity(skin ? 0.6 : 1.0);
  this->SetSpecularExponentGradientScale(0.0);
}

bool vtkMCVolumeIsosurface::IsTransmissive() const
{
  return this->Transmission[0] > 0.0 || this->Transmission[1] > 0.0 || this->Transmission[2] > 0.0;
}

bool vtkMCVolumeIsosurface::Validate(std::string& why) const
{
  // 1000 keeps a coefficient times the brightest radiance (mcv::kMaxRadiance) and its square
  // within float range, as the command line's scene file allows.
  auto colourOk = [&](const char* name, const double* c)
  {
    for (int i = 0; i < 3; ++i)
    {
      if (!(c[i] >= 0.0 && c[i] <= 1e3))
      {
        std::ostringstream text;
        text << name << " must be in [0, 1000], got " << c[i];
        why = text.str();
        return false;
      }
    }
    return true;
  };
  if (!std::isfinite(this->Value))
  {
    why = "value must be finite";
    return false;
  }
  return mcv::CheckNotNaN({ { "s", this->SpecularExponent }, { "q", this->TransmissionExponent },
                            { "ior", this->IndexOfRefraction }, { "f0", this->FresnelF0 },
                            { "opacity", this->Opacity },
                            { "s_gradient_scale", this->SpecularExponentGradientScale } },
           why) &&
    colourOk("kd", this->Diffuse) && colourOk("ks", this->Specular) &&
    colourOk("kt", this->Transmission);
}

void vtkMCVolumeIsosurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Value: " << this->Value << "\n";
  os << indent << "Diffuse: " << this->Diffuse[0] << " " << this->Diffuse[1] << " "
     << this->Diffuse[2] << "\n";
  os << indent << "Specular: " << this->Specular[0] << " " << this->Specular[1] << " "
     << this->Specular[2] << "\n";
  os << indent << "Transmission: " << this->Transmission[0] << " " << this->Transmission[1] << " "
     << this->Transmission[2] << "\n";
  os << indent << "SpecularExponent: " << this->SpecularExponent << "\n";
  os << indent << "TransmissionExponent: " << this->TransmissionExponent << "\n";
  os << indent << "IndexOfRefraction: " << this->IndexOfRefraction << "\n";
  os << indent << "FresnelF0: " << this->FresnelF0 << "\n";
  os << indent << "Opacity: " << this->Opacity << "\n";
  os << indent << "SpecularExponentGradientScale: " << this->SpecularExponentGradientScale << "\n";
}
