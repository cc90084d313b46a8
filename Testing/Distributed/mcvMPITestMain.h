// mcvMPITestMain.h -- the main() of a gtest binary that ctest runs under mpirun -np N: MPI is
// started, every rank runs the same tests in the same order (their collective steps meet), only
// rank 0 prints, and the binary fails on every rank when any rank failed. Include it once.
#ifndef mcvMPITestMain_h
#define mcvMPITestMain_h

#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"

#include <gtest/gtest.h>

namespace mcvtest
{
inline vtkMultiProcessController* World()
{
  return vtkMultiProcessController::GetGlobalController();
}

// A callable run by main() before the tests (a GPU binary skips without a display); 0 to go on.
int BeforeDistributedTests();
} // namespace mcvtest

int main(int argc, char** argv)
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  ::testing::InitGoogleTest(&argc, argv);
  if (controller->GetLocalProcessId() != 0)
  {
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  }
  int status = mcvtest::BeforeDistributedTests();
  if (status == 0)
  {
    const int mine = RUN_ALL_TESTS();
    controller->AllReduce(&mine, &status, 1, vtkCommunicator::MAX_OP);
  }
  controller->Finalize();
  return status;
}

#endif
