"""pvpython against an installed Schlieren, with PV_PLUGIN_PATH unset.

    pvpython TestInstalledPython.py by-name <plugin-dir> <volume.vti>
        LoadDistributedPlugin("Schlieren") finds the plugin by name (through the plugin list
        Schlieren.plugins.xml, named by PV_PLUGIN_CONFIG_FILE or by ParaView's paraview.conf),
        in <plugin-dir>, and its proxy renders the volume.
    pvpython TestInstalledPython.py wrapped <python-dir> <volume.vti> <examples-dir>
        The schlieren module from <python-dir> (Examples/render_shadowgraph.py's pipeline)
        renders the same image as the plugin's proxy SchlierenImage, value for value.
"""

import os
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from vtkmodules.util import numpy_support

RESOLUTION = 64
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


def inside(path, folder):
    path, folder = os.path.realpath(path), os.path.realpath(folder)
    return os.path.commonpath([path, folder]) == folder


def load_by_name(plugin_dir):
    check("PV_PLUGIN_PATH" not in os.environ, "PV_PLUGIN_PATH is not set")
    plugins = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()
    info = plugins.GetLocalInformation()
    listed = [info.GetPluginFileName(i) for i in range(info.GetNumberOfPlugins())
              if info.GetPluginName(i) == "Schlieren"]
    check(len(listed) == 1, "one plugin named Schlieren is listed: %s" % listed)
    check(all(inside(f, plugin_dir) for f in listed), "listed in %s" % plugin_dir)
    if "PV_PLUGIN_CONFIG_FILE" not in os.environ:  # that one loads what it lists at start-up
        check(not any(info.GetPluginLoaded(i) for i in range(info.GetNumberOfPlugins())
                      if info.GetPluginName(i) == "Schlieren"), "not loaded before asked for")
    LoadDistributedPlugin("Schlieren", ns=globals())
    check("SchlierenImage" in globals(), "SchlierenImage in paraview.simple after loading")


def proxy_irradiance(volume):
    reader = XMLImageDataReader(FileName=[volume])
    img = SchlierenImage(Input=reader)
    img.Density = ["POINTS", "rho"]
    img.ViewAxis = "+Y"
    img.ImageResolution = [RESOLUTION, RESOLUTION]
    img.Mode = "Shadowgraph"
    img.ScreenDistance = 1.0
    img.UpdatePipeline()
    film = servermanager.Fetch(img)
    return numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance"))


def main():
    mode, where, volume = sys.argv[1:4]
    if mode == "by-name":
        load_by_name(where)
        e = proxy_irradiance(volume)
        check(e.size == RESOLUTION * RESOLUTION and np.all(np.isfinite(e)),
              "the proxy renders %d finite pixels" % e.size)
        check(abs(e.mean() - 1.0) < 0.01, "mean irradiance %.5f within 1%% of 1" % e.mean())
    elif mode == "wrapped":
        import schlieren

        check(inside(schlieren.__file__, where), "schlieren from %s" % schlieren.__file__)
        sys.path.insert(0, sys.argv[4])
        import render_shadowgraph

        LoadDistributedPlugin("Schlieren", ns=globals())
        proxy = proxy_irradiance(volume)
        film = render_shadowgraph.shadowgraph(volume, RESOLUTION, 1.0)
        wrapped = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance"))
        check(wrapped.shape == proxy.shape, "same size: %s, %s" % (wrapped.shape, proxy.shape))
        if wrapped.shape == proxy.shape:
            difference = np.max(np.abs(wrapped.astype(float) - proxy.astype(float)))
            print("largest difference %g over %d pixels (irradiance %.4f .. %.4f)"
                  % (difference, proxy.size, proxy.min(), proxy.max()))
            check(difference == 0.0, "the wrapped class renders the proxy's image exactly")
    else:
        sys.exit("unknown mode %s" % mode)
    if failures:
        sys.exit("%d check(s) failed" % len(failures))


main()
