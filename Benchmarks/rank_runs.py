"""The benchmarks' launcher over MPI ranks: a script run under mpiexec, each
rank under its own /usr/bin/time (Open MPI's --oversubscribe), so that each
rank's peak resident memory and CPU time can be told apart."""

import re
import subprocess
import sys
import time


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


def print_rises(script, counts, args_of, shown):
    """For each rank count: `script` run with args_of("baseline") and then
    args_of("run"); prints the run's output lines starting with `shown` and
    each rank's peak memory and CPU time with their rise over the baseline's."""
    for ranks in counts:
        base, _ = launch_ranks(ranks, script, args_of("baseline"))
        peak, out = launch_ranks(ranks, script, args_of("run"))
        print("%d rank(s):" % ranks)
        for line in out.splitlines():
            if line.startswith(shown):
                print("  " + line)
        for r in sorted(peak):
            b = base.get(r, (0, 0))
            print("  rank %d: peak %.0f MB, rise %+.0f MB; CPU %.1f s, %+.1f s over the baseline's"
                  % (r, peak[r][0], peak[r][0] - b[0], peak[r][1], peak[r][1] - b[1]))
        sys.stdout.flush()


class StageClock:
    """This rank's time in each stage a filter's progress names, from its
    ProgressEvent (on `algorithm`, the filter's client-side object) while it
    runs between start() and stop()."""

    def __init__(self, algorithm):
        self.algorithm, self.stages, self.tag = algorithm, [], None

    def _seen(self, caller, event):
        text = caller.GetProgressText() or ""
        if not self.stages or self.stages[-1][0] != text:
            self.stages.append((text, time.perf_counter()))

    def start(self):
        self.begun = time.perf_counter()
        self.tag = self.algorithm.AddObserver("ProgressEvent", self._seen)

    def stop(self):
        """The wall time since start(), seconds; report() then gives the stages."""
        self.wall = time.perf_counter() - self.begun
        self.algorithm.RemoveObserver(self.tag)
        return self.wall

    def report(self):
        spent = {}
        ends = self.stages[1:] + [("", self.begun + self.wall)]
        for (text, at), (_, until) in zip(self.stages, ends):
            spent[text] = spent.get(text, 0.0) + until - at
        return ", ".join("%s %.2f s" % (t or "(unnamed)", v) for t, v in spent.items())
