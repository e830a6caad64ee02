"""The benchmarks' launcher over MPI ranks: a script run under mpiexec, each
rank under its own /usr/bin/time (Open MPI's --oversubscribe), so that each
rank's peak resident memory and CPU time can be told apart."""

import re
import subprocess


def launch_ranks(ranks, script, args):
    """Runs `pvbatch script args...` on `ranks` ranks. Returns each rank's
    (peak MB, CPU seconds, user and system) by rank, and the output."""
    wrapped = ('/usr/bin/time -f "rank ${OMPI_COMM_WORLD_RANK:-0} maxrss %M KB cpu %U %S" '
               'pvbatch --force-offscreen-rendering "$0" "$@"')
    out = subprocess.run(["mpiexec", "--oversubscribe", "-n", str(ranks), "sh", "-c", wrapped,
                          script] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True).stdout
    found = re.findall(r"rank (\d+) maxrss (\d+) KB cpu ([\d.]+) ([\d.]+)", out)
    return {int(r): (int(kb) / 1024, float(u) + float(s)) for r, kb, u, s in found}, out
