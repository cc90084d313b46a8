"""Idle refinement in ParaView's Qt application (Documentation/ParaView.md).

    MCV_PARAVIEW_PLUGIN=... MCV_DATA_DIR=... xvfb-run -a paraview --dr --script=THIS

Shows CThead as "Monte-Carlo Isosurfaces" with "Refine Iterations" 5, renders once, and returns
to the application's event loop: the representation must reach 5 iterations with no further
Render() from anyone but itself, and then stop. A watcher on a timer of the view's interactor
checks and ends the process: exit 0 when refined, 1 when it did not within the time limit.
"""
import os
import time

from paraview import simple as pv

TARGET = 5
LIMIT_SECONDS = 240

pv.LoadPlugin(os.environ["MCV_PARAVIEW_PLUGIN"], remote=False, ns=globals())
reader = pv.OpenDataFile(os.path.join(os.environ["MCV_DATA_DIR"], "volumes", "CThead.mhd"))
view = pv.GetActiveViewOrCreate("RenderView")
display = pv.Show(reader, view)
pv.ColorBy(display, ("POINTS", "MetaImage"))
display.SetRepresentationType("Monte-Carlo Isosurfaces")
display.MCIsovalues = [700.0, 1700.0]
display.MCSubsurfaceScattering = "Off"
display.MCRefineIterations = TARGET
pv.Render(view)
start = time.time()
history = []


def iterations():
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("MCIterations").GetElement(0)


def watch(interactor, event):
    history.append(iterations())
    reached = history[-1] >= TARGET
    # Once there, it must stay there: three more looks with no growth past the limit.
    if reached and len(history) >= 4 and history[-4] >= TARGET:
        stopped = history[-1] == TARGET
        print("%s: refined while idle to %d iterations, the limit %d (seen %s)"
              % ("ok" if stopped else "FAIL", history[-1], TARGET, history[-8:]), flush=True)
        os._exit(0 if stopped else 1)
    if time.time() - start > LIMIT_SECONDS:
        print("FAIL: %s iterations after %d s of idle time" % (history[-8:], LIMIT_SECONDS),
              flush=True)
        os._exit(1)


interactor = view.GetInteractor()
interactor.AddObserver("TimerEvent", watch)
interactor.CreateRepeatingTimer(500)
