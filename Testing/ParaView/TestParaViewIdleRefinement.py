"""Idle refinement in ParaView's Qt application (Documentation/ParaView.md).

    MCV_PARAVIEW_PLUGIN=... MCV_DATA_DIR=... xvfb-run -a paraview --dr --script=THIS

Shows CThead as "Monte-Carlo Isosurfaces" with "Refine Iterations" 5, renders once, and returns
to the application's event loop: the representation must reach 5 iterations with no further
Render() from the script, and then stop (give or take the application's own renders). A watcher on a timer of the view's interactor
checks and ends the process: exit 0 when refined, 1 when it did not within the time limit.
"""
import os
import sys
import time

from paraview import simple as pv

TARGET = 5
# Renders the application makes by itself while the test runs (seen: one, after a few seconds).
APPLICATION_RENDERS = 2
LIMIT_SECONDS = 240

sys.path.insert(0, os.environ["MCV_PARAVIEW_TESTS"])
from cthead_in_paraview import show_cthead  # noqa: E402

view, display = show_cthead(globals(), TARGET)
pv.Render(view)
start = time.time()
history = []


def iterations():
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("MCIterations").GetElement(0)


def watch(interactor, event):
    history.append(iterations())
    # Done when the count has stood still at the limit for four looks (1.5 s). The application
    # may render the view itself now and then (an expose), which adds an iteration; refining
    # past the limit would add one every render, about every second here.
    last = history[-4:]
    if len(last) == 4 and len(set(last)) == 1 and last[0] >= TARGET:
        stopped = last[0] <= TARGET + APPLICATION_RENDERS
        print("%s: refined while idle to %d iterations, the limit %d (seen %s)"
              % ("ok" if stopped else "FAIL", last[0], TARGET, history[-10:]), flush=True)
        os._exit(0 if stopped else 1)
    if time.time() - start > LIMIT_SECONDS:
        print("FAIL: %s iterations after %d s of idle time" % (history[-8:], LIMIT_SECONDS),
              flush=True)
        os._exit(1)


interactor = view.GetInteractor()
interactor.AddObserver("TimerEvent", watch)
interactor.CreateRepeatingTimer(500)
