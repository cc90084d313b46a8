"""The scene the GUI tests share: the plugin loaded (MCV_PARAVIEW_PLUGIN) and CThead of the shared
data (MCV_DATA_DIR) shown as "Monte-Carlo Isosurfaces", skin 700 and bone 1700, no SSS."""
import os

from paraview import simple as pv


def show_cthead(namespace, refine_iterations):
    """The view and the display; `namespace` takes the plugin's proxies (a script's globals())."""
    pv.LoadPlugin(os.environ["MCV_PARAVIEW_PLUGIN"], remote=False, ns=namespace)
    reader = pv.OpenDataFile(os.path.join(os.environ["MCV_DATA_DIR"], "volumes", "CThead.mhd"))
    view = pv.GetActiveViewOrCreate("RenderView")
    display = pv.Show(reader, view)
    pv.ColorBy(display, ("POINTS", "MetaImage"))
    display.SetRepresentationType("Monte-Carlo Isosurfaces")
    display.MCIsovalues = [700.0, 1700.0]
    display.MCSubsurfaceScattering = "Off"
    display.MCRefineIterations = refine_iterations
    return view, display
