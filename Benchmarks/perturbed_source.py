"""The sampled source traced direction by direction against its perturbed
prediction (SourceDirections), through the plugin.

    pvpython Benchmarks/perturbed_source.py [--plugin Schlieren.so] [--pixels N]
             [--samples K] [--size M] [--shape Slit|Circle]

Renders Data/demo_volume.vti along +Y, Schlieren (knife edge, Cutoff 0.5),
SourceModel Sampled with K directions, Accuracy Custom from Standard (StepSize 1,
StepTolerance 1e-7, adaptive beams), once Traced and once Perturbed. Prints each
render's wall and CPU time and TracedRays, the films' RMS and largest
difference (units of the undisturbed irradiance, 0.5 behind the edge), and the
perturbed render's SourcePerturbationError. Figures only: nothing is asserted.
"""

import argparse
import os
import resource
import time

import numpy as np
from paraview.simple import Delete, LoadPlugin, XMLImageDataReader, servermanager
from vtkmodules.util import numpy_support

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", default=os.path.join(
    ROOT, "build", "lib", "paraview-5.11", "plugins", "Schlieren", "Schlieren.so"))
parser.add_argument("--input", default=os.path.join(ROOT, "Data", "demo_volume.vti"))
parser.add_argument("--pixels", type=int, default=128)
parser.add_argument("--samples", type=int, default=256)
parser.add_argument("--size", type=float, default=1e-3, help="SourceSize, m")
parser.add_argument("--shape", default="Slit")
parser.add_argument("--uniform", action="store_true",
                    help="beams not refined (BeamRefinement Uniform): the prediction's error alone")
args = parser.parse_args()
LoadPlugin(args.plugin, ns=globals())
volume = XMLImageDataReader(FileName=[args.input])


def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def render(directions):
    img = SchlierenImage(Input=volume, ViewAxis="+Y", Mode="Schlieren", SourceModel="Sampled",
                         Accuracy="Custom", SourceSamples=args.samples, SourceSize=args.size,
                         SourceShape=args.shape, SourceDirections=directions,
                         ImageResolution=[args.pixels, args.pixels])
    if args.uniform:
        img.BeamRefinement = "Uniform"
    t0, c0 = time.time(), cpu()
    img.UpdatePipeline()
    wall, used = time.time() - t0, cpu() - c0
    film = servermanager.Fetch(img)
    irradiance = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance")).copy()
    fd = film.GetFieldData()
    rays = fd.GetArray("TracedRays").GetValue(0)
    error = fd.GetArray("SourcePerturbationError")
    error = (error.GetValue(0), error.GetValue(1)) if error else None
    Delete(img)
    return irradiance, wall, used, rays, error


traced = render("Traced")
perturbed = render("Perturbed")
d = np.abs(perturbed[0] - traced[0])
for name, r in (("Traced", traced), ("Perturbed", perturbed)):
    print("%-9s %d^2, %d directions (%s %g m): %.2f s wall, %.2f s CPU, %d rays%s" % (
        name, args.pixels, args.samples, args.shape, args.size, r[1], r[2], r[3],
        "" if r[4] is None else ", check error %.3g pixels, %.3g of the source image" % r[4]))
print("difference: RMS %.3g, largest %.3g, pixels over 0.01: %d of %d" % (
    np.sqrt(np.mean(d**2)), d.max(), int((d > 0.01).sum()), d.size))
