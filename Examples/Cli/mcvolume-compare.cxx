// mcvolume-compare -- compares a rendered layer set (EXR) with a baseline EXR, with tolerances
// from the layers' per-pixel variance (vtkMCVolumeLayerComparison), for regression tests of
// applications that use MCVolume: `add_test(NAME my.image COMMAND mcvolume-compare out.exr
// baseline.exr)`.
//
// Exit status: 0 the images agree, 1 they differ, 2 bad arguments or unreadable files.
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkMCVolumeEXRReader.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <CLI/CLI.hpp>

#include <iostream>
#include <new>

namespace
{
vtkSmartPointer<vtkImageData> Read(const std::string& path)
{
  vtkNew<vtkMCVolumeEXRReader> reader;
  vtkNew<vtkCallbackCommand> quiet;
  reader->AddObserver(vtkCommand::ErrorEvent, quiet);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, quiet);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (*reader->GetErrorMessage())
  {
    std::cerr << "mcvolume-compare: error: " << reader->GetErrorMessage() << "\n";
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->ShallowCopy(reader->GetOutput());
  return image;
}
} // namespace

namespace
{
int Run(int argc, char** argv)
{
  CLI::App app{
    "mcvolume-compare: compare a layer set with a baseline, within its Monte-Carlo noise"
  };
  std::string test, baseline;
  double z = 5.0, outliers = 0.01, tolerance = 1e-4, mismatch = 0.01;
  app.add_option("test", test, "Rendered EXR")->required();
  app.add_option("baseline", baseline, "Baseline EXR")->required();
  app.add_option("--z", z, "|z| beyond which a Monte-Carlo value is an outlier")
    ->check(CLI::Range(1.0, 100.0));
  app.add_option("--outliers", outliers, "Largest fraction of outliers per layer")
    ->check(CLI::Range(0.0, 1.0));
  app.add_option("--tolerance", tolerance, "Relative tolerance of deterministic layers")
    ->check(CLI::Range(0.0, 1.0));
  app.add_option("--mismatch", mismatch, "Largest fraction of mismatching deterministic values")
    ->check(CLI::Range(0.0, 1.0));
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    return app.exit(e) == 0 ? 0 : 2;
  }
  vtkSmartPointer<vtkImageData> a = Read(test), b = Read(baseline);
  if (!a || !b)
  {
    return 2;
  }
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(a);
  compare->SetBaselineData(b);
  compare->SetZLimit(z);
  compare->SetOutlierFraction(outliers);
  compare->SetAbsoluteTolerance(tolerance);
  compare->SetMismatchFraction(mismatch);
  const bool same = compare->Compare();
  std::cout << compare->GetReport() << (same ? "PASS" : "FAIL") << ": " << test << " against "
            << baseline << "\n";
  return same ? 0 : 1;
}
} // namespace

// Anything thrown (a memory bomb's bad_alloc, a library's exception) is a message and a non-zero
// exit, never a crash; outputs are written under temporary names, so none is left half-written.
int main(int argc, char** argv)
{
  try
  {
    return Run(argc, argv);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "mcvolume-compare: error: out of memory\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "mcvolume-compare: error: " << e.what() << "\n";
  }
  return 1;
}
