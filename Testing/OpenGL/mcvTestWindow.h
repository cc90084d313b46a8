// mcvTestWindow.h -- the one offscreen render window of a GPU test process. One window, so one X
// connection: a busy Xvfb can refuse a second one, and VTK aborts when a connection fails. main()
// (mcvGPUTestMain.h) releases it before the process exits: OSMesa tears its own state down in
// exit handlers, and a window destroyed after them crashes in OSMesaMakeCurrent.
#ifndef mcvTestWindow_h
#define mcvTestWindow_h

#include "vtkRenderWindow.h"
#include "vtkSmartPointer.h"

namespace mcvtest
{
inline vtkSmartPointer<vtkRenderWindow>& ProcessWindowSlot()
{
  static vtkSmartPointer<vtkRenderWindow> window;
  return window;
}

// The window, made on first use, at the given size.
inline vtkRenderWindow* ProcessWindow(int width, int height)
{
  vtkSmartPointer<vtkRenderWindow>& window = ProcessWindowSlot();
  if (!window)
  {
    window = vtkSmartPointer<vtkRenderWindow>::New();
    window->SetOffScreenRendering(1);
  }
  window->SetSize(width, height);
  return window;
}
} // namespace mcvtest

#endif
