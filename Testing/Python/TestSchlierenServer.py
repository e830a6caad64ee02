"""pvpython test of the client-server way: start `pvserver` on 2 MPI ranks,
connect to it, render the distributed tests' lens case there (each server rank
tracing its own piece) and compare with the 1-rank film.

    pvpython TestSchlierenServer.py <Schlieren.so> <work-dir> <mpiexec> <pvserver>

work-dir: TestSchlierenDistributed.py's (its volumes and reference films).
"""

import os
import subprocess
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util import numpy_support

plugin, work, mpiexec, pvserver = sys.argv[1:5]
port = 11111 + os.getpid() % 1000
log_path = os.path.join(work, "pvserver_%d.log" % port)
log = open(log_path, "w")
server = subprocess.Popen(
    [mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", "2", pvserver,
     "--force-offscreen-rendering", "--server-port=%d" % port],
    stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
    # pvpython is an MPI singleton: its Open MPI variables would make mpiexec a nested launch.
    env={k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))})
try:
    # pvserver says when it listens.
    deadline = time.time() + 120
    while "Accepting connection" not in open(log_path).read():
        if server.poll() is not None or time.time() > deadline:
            raise RuntimeError("pvserver did not start listening:\n" + open(log_path).read())
        time.sleep(0.5)
    Connect("localhost", port)
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    print("connected to a pvserver of %d ranks" % ranks)
    if ranks != 2:
        raise RuntimeError("expected 2 server ranks, got %d" % ranks)
    LoadPlugin(plugin, remote=True, ns=globals())
    reader = XMLPartitionedImageDataReader(FileName=[os.path.join(work, "lens.pvti")])
    img = SchlierenImage(Input=reader)
    img.Density = ["POINTS", "rho"]
    img.ImageResolution = [48, 40]
    img.ViewAxis = "+Z"
    img.ScreenDistance = 0.3
    img.UpdatePipeline()
    data = servermanager.Fetch(img, 0)
    film = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("Irradiance"))
    trace = data.GetFieldData().GetArray("PieceTrace")
    stats = numpy_support.vtk_to_numpy(trace).reshape(-1, trace.GetNumberOfComponents())
    ref = np.load(os.path.join(work, "distributed_reference.npz"))["lens_z"]
    difference = float(np.max(np.abs(film.astype(np.float64) - ref)))
    print("largest difference from the 1-rank film: %.3g; rays handed over %d"
          % (difference, stats[:, 1].sum()))
    if difference > 1e-5 or stats.shape[0] != 2 or stats[:, 1].sum() == 0:
        raise RuntimeError("the pvserver film differs from the 1-rank film or was not shared")
    Disconnect()
    print("the 2-rank pvserver film equals the 1-rank film")
finally:
    log.close()
    server.terminate()
    try:
        server.wait(timeout=30)
    except subprocess.TimeoutExpired:
        server.kill()
