"""Checks that the C++ sources are layered: a module under cpp/src/ includes its own private
headers, the public headers (cpp/include/directik/) and the private headers of the modules
below it, never those of a module at its level or above; public headers include no private
one; the bindings (cpp/bindings/) sit above every module.

    python3 scripts/check_layers.py              # exit 1 and one line per violation
    python3 scripts/check_layers.py --self-test  # the negative control: a planted upward include is reported

LAYERS lists the modules from the bottom: robot (the model, kinematics and shared checks);
loaders, dynamics and search, which use robot; batch, which runs the search over many targets.
"""

from __future__ import annotations

import argparse
import pathlib
import re
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
LAYERS = [["robot"], ["loaders", "dynamics", "search", "collision"], ["batch"]]
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)


def level(module: str) -> int:
    for k, layer in enumerate(LAYERS):
        if module in layer:
            return k
    raise KeyError(module)


def violations(root: pathlib.Path) -> list[str]:
    src, public = root / "cpp" / "src", root / "cpp" / "include" / "directik"
    found = []
    for path in sorted(src.glob("*/*")):
        if path.suffix not in (".cpp", ".hpp"):
            continue
        module = path.parent.name
        if not any(module in layer for layer in LAYERS):
            found.append(f"{path.relative_to(root)}: module '{module}' is in no layer of scripts/check_layers.py")
            continue
        for inc in INCLUDE.findall(path.read_text()):
            if inc.startswith("directik/"):
                continue
            other = inc.split("/")[0]
            if "/" not in inc or not (src / inc).exists():
                found.append(f"{path.relative_to(root)}: includes \"{inc}\", expected a public header "
                             "(directik/...) or a private one as <module>/<file>")
            elif other != module and level(other) >= level(module):
                found.append(f"{path.relative_to(root)}: includes \"{inc}\" of module '{other}', expected only "
                             f"modules below '{module}' ({', '.join(m for layer in LAYERS[:level(module)] for m in layer) or 'none'})")
    for path in sorted(public.glob("*.hpp")):
        for inc in INCLUDE.findall(path.read_text()):
            if not inc.startswith("directik/"):
                found.append(f"{path.relative_to(root)}: a public header includes \"{inc}\", expected only public ones")
    return found


def self_test() -> int:
    """Plants an upward include (robot -> search) and a private include in a public header into a
    copy of the layout: both must be reported, and the unplanted copy must pass."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for rel in ("cpp/src/robot", "cpp/src/search", "cpp/include/directik"):
            (root / rel).mkdir(parents=True)
        (root / "cpp/src/search/run.hpp").write_text('#include "robot/kernels.hpp"\n')
        (root / "cpp/src/robot/kernels.hpp").write_text('#include "directik/robot.hpp"\n')
        (root / "cpp/include/directik/robot.hpp").write_text("#pragma once\n")
        clean = violations(root)
        (root / "cpp/src/robot/kernels.hpp").write_text('#include "search/run.hpp"\n')
        (root / "cpp/include/directik/robot.hpp").write_text('#include "robot/kernels.hpp"\n')
        planted = violations(root)
    if clean or len(planted) != 2:
        print(f"check_layers self-test FAILED: clean layout gave {clean}, planted violations gave {planted}")
        return 1
    print("check_layers self-test passed: a clean layout passes, an upward and a public-to-private include are reported")
    return 0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--self-test", action="store_true")
    if p.parse_args().self_test:
        return self_test()
    found = violations(ROOT)
    for line in found:
        print(line)
    print(f"layers: {' < '.join('/'.join(layer) for layer in LAYERS)}; {len(found)} violations")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
