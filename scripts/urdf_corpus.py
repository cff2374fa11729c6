"""directik's URDF loader on a corpus of real robots, against Pinocchio.

The corpus is the URDFs of the PyPI package example-robot-data (arms, humanoids, quadrupeds,
hands, mobile manipulators; installed under <site-packages>/cmeel.prefix/share/
example-robot-data/robots/). For every URDF, every serial chain from a root link (a link no
joint has as child) to a leaf link (a link no joint has as parent) with 1-12 movable
(non-fixed) joints is loaded with directik.Robot.from_urdf, and its forward kinematics is
compared with Pinocchio's (pinocchio.buildModelFromUrdf of the whole file, kinematics only, no
geometry) at 20 random configurations within the joint limits (unlimited and continuous joints
in [-pi, pi], or one turn from a one-sided limit; Pinocchio's continuous joints take (cos q, sin q)). A chain with `<mimic>` joints
(coupled joints) is compared with Pinocchio's mimic model of the file
(buildModelFromUrdf(path, mimic=True)), whose coordinates are the master joints, as directik's
are. Chains directik refuses are counted by reason; each refusal must be one a user can act on
(see REFUSAL_REASONS).

    python3 scripts/urdf_corpus.py                          # summary on stdout
    python3 scripts/urdf_corpus.py --write docs/urdf_corpus.md

tests/python/test_urdf_corpus.py runs the same survey (survey()) and checks its figures.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import math
import pathlib
import re
import sys
import time
import warnings
import xml.etree.ElementTree as ET
from typing import Optional

import numpy as np

CONFIGURATIONS = 20
MAX_MOVABLE = 12
SEED = 20261215

#: Why directik may refuse a corpus chain: (label, pattern of the loader's message). A refusal
#: whose message matches none of these is a loader error, and the corpus test fails on it.
REFUSAL_REASONS = (
    ("`<mimic>` joint whose master joint is not in the file", r"<mimic>: expected a master joint named"),
    ("floating or planar joint in the chain", r"expected joint type revolute, continuous, prismatic or fixed, "
                                              r"got '(floating|planar)'"),
)

WARNING_KINDS = (
    ("joint with lower == upper (kept, held by its limits)", r"lower == upper"),
    ("coupled coordinate held at one value (its joints' limits overlap in a point)", r"the single value"),
    ("link inertia unusable for dynamics (kinematics unaffected)", r"unusable for dynamics"),
)


def corpus_dir() -> Optional[pathlib.Path]:
    """The robots/ folder of the installed example-robot-data, or None when it is absent."""
    from importlib import metadata

    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        s = str(f).replace("\\", "/")
        marker = "share/example-robot-data/robots/"
        if s.endswith(".urdf") and marker in s:
            return pathlib.Path(dist.locate_file(s[: s.index(marker) + len(marker)]))
    return None


def urdf_files(root: pathlib.Path) -> list[pathlib.Path]:
    return sorted(root.rglob("*.urdf"))


@dataclasses.dataclass
class Chain:
    base: str
    tip: str
    joints: list  # URDF joint names, base to tip
    movable: int


def chains(path: pathlib.Path) -> list[Chain]:
    """Every root -> leaf chain of the URDF with 1..MAX_MOVABLE movable joints."""
    root = ET.parse(path).getroot()
    links = [l.get("name") for l in root.findall("link")]
    out_joints = collections.defaultdict(list)  # parent link -> [(joint, child, type)]
    has_parent = set()
    for j in root.findall("joint"):
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        out_joints[parent].append((j.get("name"), child, j.get("type")))
        has_parent.add(child)
    found = []

    def walk(base, link, joints, movable):
        if not out_joints[link]:
            if 1 <= movable <= MAX_MOVABLE:
                found.append(Chain(base, link, list(joints), movable))
            return
        for name, child, kind in out_joints[link]:
            walk(base, child, joints + [name], movable + (kind != "fixed"))

    for base in links:
        if base not in has_parent:
            walk(base, base, [], 0)
    return found


def random_configurations(robot, count: int, rng: np.random.Generator) -> np.ndarray:
    lo_f, hi_f = np.isfinite(robot.lower), np.isfinite(robot.upper)
    # An unlimited side: one turn from the finite limit ([-pi, pi] with neither; a coupled
    # coordinate's mapped limits may be one-sided anywhere).
    lo = np.where(lo_f, robot.lower, np.where(hi_f, robot.upper - 2 * math.pi, -math.pi))
    hi = np.where(hi_f, robot.upper, np.where(lo_f, robot.lower + 2 * math.pi, math.pi))
    return rng.uniform(lo, np.maximum(hi, lo), size=(count, robot.dof))  # hi = -0.0 at lo = 0.0


def pinocchio_fk(pin, model, data, joint_names, tip_frame, Q) -> np.ndarray:
    """Pinocchio's pose of tip_frame for each row of Q (the chain's joints; others neutral)."""
    out = np.empty((len(Q), 4, 4))
    ids = [model.getJointId(name) for name in joint_names]
    for k, qc in enumerate(Q):
        q = pin.neutral(model)
        for jid, v in zip(ids, qc):
            i, nq = model.idx_qs[jid], model.nqs[jid]
            if nq == 1:
                q[i] = v
            else:  # continuous (revolute unbounded): (cos q, sin q)
                q[i], q[i + 1] = math.cos(v), math.sin(v)
        pin.framesForwardKinematics(model, data, q)
        out[k] = data.oMf[tip_frame].homogeneous
    return out


def file_mimics(path: pathlib.Path) -> dict:
    """joint name -> (master, multiplier, offset) for every <mimic> joint of the file (URDF defaults 1, 0)."""
    out = {}
    for j in ET.parse(path).getroot().findall("joint"):
        m = j.find("mimic")
        if m is not None:
            out[j.get("name")] = (m.get("joint"), float(m.get("multiplier", "1")), float(m.get("offset", "0")))
    return out


def link_values(robot, chain: Chain, mimics: dict, Q: np.ndarray):
    """The chain's moving joints and their values at each row of Q (the robot's coordinates, named
    after the independent joints and masters): a mimic joint at multiplier * q_master + offset."""
    names = [l.joint_name for l in robot.links]
    theta = np.empty((len(Q), len(names)))
    for k, name in enumerate(names):
        master, m, b = mimics.get(name, (name, 1.0, 0.0))
        theta[:, k] = m * Q[:, robot.joint_names.index(master)] + b
    return names, theta


@dataclasses.dataclass
class FileResult:
    name: str
    chains: int = 0
    compared: int = 0
    coupled: int = 0  # chains with <mimic> joints, compared with Pinocchio's mimic model
    coupled_plain: int = 0  # the same where Pinocchio's mimic model refuses the file (see survey_file)
    worst: float = 0.0
    refusals: collections.Counter = dataclasses.field(default_factory=collections.Counter)
    warnings: collections.Counter = dataclasses.field(default_factory=collections.Counter)
    errors: list = dataclasses.field(default_factory=list)  # (chain, message): unexpected refusals


def _label(message: str, table) -> Optional[str]:
    for label, pattern in table:
        if re.search(pattern, message):
            return label
    return None


def survey_file(path: pathlib.Path, root: pathlib.Path, rng: np.random.Generator) -> FileResult:
    import pinocchio as pin

    import directik

    result = FileResult(str(path.relative_to(root)))
    found = chains(path)
    result.chains = len(found)
    if not found:
        return result
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    mimics = file_mimics(path)
    mimic_model = mimic_data = None
    if mimics:
        try:
            mimic_model = pin.buildModelFromUrdf(str(path), mimic=True)
            mimic_data = mimic_model.createData()
        except ValueError:  # Pinocchio 4.1 refuses a file whose master comes after its mimic in its joint order
            pass
    for c in found:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", directik.ModelWarning)
            try:
                robot = directik.Robot.from_urdf(path, c.base, c.tip)
            except directik.InvalidArgumentError as exc:
                label = _label(str(exc), REFUSAL_REASONS)
                if label is None:
                    result.errors.append((f"{c.base} -> {c.tip}", str(exc)))
                else:
                    result.refusals[label] += 1
                continue
        for w in caught:
            label = _label(str(w.message), WARNING_KINDS)
            result.warnings[label or f"other: {w.message}"] += 1
        Q = random_configurations(robot, CONFIGURATIONS, rng)
        tip = model.getFrameId(c.tip, pin.FrameType.BODY)
        if not robot.coupled:
            T_pin = pinocchio_fk(pin, model, data, robot.joint_names, tip, Q)
        elif mimic_model is not None:
            result.coupled += 1
            T_pin = pinocchio_fk(pin, mimic_model, mimic_data, robot.joint_names,
                                 mimic_model.getFrameId(c.tip, pin.FrameType.BODY), Q)
        else:  # the plain model, each chain joint at the value its <mimic> (read here) gives it
            result.coupled_plain += 1
            names, Theta = link_values(robot, c, mimics, Q)
            T_pin = pinocchio_fk(pin, model, data, names, tip, Theta)
        result.worst = max(result.worst, float(np.max(np.abs(robot.fk(Q) - T_pin))))
        result.compared += 1
    return result


def survey(root: pathlib.Path) -> list[FileResult]:
    rng = np.random.default_rng(SEED)
    return [survey_file(p, root, rng) for p in urdf_files(root)]


def report(results: list[FileResult], elapsed_s: float, version: str) -> str:
    refusals = sum((r.refusals for r in results), collections.Counter())
    warned = sum((r.warnings for r in results), collections.Counter())
    worst = max((r.worst for r in results), default=0.0)
    lines = [
        "# URDF corpus: directik's loader against Pinocchio",
        "",
        "Generated by `python3 scripts/urdf_corpus.py --write docs/urdf_corpus.md` (the CI test",
        "`tests/python/test_urdf_corpus.py` runs the same survey and checks it). Corpus: the URDFs of",
        f"`example-robot-data` {version}. Every chain from a root link to a leaf link with 1–{MAX_MOVABLE}",
        "movable joints is loaded with `Robot.from_urdf`; its FK is compared with Pinocchio's",
        "(`buildModelFromUrdf`, kinematics only; `mimic=True` for a chain with `<mimic>` joints)",
        f"at {CONFIGURATIONS} random configurations within the limits",
        "(unlimited and continuous joints in [−π, π]); the figure is the largest entry of |T_directik − T_pinocchio|.",
        "",
        "| | |",
        "|---|---|",
        f"| URDF files | {len(results)} |",
        f"| chains (root → leaf, 1–{MAX_MOVABLE} movable joints) | {sum(r.chains for r in results)} |",
        f"| chains loaded and compared | {sum(r.compared for r in results)} |",
        f"| of which with `<mimic>` joints, against Pinocchio's mimic model | {sum(r.coupled for r in results)} |",
        f"| of which with `<mimic>` joints, against Pinocchio's plain model at the mimic values (its mimic model "
        f"refuses the file) | {sum(r.coupled_plain for r in results)} |",
        f"| worst FK difference | {worst:.2e} |",
        f"| loader errors (refusals for no documented reason) | {sum(len(r.errors) for r in results)} |",
        f"| survey time | {elapsed_s:.1f} s |",
        "",
        "Refusals by reason (chains):",
        "",
        "| reason | chains |",
        "|---|---|",
    ]
    lines += [f"| {label} | {refusals.get(label, 0)} |" for label, _ in REFUSAL_REASONS]
    lines += ["", "Warnings (`directik.ModelWarning`) on chains that loaded:", "", "| warning | chains |", "|---|---|"]
    lines += [f"| {label} | {count} |" for label, count in sorted(warned.items())] or ["| none | 0 |"]
    lines += ["", "Per file:", "", "| file | chains | compared | refused | worst FK difference |", "|---|---|---|---|---|"]
    for r in results:
        refused = sum(r.refusals.values()) + len(r.errors)
        lines.append(f"| {r.name} | {r.chains} | {r.compared} | {refused} | "
                     f"{(f'{r.worst:.1e}' if r.compared else '–')} |")
    lines += [
        "",
        "Notes: a chain with `<mimic>` joints loads as a coupled robot: each mimic joint moves by",
        "multiplier · q_master + offset, and its master joint is the robot's coordinate (named after it),",
        "whether the master is on the chain (PR2's finger tip follows its finger) or not (the Panda's second",
        "finger follows the first); its FK is compared with Pinocchio's mimic model",
        "(`buildModelFromUrdf(path, mimic=True)`) at the masters' values. Pinocchio 4.1 builds no mimic model",
        "of a file in which a master comes after its mimic joint in its joint order; those chains are compared",
        "with its plain model, each chain joint set to the value its `<mimic>` (read by the survey) gives it.",
        "A joint with lower == upper stays a joint of the robot",
        "(one q entry per URDF joint, as ROS joint states have it), held still by its limits. Link",
        "inertias that are unusable for dynamics (negative on the scale of the body, not round-off:",
        "see `detail::inertia_problem` in `cpp/include/directik/robot.hpp`) do not block loading;",
        "that robot's dynamics raise `MissingDataError` naming the link.",
    ]
    errors = [(r.name, chain, msg) for r in results for chain, msg in r.errors]
    if errors:
        lines += ["", "Loader errors:", ""] + [f"- {f}: {chain}: {msg}" for f, chain, msg in errors]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", metavar="FILE", help="write the Markdown report to FILE (default: print it)")
    args = p.parse_args(argv)
    root = corpus_dir()
    if root is None:
        print("example-robot-data is not installed: pip install example-robot-data", file=sys.stderr)
        return 2
    from importlib import metadata

    start = time.perf_counter()
    results = survey(root)
    text = report(results, time.perf_counter() - start, metadata.version("example-robot-data"))
    if args.write:
        pathlib.Path(args.write).write_text(text, encoding="utf-8")
        print(f"wrote {args.write}")
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
