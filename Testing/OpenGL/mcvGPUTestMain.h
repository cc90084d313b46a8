// mcvGPUTestMain.h -- the main() of a gtest binary that needs an OpenGL context: where none can
// be made (an X-only VTK without a display) it says so and exits 125, which ctest reports as
// skipped (SKIP_RETURN_CODE 125). A VTK built with OSMesa or EGL makes its context without X.
// Include it once, in the test's .cxx.
#ifndef mcvGPUTestMain_h
#define mcvGPUTestMain_h

#include "mcvTestWindow.h"

#include "vtkNew.h"
#include "vtkRenderWindow.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

namespace mcvtest
{
// Whether this VTK can make an OpenGL context here: its render window needs X only when it is
// the X one (creating the object connects to nothing).
inline bool CanMakeOpenGLContext()
{
  vtkNew<vtkRenderWindow> window;
  return std::string(window->GetClassName()) != "vtkXOpenGLRenderWindow" || std::getenv("DISPLAY");
}
} // namespace mcvtest

int main(int argc, char** argv)
{
  if (!mcvtest::CanMakeOpenGLContext())
  {
    std::cout << "SKIPPED: no DISPLAY for VTK's X render window; run under xvfb-run -a\n";
    return 125;
  }
  ::testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  mcvtest::ProcessWindowSlot() = nullptr;
  return status;
}

#endif
