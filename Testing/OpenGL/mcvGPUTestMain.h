// mcvGPUTestMain.h -- the main() of a gtest binary that needs an OpenGL context: without a
// display it says so and exits 125, which ctest reports as skipped (SKIP_RETURN_CODE 125).
// Include it once, in the test's .cxx.
#ifndef mcvGPUTestMain_h
#define mcvGPUTestMain_h

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char** argv)
{
  if (!std::getenv("DISPLAY"))
  {
    std::cout << "SKIPPED: no DISPLAY for an OpenGL context; run under xvfb-run -a\n";
    return 125;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

#endif
