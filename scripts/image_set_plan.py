"""Plans of image sets: what scripts/render_image_set.py renders. Plain Python 3 with numpy.

A plan is a JSON or TOML file (docs/guide/image-sets.md) with these sections, all optional:

    snapshots   "all" (default), a list of snapshot indices, or {"every": k}
    set         {Property: value}: settings of every image
    cases       [{Property: value, ...}, ...]: explicit combinations, one after another
    sweep       {Property: [values] | {"range": [first, last], "count": n}}: every combination
                (the last property fastest)
    draw        {"count": n, "seed": s, Property: {"uniform": [a, b]} | {"log_uniform": [a, b]}
                | {"integers": [a, b]} | {"choice": [values]}}: n random draws per combination
    outputs     arrays to keep: Irradiance (default), Counts (Sensor "Camera"), Deflection,
                OpticalPathDifference

Images run over snapshots, then cases, then the sweep's combinations, then the draws.
Property names and values are those of paraview.simple's SchlierenImage. A property is
named in one section only. Draws are seeded by (seed, image index): the same plan gives
the same values on any number of ranks and in any run, resumed or not (an edit that adds
or removes images renumbers the images after it, and so redraws them).
"""

import itertools
import json

import numpy as np

SECTIONS = ("snapshots", "set", "cases", "sweep", "draw", "outputs")
DISTRIBUTIONS = ("uniform", "log_uniform", "integers", "choice")
OUTPUTS = ("Irradiance", "Counts", "Deflection", "OpticalPathDifference")


class PlanError(ValueError):
    """A plan that cannot be rendered; the message names the section and the entry."""


def read_plan(path):
    """The plan in a .json or .toml file, as a dict."""
    try:
        if path.endswith(".toml"):
            import tomllib  # Python 3.11's own

            with open(path, "rb") as f:
                return tomllib.load(f)
        with open(path) as f:
            return json.load(f)
    except (ValueError, OSError) as e:
        raise PlanError("cannot read the plan %s: %s" % (path, e)) from None


def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x)


def _is_int(x):
    return isinstance(x, int) and not isinstance(x, bool)


def _sweep_values(name, spec):
    if isinstance(spec, list):
        if not spec:
            raise PlanError("sweep.%s: an empty list" % name)
        return spec
    if isinstance(spec, dict) and set(spec) == {"range", "count"}:
        first_last, count = spec["range"], spec["count"]
        if not (isinstance(first_last, list) and len(first_last) == 2
                and all(_is_number(v) for v in first_last)):
            raise PlanError("sweep.%s.range: give [first, last], two finite numbers, got %r"
                            % (name, first_last))
        if not (_is_int(count) and count >= 1):
            raise PlanError("sweep.%s.count: an integer >= 1, got %r" % (name, count))
        # Exact ends; a one-value range is its first value.
        return [float(v) for v in np.linspace(first_last[0], first_last[1], count)]
    raise PlanError("sweep.%s: give a list of values or {\"range\": [first, last], "
                    "\"count\": n}, got %r" % (name, spec))


def _check_distribution(name, spec):
    if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in DISTRIBUTIONS):
        raise PlanError("draw.%s: give one of %s, e.g. {\"uniform\": [a, b]}, got %r"
                        % (name, ", ".join(DISTRIBUTIONS), spec))
    kind, arg = next(iter(spec.items()))
    if kind == "choice":
        if not (isinstance(arg, list) and arg):
            raise PlanError("draw.%s.choice: a non-empty list, got %r" % (name, arg))
        return
    if not (isinstance(arg, list) and len(arg) == 2 and all(_is_number(v) for v in arg)
            and arg[0] <= arg[1]):
        raise PlanError("draw.%s.%s: give [low, high], finite numbers with low <= high, got %r"
                        % (name, kind, arg))
    if kind == "integers" and not all(_is_int(v) for v in arg):
        raise PlanError("draw.%s.integers: integer bounds, got %r" % (name, arg))
    if kind == "log_uniform" and arg[0] <= 0:
        raise PlanError("draw.%s.log_uniform: bounds > 0, got %r" % (name, arg))


def _draw(rng, spec):
    kind, arg = next(iter(spec.items()))
    if kind == "uniform":
        return float(rng.uniform(arg[0], arg[1]))
    if kind == "log_uniform":
        return float(np.exp(rng.uniform(np.log(arg[0]), np.log(arg[1]))))
    if kind == "integers":
        return int(rng.integers(arg[0], arg[1], endpoint=True))
    return arg[int(rng.integers(0, len(arg)))]


