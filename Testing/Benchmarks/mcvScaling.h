// mcvScaling.h -- the benchmark's cost study (mcvolume-bench --scaling FILE.csv): each pass's time
// on both renderers as one thing grows and the rest stays at the base scene (CThead under Grace,
// skin 700 + bone 1700, preview preset, one iteration, 256 x 256): the volume resampled over the
// same box to 64^3 ... 512^3 and 1024 x 1024 x 8, the image from 128^2 to 1024^2, the iterations
// from 1 to 8, the isosurfaces from 1 to 4. One CSV row per (series, value, renderer, pass).
#ifndef mcvScaling_h
#define mcvScaling_h

#include <string>

class vtkMCVolumeReferenceRenderer;

namespace mcvbench
{
// `scene` holds the base scene with CThead as its input; false where the file cannot be written
// or a render fails (with the reason on stderr).
bool RunScaling(vtkMCVolumeReferenceRenderer* scene, const std::string& csvPath, bool gpu);
} // namespace mcvbench

#endif
