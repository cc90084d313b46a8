// mcvInteract.h -- the interactive loop of the viewers (mcvolume-view, mcvolume-render --view):
// a trackball interactor that keeps refining while the window is idle, each render adding one
// progressive iteration (moving the camera restarts the accumulation). While the user drags, the
// interactor asks for 15 frames/s and the mapper draws interactive frames
// (Documentation/VTKMapper.md); letting go returns to the still rate and the full plan.
#ifndef mcvInteract_h
#define mcvInteract_h

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkInteractorStyleTrackballCamera.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"

namespace mcvcli
{
inline void Interact(vtkRenderWindow* window)
{
  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor->SetInteractorStyle(style);
  interactor->SetRenderWindow(window);
  interactor->Initialize();
  vtkNew<vtkCallbackCommand> refine;
  refine->SetClientData(window);
  refine->SetCallback([](vtkObject*, unsigned long, void* client, void*)
    { static_cast<vtkRenderWindow*>(client)->Render(); });
  interactor->AddObserver(vtkCommand::TimerEvent, refine);
  interactor->CreateRepeatingTimer(30);
  interactor->Start();
}
} // namespace mcvcli

#endif