class Plan:
    """A checked plan: `images(snapshot_count)` lists what to render."""

    def __init__(self, plan):
        if not isinstance(plan, dict):
            raise PlanError("a plan is a JSON object (TOML table), got %r" % type(plan).__name__)
        unknown = sorted(set(plan) - set(SECTIONS))
        if unknown:
            raise PlanError("unknown plan section(s) %s: the sections are %s"
                            % (", ".join(unknown), ", ".join(SECTIONS)))
        self.raw = plan
        self.fixed = plan.get("set", {})
        if not isinstance(self.fixed, dict):
            raise PlanError("set: a table of Property: value, got %r" % (self.fixed,))
        self.cases = plan.get("cases", [{}])
        if not (isinstance(self.cases, list) and self.cases
                and all(isinstance(c, dict) for c in self.cases)):
            raise PlanError("cases: a non-empty list of tables of Property: value")
        sweep = plan.get("sweep", {})
        if not isinstance(sweep, dict):
            raise PlanError("sweep: a table of Property: values")
        self.sweep = [(name, _sweep_values(name, spec)) for name, spec in sweep.items()]
        if not isinstance(plan.get("draw", {}), dict):
            raise PlanError("draw: a table with count, seed and Property: distribution")
        draw = dict(plan.get("draw", {}))
        self.draw_count = draw.pop("count", 1)
        self.seed = draw.pop("seed", 0)
        if not (_is_int(self.draw_count) and self.draw_count >= 1):
            raise PlanError("draw.count: an integer >= 1 (the draws per combination), got %r"
                            % (self.draw_count,))
        if not (_is_int(self.seed) and self.seed >= 0):
            raise PlanError("draw.seed: an integer >= 0, got %r" % (self.seed,))
        for name, spec in draw.items():
            _check_distribution(name, spec)
        self.draws = list(draw.items())
        if self.draw_count > 1 and not self.draws:
            raise PlanError("draw.count is %d but draw names no property to draw: the draws "
                            "would be %d identical images" % (self.draw_count, self.draw_count))
        self.outputs = plan.get("outputs", ["Irradiance"])
        if not (isinstance(self.outputs, list) and self.outputs
                and all(o in OUTPUTS for o in self.outputs)
                and len(set(self.outputs)) == len(self.outputs)):
            raise PlanError("outputs: a list of distinct names among %s, got %r"
                            % (", ".join(OUTPUTS), self.outputs))
        self._check_each_named_once()

    def _check_each_named_once(self):
        where = {}
        places = [("set", self.fixed)] + [("sweep", dict(self.sweep)), ("draw", dict(self.draws))]
        for section, names in places:
            for name in names:
                if name in where:
                    raise PlanError("%s is named in both %s and %s: name it once"
                                    % (name, where[name], section))
                where[name] = section
        for k, case in enumerate(self.cases):
            for name in case:
                if name in where:
                    raise PlanError("cases[%d].%s is also named in %s: name it once"
                                    % (k, name, where[name]))

    def property_names(self):
        """Every property the plan names, in the plan's order."""
        names = list(self.fixed)
        for case in self.cases:
            names += [n for n in case if n not in names]
        return names + [n for n, _ in self.sweep] + [n for n, _ in self.draws]

    def varied_names(self):
        """The properties that change from image to image."""
        names = []
        for case in self.cases if len(self.cases) > 1 else []:
            names += [n for n in case if n not in names]
        return names + [n for n, _ in self.sweep] + [n for n, _ in self.draws]

    def snapshot_indices(self, count):
        spec = self.raw.get("snapshots", "all")
        if spec == "all":
            return list(range(count))
        if isinstance(spec, dict) and set(spec) == {"every"}:
            every = spec["every"]
            if not (_is_int(every) and every >= 1):
                raise PlanError("snapshots.every: an integer >= 1, got %r" % (every,))
            return list(range(0, count, every))
        if isinstance(spec, list) and spec and all(_is_int(i) for i in spec):
            bad = [i for i in spec if not 0 <= i < count]
            if bad:
                raise PlanError("snapshots: indices %s outside 0 .. %d (the input has %d)"
                                % (bad, count - 1, count))
            if len(set(spec)) != len(spec):
                raise PlanError("snapshots: %s names a snapshot twice" % (spec,))
            return spec
        raise PlanError("snapshots: \"all\", a list of indices or {\"every\": k}, got %r"
                        % (spec,))

    def images(self, snapshot_count):
        """Every image as a dict: image (index), snapshot (the input's snapshot
        index), settings (every property the plan sets, in the plan's order),
        varied (those that change between images)."""
        combos = list(itertools.product(*[values for _, values in self.sweep]))
        varied = self.varied_names()
        out = []
        for snapshot in self.snapshot_indices(snapshot_count):
            for case in self.cases:
                for combo in combos:
                    for _ in range(self.draw_count):
                        index = len(out)
                        settings = dict(self.fixed)
                        settings.update(case)
                        settings.update(zip([n for n, _ in self.sweep], combo))
                        rng = np.random.default_rng([self.seed, index])
                        for name, spec in self.draws:
                            settings[name] = _draw(rng, spec)
                        out.append({"image": index, "snapshot": snapshot, "settings": settings,
                                    "varied": {n: settings[n] for n in varied if n in settings}})
        return out
