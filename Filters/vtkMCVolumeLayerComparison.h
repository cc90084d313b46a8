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
 *   many pixels share, such as a 20 % change of a material at few samples), unless that mean is
 *   below a thousandth of the per-pixel noise (float rounding that moves every pixel alike).
 * - Deterministic layers (no `.var`, e.g. hit.depth): the layer fails when more than
 *   MismatchFraction of the values differ by more than AbsoluteTolerance times max(1, the
 *   baseline layer's largest magnitude).
 * - Denoised layers (`X.denoised`, mcvolume.denoise) by the z-test with the raw layer's `X.var`
 *   (more than the denoised noise: lenient per pixel, while the bias test catches a change); one
 *   without a raw variance (beauty.denoised) is not compared.
 * - The `iterations` layer (adaptive sampling's per-pixel count, chosen by each render's own
 *   noise) by its total: the work spent, within MismatchFraction.
 * Pixels whose `hit.surface` differs between the two (silhouettes that a last-bit change can
 * flip) are left out of the Monte-Carlo tests and counted against MismatchFraction. A layer
 * missing from the test, or images of different sizes, fail.
 *
 * CompareHits() measures the first hits where both sets hit the same surface: the distance
 * between the hit positions in voxels and the angle between the normals, as quantiles, and the
 * pixels that hit another surface (or miss on one side). The tests and the convergence tool
 * measure the GPU's hits against the reference's exact roots with it.
 */
#ifndef vtkMCVolumeLayerComparison_h
#define vtkMCVolumeLayerComparison_h

#include "MCVolumeFiltersModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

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

  ///@{
  /// World length of a voxel for CompareHits() (position errors are reported in voxels).
  /// Range (0, inf). Default 1.
  vtkSetClampMacro(VoxelSize, double, 1e-300, VTK_DOUBLE_MAX);
  vtkGetMacro(VoxelSize, double);
  ///@}

  /// Compares hit.position, hit.normal and hit.surface of the two sets; false (with a VTK error)
  /// when a set lacks them or the sizes differ.
  bool CompareHits();
  ///@{
  /// Figures of the last CompareHits(), over pixels where both hit the same surface: the
  /// q-quantile (q in [0, 1]) and the RMS of the position error in voxels, and the q-quantile of
  /// the normal's angle error in degrees; 0 when no pixel was compared.
  double GetPositionErrorQuantile(double q);
  double GetPositionRMSError();
  double GetNormalErrorQuantile(double q);
  ///@}
  ///@{
  /// Pixels compared by the last CompareHits(), and those hitting another surface (or missing on
  /// one side only).
  vtkIdType GetNumberOfComparedPixels()
  {
    return static_cast<vtkIdType>(this->PositionErrors.size());
  }
  vtkIdType GetNumberOfMismatchedPixels() { return this->MismatchedPixels; }
  ///@}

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
  double VoxelSize = 1.0;
  std::string Report;
  int FailedLayers = 0;
  std::vector<double> PositionErrors; // sorted
  std::vector<double> NormalErrors;   // sorted
  vtkIdType MismatchedPixels = 0;

  // Pixels whose hit.surface differs between the two sets, and their count.
  std::vector<bool> Silhouettes(vtkIdType& count);
  // One line of the report for a layer of the baseline; false when it fails.
  bool CompareIterations(std::string& line);
  bool CompareLayer(
    const std::string& name, const std::vector<bool>& silhouette, std::string& line);

private:
  vtkMCVolumeLayerComparison(const vtkMCVolumeLayerComparison&) = delete;
  void operator=(const vtkMCVolumeLayerComparison&) = delete;
};

#endif
