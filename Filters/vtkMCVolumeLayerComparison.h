/**
 * @class vtkMCVolumeLayerComparison
 * @brief Compares a rendered layer set with a baseline (for instance one read by
 * vtkMCVolumeEXRReader), with tolerances derived from the layers' own per-pixel variance, so
 * that a regression test of a Monte-Carlo image neither flickers with the noise nor misses a
 * real change.
 *
 * For every layer L of the baseline (but the `.var` layers):
 * - Monte-Carlo layers (both sides have `L.var`): per pixel and channel the z-score
 *   (test - baseline) / sqrt(var_test + var_baseline), the variance floored at a quarter of the
 *   layer's mean (a variance estimated from a few samples is itself noisy); the layer fails when
 *   more than
 *   OutlierFraction of the values have |z| > ZLimit, or when the per-pixel mean z is biased:
 *   its t statistic over the pixels exceeds BiasLimit (a shift below the per-pixel noise that
 *   many pixels share, such as a 20 % change of a material at few samples).
 * - Deterministic layers (no `.var`, e.g. hit.depth): the layer fails when more than
 *   MismatchFraction of the values differ by more than AbsoluteTolerance times max(1, the
 *   baseline layer's largest magnitude).
 * Pixels whose `hit.surface` differs between the two (silhouettes that a last-bit change can
 * flip) are left out of the Monte-Carlo tests and counted against MismatchFraction. A layer
 * missing from the test, or images of different sizes, fail.
 */
#ifndef vtkMCVolumeLayerComparison_h
#define vtkMCVolumeLayerComparison_h

#include "MCVolumeFiltersModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>

class vtkImageData;

class MCVOLUMEFILTERS_EXPORT vtkMCVolumeLayerComparison : public vtkObject
{
public:
  static vtkMCVolumeLayerComparison* New();
  vtkTypeMacro(vtkMCVolumeLayerComparison, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The layer sets to compare.
  void SetTestData(vtkImageData* image);
  void SetBaselineData(vtkImageData* image);
  ///@}

  ///@{
  /// |z| above which a Monte-Carlo value is an outlier. Range [1, 100]. Default 5.
  vtkSetClampMacro(ZLimit, double, 1.0, 100.0);
  vtkGetMacro(ZLimit, double);
  ///@}

  ///@{
  /// Largest fraction of outliers a Monte-Carlo layer may have. Monte-Carlo estimates from few
  /// samples are heavy-tailed (fireflies): at 4 samples per pixel about 0.2 % of values pass
  /// |z| = 5 by chance; the bias test catches shifts that many pixels share. Range [0, 1].
  /// Default 0.01.
  vtkSetClampMacro(OutlierFraction, double, 0.0, 1.0);
  vtkGetMacro(OutlierFraction, double);
  ///@}

  ///@{
  /// |t| of the mean z above which a Monte-Carlo layer is biased. Range [1, 1e6]. Default 5.
  vtkSetClampMacro(BiasLimit, double, 1.0, 1e6);
  vtkGetMacro(BiasLimit, double);
  ///@}

  ///@{
  /// Relative tolerance of deterministic layers. Range [0, 1]. Default 1e-4.
  vtkSetClampMacro(AbsoluteTolerance, double, 0.0, 1.0);
  vtkGetMacro(AbsoluteTolerance, double);
  ///@}

  ///@{
  /// Largest fraction of mismatching deterministic values and silhouette pixels. Range [0, 1].
  /// Default 0.01.
  vtkSetClampMacro(MismatchFraction, double, 0.0, 1.0);
  vtkGetMacro(MismatchFraction, double);
  ///@}

  /// Runs the comparison; true when every layer passes.
  bool Compare();

  /// One line per layer with its figures, after Compare().
  const char* GetReport() { return this->Report.c_str(); }
  int GetNumberOfFailedLayers() { return this->FailedLayers; }

protected:
  vtkMCVolumeLayerComparison() = default;
  ~vtkMCVolumeLayerComparison() override = default;

  vtkSmartPointer<vtkImageData> Test;
  vtkSmartPointer<vtkImageData> Baseline;
  double ZLimit = 5.0;
  double OutlierFraction = 0.01;
  double AbsoluteTolerance = 1e-4;
  double MismatchFraction = 0.01;
  double BiasLimit = 5.0;
  std::string Report;
  int FailedLayers = 0;

private:
  vtkMCVolumeLayerComparison(const vtkMCVolumeLayerComparison&) = delete;
  void operator=(const vtkMCVolumeLayerComparison&) = delete;
};

#endif
