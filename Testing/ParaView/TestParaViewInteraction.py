"""Interactive frames in ParaView's Qt application (Documentation/VTKMapper.md).

    MCV_PARAVIEW_PLUGIN=... MCV_DATA_DIR=... xvfb-run -a paraview --dr --script=THIS

Shows CThead as "Monte-Carlo Isosurfaces", renders it still, then turns the camera in a loop
with ParaView's interactive renders (what a drag in the view does: the view asks for 5 frames/s),
then renders still again. Every turned frame must be an interactive one, the still render after
them the full plan from scratch; the frames per second while turning and the still iteration's
time are printed (not judged: these machines are noisy). Exits 0 when the frames were what they
should be, 1 otherwise.
"""
import os
import sys
import time

from paraview import simple as pv

FRAMES = 24

sys.path.insert(0, os.environ["MCV_PARAVIEW_TESTS"])
from cthead_in_paraview import show_cthead  # noqa: E402

# No refinement on the idle timer: the script renders.
view, display = show_cthead(globals(), 0)
view.ResetCamera()


def say(text):
    # ParaView's application sends print() to its output window: the terminal needs the fd.
    os.write(1, (text + "\n").encode())


def info(name):
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty(name).GetElement(0)


def turn():
    """The renders of the test; the failures found."""
    failures = []
    for _ in range(2):
        view.StillRender()
    still = info("MCLastFrameTime")
    if info("MCLastFrameInteractive"):
        failures.append("a still render drew an interactive frame")
    camera = view.GetActiveCamera()
    seconds, mapper = [], []
    for frame in range(FRAMES):
        camera.Azimuth(3.0)
        start = time.time()
        view.InteractiveRender()
        seconds.append(time.time() - start)
        mapper.append(info("MCLastFrameTime"))
        if not info("MCLastFrameInteractive"):
            failures.append("turned frame %d was not interactive" % frame)
    view.StillRender()
    if info("MCLastFrameInteractive") or info("MCIterations") != 1:
        failures.append("the still render after the turn was not the full plan from scratch "
                        "(interactive %d, %d iterations)" % (info("MCLastFrameInteractive"),
                                                             info("MCIterations")))
    # The first frames compile the interactive programs and settle the frame's size.
    def median(values):
        return sorted(values[6:])[len(values[6:]) // 2]

    say("ParaView, CThead at %s: %.1f interactive frames/s while turning (median %.3f s a frame, "
        "the mapper's part %.3f s), a still iteration %.3f s, the still render after the turn "
        "%.3f s" % ("x".join(str(v) for v in view.ViewSize), 1.0 / median(seconds),
                    median(seconds), median(mapper), still, info("MCLastFrameTime")))
    return failures


try:
    found = turn()
except Exception as error:  # the application's event loop would keep the process alive
    found = ["the script raised %r" % error]
for failure in found:
    say("FAIL: " + failure)
os._exit(1 if found else 0)
