#include "vtkMCVolumeIsosurface.h"

#include "vtkObjectFactory.h"

#include <cmath>

vtkStandardNewMacro(vtkMCVolumeIsosurface);

bool vtkMCVolumeIsosurface::IsTransmissive() const
{
  return this->Transmission[0] > 0.0 || this->Transmission[1] > 0.0 ||
    this->Transmission[2] > 0.0;
}

bool vtkMCVolumeIsosurface::Validate(std::string& why) const
{
  auto colourOk = [&](const char* name, const double* c) {
    for (int i = 0; i < 3; ++i)
    {
      if (!std::isfinite(c[i]) || c[i] < 0.0)
      {
        why = std::string(name) + " must be finite and >= 0";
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
  return colourOk("kd", this->Diffuse) && colourOk("ks", this->Specular) &&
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
  os << indent << "Transmission: " << this->Transmission[0] << " " << this->Transmission[1]
     << " " << this->Transmission[2] << "\n";
  os << indent << "SpecularExponent: " << this->SpecularExponent << "\n";
  os << indent << "TransmissionExponent: " << this->TransmissionExponent << "\n";
  os << indent << "IndexOfRefraction: " << this->IndexOfRefraction << "\n";
  os << indent << "FresnelF0: " << this->FresnelF0 << "\n";
  os << indent << "Opacity: " << this->Opacity << "\n";
  os << indent << "SpecularExponentGradientScale: " << this->SpecularExponentGradientScale
     << "\n";
}
