#!/usr/bin/env python3
"""Fails when a file of a Core stage includes a stage above it.

The stages, lowest first (Core/include/schlieren/<stage>/ and Core/src/<stage>/):
  support < medium < rays < beams < optics < sensor < scene < imager < modes < render
The scene (what a user asks for) sits below the imager, so that a render can
take it; render (the core's entry point) above every mode, which it chooses from. Settings headers (<stage>/*Settings.h) are the ground floor beside
support: any file may include them, and they include only support and other
settings headers. The scene's headers include only settings headers (and
support and each other): the scene description pulls in no renderer.

  python3 scripts/check_layers.py [CORE_DIR]   (default: Core beside scripts/)
"""
import pathlib
import re
import sys

STAGES = [
    "support", "medium", "rays", "beams", "optics", "sensor", "scene", "imager", "modes", "render"
]
RANK = {stage: rank for rank, stage in enumerate(STAGES)}
INCLUDE = re.compile(r'^\s*#\s*include\s*"(?:schlieren/)?([a-z]+)/([^"]+)"')


def is_settings(name):
    return name.endswith("Settings.h")


def floor(stage, name):
    """The rank a file counts as when it is included."""
    return 0 if is_settings(name) else RANK[stage]


def stage_of(core, path):
    rel = path.relative_to(core).parts
    # include/schlieren/<stage>/X.h or src/<stage>/X.cpp
    return rel[2] if rel[0] == "include" else rel[1]


def check(core):
    problems = []
    files = sorted(p for p in core.rglob("*") if p.suffix in (".h", ".cpp") and p.is_file())
    for path in files:
        stage = stage_of(core, path)
        if stage not in RANK:
            problems.append(f"{path}: not in a known stage ({', '.join(STAGES)})")
            continue
        settings = is_settings(path.name)
        scene_header = stage == "scene" and path.suffix == ".h"
        own = floor(stage, path.name)
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target, name = m.group(1), m.group(2)
            where = f"{path}:{number}: {stage}/{path.name} includes {target}/{name}"
            if target not in RANK:
                problems.append(f"{where}: not a known stage")
            elif floor(target, name) > own:
                problems.append(f"{where}, a stage above it")
            elif settings and not (target == "support" or is_settings(name)):
                problems.append(f"{where}: a settings header includes only support and settings")
            elif scene_header and not (target in ("support", "scene") or is_settings(name)):
                problems.append(f"{where}: the scene's headers include only settings headers")
    return files, problems


def main():
    core = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else (
        pathlib.Path(__file__).resolve().parent.parent / "Core")
    files, problems = check(core.resolve())
    for p in problems:
        print(p, file=sys.stderr)
    if not files:
        print(f"check_layers: no sources under {core}", file=sys.stderr)
        return 1
    print(f"check_layers: {len(files)} files, {len(problems)} upward includes")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
