"""pvbatch test of the film on screen, headless: Show into the plugin's film view and into a
plain 3D view, SaveScreenshot of each, and the pictures checked. Debian's ParaView renders
through X only, so ctest runs this under xvfb-run (docs/guide/view-and-film.md).

    xvfb-run -a pvbatch TestFilmScreenshot.py <Schlieren.so> <demo_volume.vti> <out-dir>

Checks: the film view's screenshot is grey (R = G = B everywhere) and shows the flow (its
film pixels span many grey levels), the film fills the view's middle; a +Y film shown in a
3D view faces the camera (it covers a large share of the picture, not an edge-on line);
after Sensor = 'Camera' and an Apply the film view still shows grey, over the counts' full
scale; after Mode = 'Schlieren' the colour map's range follows the film's new GreyRange when
the film is coloured by Irradiance, and stays on the irradiance's own range under the camera.
Exits non-zero on failure.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview.modules.vtkRemotingViews import vtkSMPVRepresentationProxy
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkIOImage import vtkPNGReader

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what, flush=True)
    if not ok:
        failures.append(what)


plugin, demo, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
LoadPlugin(plugin, ns=globals())


def picture(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    nx, ny, _ = data.GetDimensions()
    values = numpy_support.vtk_to_numpy(data.GetPointData().GetScalars())
    return values.reshape(ny, nx, -1)[:, :, :3].astype(int)


def shot(view, name):
    path = os.path.join(out, name)
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[400, 400])
    return picture(path)


reader = XMLImageDataReader(FileName=[demo])
reader.UpdatePipeline()
img = SchlierenImage(Input=reader)
img.Density = ["POINTS", "rho"]
img.Mode = "Shadowgraph"
img.ViewAxis = "+Y"
img.ScreenDistance = 1.0
img.ImageResolution = [256, 256]

film_view = CreateView("SchlierenFilmView")
film_view.OrientationAxesVisibility = 0
shown = Show(img, film_view)
film_view.ResetCamera()
rgb = shot(film_view, "film_view.png")


def is_grey(rgb):
    """The film's part of the picture (its middle 60 %: the view's background is ParaView's)."""
    film = rgb[80:320, 80:320]
    return bool(np.all(film[:, :, 0] == film[:, :, 1]) and np.all(film[:, :, 1] == film[:, :, 2]))


middle = rgb[150:250, 150:250, 0]
check(is_grey(rgb), "the film view shows the film in grey")
check(len(np.unique(middle)) > 20, "the film's middle spans %d grey levels"
      % len(np.unique(middle)))

# A plain 3D view: a +Y film lies in the x-z plane; it must face the camera.
render_view = CreateView("RenderView")
render_view.OrientationAxesVisibility = 0
Show(img, render_view)
ResetCamera(render_view)
rgb3 = shot(render_view, "render_view.png")
background = rgb3[0, 0]
covered = np.mean(np.any(rgb3 != background, axis=2))
check(covered > 0.3, "a +Y film shown in a 3D view faces the camera (it covers %.0f %% of the "
      "picture)" % (100 * covered))

# The camera: the view stays grey, the map over the counts' full scale.
img.Sensor = "Camera"
img.UpdatePipeline()
rgb = shot(film_view, "film_view_camera.png")
check(is_grey(rgb) and len(np.unique(rgb[150:250, 150:250, 0])) > 20,
      "with the camera the film view stays grey and shows the flow")

# Coloured by Irradiance, the map follows GreyRange when the mode changes it.
# (The GUI's array menu calls SetScalarColoring; paraview.simple's ColorBy
# also rescales the map to the data range, as its documentation says.)
img.Sensor = "Irradiance"
img.UpdatePipeline()
vtkSMPVRepresentationProxy.SetScalarColoring(shown.SMProxy, "Irradiance", vtkDataObject.POINT)
Render(film_view)
lut = shown.LookupTable
before = list(lut.RGBPoints[0::4][::len(lut.RGBPoints[0::4]) - 1])
img.Mode = "Schlieren"
img.UpdatePipeline()
Render(film_view)
after = list(lut.RGBPoints[0::4][::len(lut.RGBPoints[0::4]) - 1])
rgb = shot(film_view, "film_view_irradiance.png")
check(before == [0.0, 2.0] and after == [0.0, 1.0] and is_grey(rgb),
      "coloured by Irradiance, the map spans GreyRange: %s, then %s after Mode = 'Schlieren'"
      % (before, after))

# Under the camera GreyRange is the counts' full scale; Irradiance keeps its own range.
img.Sensor = "Camera"
img.UpdatePipeline()
Render(film_view)
camera_range = list(lut.RGBPoints[0::4][::len(lut.RGBPoints[0::4]) - 1])
rgb = shot(film_view, "film_view_camera_irradiance.png")
check(camera_range == [0.0, 1.0] and len(np.unique(rgb[150:250, 150:250, 0])) > 20,
      "with the camera, Irradiance stays grey over its own range %s" % camera_range)

# Views go before the exit: pvbatch 5.11 leaving through sys.exit with a view
# alive dies of an X error (GLXBadContext, status 1), plugin or not.
for view in GetViews():
    Delete(view)
sys.exit(1 if failures else 0)
