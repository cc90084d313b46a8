// mcvDistributedTest.h -- what the sample-parallel tests of both backends share: the ranks'
// figures gathered on every rank, and the comparison of a merged render with one process's.
#ifndef mcvDistributedTest_h
#define mcvDistributedTest_h

#include "mcvTestScene.h"

#include "vtkFieldData.h"
#include "vtkMultiProcessController.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mcvtest
{
// Every rank's `value`, in rank order.
inline std::vector<double> Gathered(vtkMultiProcessController* world, double value)
{
  std::vector<double> all(world->GetNumberOfProcesses());
  world->AllGather(&value, all.data(), 1);
  return all;
}

// Every point-data array of `merged` equals `alone`'s within float rounding: the ranks drew the
// samples one process draws, so only the order of the float operations differs.
inline void ExpectSameLayers(vtkImageData* merged, vtkImageData* alone, double relative)
{
  vtkPointData* expected = alone->GetPointData();
  ASSERT_EQ(merged->GetPointData()->GetNumberOfArrays(), expected->GetNumberOfArrays());
  for (int a = 0; a < expected->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* want = expected->GetArray(a);
    vtkDataArray* got = merged->GetPointData()->GetArray(want->GetName());
    ASSERT_NE(got, nullptr) << want->GetName();
    double worst = 0.0;
    vtkIdType at = -1;
    for (vtkIdType i = 0; i < want->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < want->GetNumberOfComponents(); ++c)
      {
        const double w = want->GetComponent(i, c), g = got->GetComponent(i, c);
        const double off = std::abs(g - w) / std::max(std::abs(w), 1e-3);
        if (!(off <= worst))
        {
          worst = off;
          at = i;
        }
      }
    }
    EXPECT_LE(worst, relative) << want->GetName() << " at pixel " << at;
  }
}

// The field data's sample counts (X.samples) and iterations agree.
inline void ExpectSameCounts(vtkImageData* merged, vtkImageData* alone)
{
  vtkFieldData* expected = alone->GetFieldData();
  for (int a = 0; a < expected->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* want = expected->GetArray(a);
    vtkDataArray* got = want ? merged->GetFieldData()->GetArray(want->GetName()) : nullptr;
    if (want && got)
    {
      EXPECT_EQ(got->GetComponent(0, 0), want->GetComponent(0, 0)) << want->GetName();
    }
  }
}
} // namespace mcvtest

#endif
