"""Mutation fuzzer for directik's input surfaces: URDF files, directik model files (JSON),
pickles (tampered states) and state-less objects (``Cls.__new__(Cls)``). Every case runs in a
child process, so a crash or a hang is recorded instead of ending the run.

    python3 scripts/fuzz.py [--cases 300] [--kinds urdf,model,pickle,new] [--seed 1]
                            [--timeout 20] [--out build/fuzz]
    python3 scripts/fuzz.py --replay build/fuzz/crash-urdf-17.bin   # rerun one saved case
    python3 scripts/fuzz.py --self-test                              # the harness's negative control

Each case ends in one of these outcomes:
- ``ok``: loaded (or unpickled) and the object then survived being used: repr, FK, a bounded
  solve, a pickle round trip, deepcopy (``exercise`` below);
- ``refused``: a documented directik exception (``InvalidArgumentError``, ``MissingDataError``,
  ``SingularJacobianError``) or ``TypeError`` (a wrong type given to a bound function);
- ``foreign``: any other exception, or a warning other than ``directik.ModelWarning`` (numpy's
  ComplexWarning, say, means data was silently truncated);
- ``crash``: the child died (a signal, or an exit without an answer);
- ``hang``: no answer within ``--timeout`` seconds.
The last three are findings: each is saved under ``--out`` (``<outcome>-<kind>-<n>.bin``, the
case as a pickle) and the exit status is 1 if there is any. Cases are generated from
``--seed`` alone, so a run is reproducible.
"""

from __future__ import annotations

import argparse
import copy
import copyreg
import json
import os
import pickle
import random
import select
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
FINDINGS = ("foreign", "crash", "hang")

# ----------------------------------------------------------------------------------------------
# Mutators (parent side: plain Python, no directik needed to generate a case)

NUMBER_TOKENS = ["0", "-0", "1", "-1", "nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e999", "1e-320",
                 "", " ", "abc", "1 2", "1 2 3 4", "0x10", "1e16", "-2000", "2000", "3.14159265358979",
                 "0 0 0", "0 0 1e308", "nan nan nan", "1,2,3", "\u00e9", "9" * 400]
NAME_TOKENS = ["", "a", "link1", "base_link", "tool0", "world", "x" * 5000, "\u00e9l\u00e9ment", "a b", "<", "&amp;"]
JOINT_TYPES = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "bogus", ""]


def _mutate_bytes(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        op = rng.randrange(5)
        i = rng.randrange(len(b) + 1)
        if op == 0 and b:
            b[min(i, len(b) - 1)] = rng.randrange(256)
        elif op == 1:
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 4)))
        elif op == 2 and b:
            del b[i:i + rng.randint(1, 64)]
        elif op == 3 and b:
            j = rng.randrange(len(b))
            b[i:i] = b[j:j + rng.randint(1, 256)]
        else:
            b[i:i] = rng.choice([b"\xff\xfe", b"\xc3", b"\x00", b"<", b"\"", b"]", b"}", b"1e999"])
    return bytes(b)


def _mutate_urdf(text: str, chain: tuple[str, str], rng: random.Random) -> tuple[bytes, str, str]:
    root = ET.fromstring(text)
    links = [e.get("name", "") for e in root.iter("link")]
    for _ in range(rng.randint(1, 3)):
        elements = list(root.iter())
        e = rng.choice(elements)
        op = rng.randrange(7)
        if op <= 2 and e.attrib:
            key = rng.choice(sorted(e.attrib))
            pool = NAME_TOKENS + links if key in ("name", "link") else NUMBER_TOKENS
            if key == "type":
                pool = JOINT_TYPES
            e.set(key, rng.choice(pool))
        elif op == 3 and e is not root:
            parent = next(p for p in root.iter() if e in list(p))
            parent.remove(e)
        elif op == 4 and e is not root:
            parent = next(p for p in root.iter() if e in list(p))
            parent.append(copy.deepcopy(e))
        elif op == 5:
            joints = list(root.iter("joint"))
            if joints:
                j = rng.choice(joints)
                m = ET.SubElement(j, "mimic")
                m.set("joint", rng.choice([x.get("name", "") for x in joints] + ["nowhere"]))
                m.set("multiplier", rng.choice(NUMBER_TOKENS))
        else:
            child = ET.SubElement(e, rng.choice(["origin", "axis", "limit", "inertial", "mass", "inertia",
                                                 "parent", "child", "joint", "link"]))
            for key in rng.sample(["xyz", "rpy", "lower", "upper", "value", "link", "name", "type"], 2):
                child.set(key, rng.choice(NUMBER_TOKENS + NAME_TOKENS))
    data = ET.tostring(root, encoding="utf-8")
    if rng.random() < 0.25:
        data = _mutate_bytes(data, rng)
    if rng.random() < 0.8:  # mostly the file's own chain, so that the mutation reaches the loader's depth
        base, tip = chain
    else:
        names = links + NAME_TOKENS[:3]
        base, tip = rng.choice(names), rng.choice(names)
    return data, base, tip


def _interesting_json(rng: random.Random, depth: int = 0):
    choices = [None, True, 0, -1, 1e308, -1e308, 2**64, "", "abc", "R", "P", [], {}, [0.0] * rng.randint(0, 9),
               [[0.0] * 4] * 4, {"a": 1}]
    if depth < 3 and rng.random() < 0.2:
        return [_interesting_json(rng, depth + 1) for _ in range(rng.randint(0, 3))]
    return rng.choice(choices)


def _json_paths(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _json_paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _json_paths(v, path + (i,))


def _mutate_model(text: str, rng: random.Random) -> bytes:
    doc = json.loads(text)
    for _ in range(rng.randint(1, 3)):
        paths = list(_json_paths(doc))[1:]
        path = rng.choice(paths)
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        op = rng.randrange(4)
        if op == 0:
            del parent[path[-1]]
        elif op == 1 and isinstance(parent, list):
            parent.insert(path[-1], copy.deepcopy(parent[path[-1]]))
        else:
            parent[path[-1]] = _interesting_json(rng)
    data = json.dumps(doc).encode()
    r = rng.random()
    if r < 0.1:  # deep nesting in place of one value: the parser and the checks must stay linear
        depth = rng.choice([30, 1000, 100_000])
        key = rng.choice(["gravity", "dh", "base_transform", "name", "joint_limits"])
        nested = ("[" * depth + "0" + "]" * depth).encode()
        data = data.replace(f'"{key}": '.encode(), f'"{key}": '.encode() + nested + b', "x": ', 1)
    elif r < 0.35:
        data = _mutate_bytes(data, rng)
    return data


class _Tampered:
    """Pickles as ``cls.__new__(cls)`` followed by ``__setstate__(state)``."""

    def __init__(self, cls, state):
        self.cls, self.state = cls, state

    def __reduce__(self):
        # Pickled with protocol 1, where copyreg.__newobj__ is an ordinary global call (protocol 2
        # would insist that args[0] is this object's own class).
        return (copyreg.__newobj__, (self.cls,), self.state)


def _interesting_state(rng: random.Random, np):
    return rng.choice([None, 0, -1, 2**63, 2**64, float("nan"), float("inf"), 1e308, "", "abc", b"\xff",
                       [], (), {}, np.array([]), np.zeros(2), np.zeros(6), np.zeros((4, 4)), np.full(6, np.nan),
                       np.array([1 + 2j]), np.zeros(3, dtype=complex), np.array(["a"]), True, (None,) * 3,
                       np.zeros((0, 6))])


def _state_nodes(node, path=()):
    yield path
    if isinstance(node, (tuple, list)):
        for i, v in enumerate(node):
            yield from _state_nodes(v, path + (i,))
    elif isinstance(node, dict):
        for k, v in node.items():
            yield from _state_nodes(v, path + (k,))


def _replace(node, path, value):
    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(node, tuple):
        items = list(node)
        items[head] = _replace(items[head], rest, value)
        return tuple(items)
    node = copy.copy(node)
    node[head] = _replace(node[head], rest, value)
    return node


def _remove(node, path):
    parent_path, last = path[:-1], path[-1]
    parent = node
    for k in parent_path:
        parent = parent[k]
    if isinstance(parent, (tuple, list)):
        shorter = type(parent)(v for i, v in enumerate(parent) if i != last)
    else:
        shorter = {k: v for k, v in parent.items() if k != last}
    return _replace(node, parent_path, shorter)


def _mutate_state(state, rng: random.Random, np):
    for _ in range(rng.randint(1, 3)):
        paths = list(_state_nodes(state))
        path = rng.choice(paths)
        if path and rng.random() < 0.3:
            state = _remove(state, path)
        else:
            target = state
            for k in path:
                target = target[k]
            value = _interesting_state(rng, np)
            if isinstance(target, np.ndarray) and target.size and rng.random() < 0.5:
                variants = [lambda: target.ravel()[: rng.randrange(target.size)], lambda: target.astype(np.float32),
                            lambda: target.astype(complex), lambda: np.repeat(target, 2), lambda: target.T.copy(),
                            lambda: target * 1e308]
                try:
                    value = rng.choice(variants)()
                except (TypeError, ValueError):  # a variant this dtype has no meaning for (strings)
                    pass
            state = _replace(state, path, value)
    return state


def _pickle_seeds():
    import numpy as np

    import directik

    puma = directik.robots.load("puma560")
    panda = directik.Robot.from_urdf(str(DATA / "urdf" / "panda.urdf"), "panda_link0", "panda_link8")
    T = puma.fk(np.full(6, 0.3))
    result = directik.solve(puma, T, max_evaluations=5000)
    fingers = directik.Robot.from_urdf(str(DATA / "urdf" / "panda.urdf"), "panda_link0", "panda_rightfinger")  # coupled
    seeds = [puma, panda, fingers, directik.SolverOptions(), result, puma.links[0], directik.Task.pose(T),
             directik.Task.position(T[:3, 3]), directik.Task.pointing(T[:3, 3], T[:3, 2]),
             directik.Task.pose(T, np.array([0, 0, 0, 0, 0, 0.5]))]
    if panda.inertias:
        seeds.append(panda.inertias[0])
    return seeds, np


def generate(kind: str, n: int, seed: int) -> list[dict]:
    """The cases of one kind: ``n`` dicts, each from ``seed`` and its index alone."""
    import warnings

    with warnings.catch_warnings():  # making garbage (complex -> float casts, overflows) is the point here
        warnings.simplefilter("ignore")
        return _generate(kind, n, seed)


def _generate(kind: str, n: int, seed: int) -> list[dict]:
    cases = []
    if kind == "urdf":
        sources = [(DATA / "urdf" / "panda.urdf", ("panda_link0", "panda_link8")),
                   (DATA / "urdf" / "ur5_robot.urdf", ("base_link", "tool0"))]
        texts = [(p.read_text(), chain) for p, chain in sources]
        for i in range(n):
            rng = random.Random(f"{seed}-urdf-{i}")
            data, base, tip = _mutate_urdf(*rng.choice(texts), rng)
            cases.append({"kind": kind, "data": data, "base": base, "tip": tip})
    elif kind == "model":
        sources = sorted((ROOT / "python" / "directik" / "robots").glob("*.json"))
        texts = [p.read_text() for p in sources]
        for i in range(n):
            rng = random.Random(f"{seed}-model-{i}")
            cases.append({"kind": kind, "data": _mutate_model(rng.choice(texts), rng)})
    elif kind == "pickle":
        seeds, np = _pickle_seeds()
        for i in range(n):
            rng = random.Random(f"{seed}-pickle-{i}")
            obj = rng.choice(seeds)
            reducer = obj.__reduce_ex__(2)
            state = reducer[2] if len(reducer) > 2 else None
            if rng.random() < 0.05:
                state = None
            else:
                state = _mutate_state(state, rng, np)
            try:
                data = pickle.dumps(_Tampered(type(obj), state), protocol=1)
            except Exception:  # an unpicklable mutation: generate a plain one instead
                data = pickle.dumps(_Tampered(type(obj), None), protocol=1)
            cases.append({"kind": kind, "data": data})
    elif kind == "new":
        names = ["Robot", "Link", "Inertia", "DHRow", "Task", "SolverOptions", "SolveResult", "Solver", "ModelFile"]
        for i in range(n):
            cases.append({"kind": kind, "data": names[i % len(names)].encode()})
    else:
        raise SystemExit(f"unknown kind {kind!r}: expected urdf, model, pickle or new")
    return cases


# ----------------------------------------------------------------------------------------------
# Child side: run one case, answer with its outcome


def _exercise_robot(directik, np, robot) -> None:
    repr(robot), robot.name, robot.joint_names, robot.dof
    lo = np.where(np.isfinite(robot.lower), robot.lower, -1.0)
    hi = np.where(np.isfinite(robot.upper), robot.upper, 1.0)
    q = np.clip(np.zeros(robot.dof), lo, hi)
    T = robot.fk(q)
    robot.jacobian(q)
    result = directik.solve(robot, T, max_evaluations=3000, max_time=10.0)
    assert result.q.shape == (robot.dof,), result.q.shape
    pickle.loads(pickle.dumps(robot)).fk(q)
    copy.deepcopy(robot)
    if robot.has_inertias:
        robot.mass_matrix(q)


def _exercise(directik, np, obj) -> None:
    repr(obj)
    if isinstance(obj, directik.Robot) or type(obj).__name__ == "Robot":
        _exercise_robot(directik, np, obj)
    elif isinstance(obj, directik.Task):
        puma = directik.robots.load("puma560")
        directik.solve(puma, obj, max_evaluations=3000, max_time=10.0)
    elif isinstance(obj, directik.SolverOptions):
        puma = directik.robots.load("puma560")
        directik.Solver(puma, obj)
    elif isinstance(obj, directik.SolveResult):
        for name in dir(obj):
            if not name.startswith("_"):
                getattr(obj, name)
    elif isinstance(obj, directik.Link):
        directik._core.Robot([obj]).fk(np.zeros(1))
    pickle.loads(pickle.dumps(obj))
    copy.deepcopy(obj)


def _run_case(case: dict, tmp: Path) -> tuple[str, str]:
    import warnings

    import numpy as np

    import directik

    refused = (directik.InvalidArgumentError, directik.MissingDataError, directik.SingularJacobianError, TypeError)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", directik.ModelWarning)
        try:
            kind = case["kind"]
            if kind == "self-test":  # the negative control's cases
                action = case["data"].decode()
                if action == "crash":
                    import ctypes

                    ctypes.string_at(0)
                elif action == "hang":
                    import time

                    time.sleep(3600)
                elif action == "foreign":
                    raise KeyError("a foreign exception")
                elif action == "refused":
                    raise directik.InvalidArgumentError("documented")
                return "ok", ""
            if kind == "urdf":
                path = tmp / "case.urdf"
                path.write_bytes(case["data"])
                obj = directik.Robot.from_urdf(str(path), case["base"], case["tip"])
            elif kind == "model":
                path = tmp / "case.json"
                path.write_bytes(case["data"])
                obj = directik.Robot.from_file(str(path))
            elif kind == "pickle":
                obj = pickle.loads(case["data"])
            else:  # "new": a state-less object made by __new__ and then used
                cls = getattr(directik._core, case["data"].decode())
                obj = cls.__new__(cls)
                for name in dir(obj):
                    if not name.startswith("_"):
                        getattr(obj, name)
                if isinstance(obj, directik._core.Link):
                    directik._core.Robot([obj])
                elif isinstance(obj, directik._core.Robot):
                    directik.Solver(obj)
            _exercise(directik, np, obj)
            return "ok", ""
        except refused as e:
            return "refused", f"{type(e).__name__}: {str(e)[:200]}"
        except BaseException as e:  # noqa: BLE001 -- classifying every outcome is the point
            return "foreign", f"{type(e).__module__}.{type(e).__name__}: {str(e)[:300]}"


def child_main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    with tempfile.TemporaryDirectory() as tmp:
        while True:
            header = stdin.read(8)
            if len(header) < 8:
                return
            case = pickle.loads(stdin.read(struct.unpack("<Q", header)[0]))
            outcome, detail = _run_case(case, Path(tmp))
            stdout.write(json.dumps({"outcome": outcome, "detail": detail}).encode() + b"\n")
            stdout.flush()


# ----------------------------------------------------------------------------------------------
# Parent side: feed cases to a child, restart it after a crash or a hang


class Runner:
    def __init__(self, timeout: float):
        self.timeout = timeout
        self.proc = None

    def _start(self):
        self.proc = subprocess.Popen([sys.executable, __file__, "--child"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)

    def stop(self):
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None

    def run(self, case: dict) -> tuple[str, str]:
        if self.proc is None or self.proc.poll() is not None:
            self._start()
        blob = pickle.dumps(case)
        try:
            self.proc.stdin.write(struct.pack("<Q", len(blob)) + blob)
            self.proc.stdin.flush()
        except BrokenPipeError:
            pass
        ready, _, _ = select.select([self.proc.stdout], [], [], self.timeout)
        if not ready:
            self.stop()
            return "hang", f"no answer within {self.timeout:g} s"
        line = self.proc.stdout.readline()
        if not line:
            rc = self.proc.wait()
            self.proc = None
            return "crash", f"child exited with {rc}" + (f" (signal {-rc})" if rc < 0 else "")
        answer = json.loads(line)
        return answer["outcome"], answer["detail"]


def run_cases(cases: list[dict], timeout: float, out: Path | None, verbose: bool = False) -> dict:
    counts: dict = {}
    findings = []
    runner = Runner(timeout)
    try:
        for i, case in enumerate(cases):
            outcome, detail = runner.run(case)
            counts.setdefault(case["kind"], {}).setdefault(outcome, 0)
            counts[case["kind"]][outcome] += 1
            if outcome in FINDINGS:
                findings.append((outcome, case["kind"], i, detail))
                if out is not None:
                    out.mkdir(parents=True, exist_ok=True)
                    (out / f"{outcome}-{case['kind']}-{i}.bin").write_bytes(pickle.dumps(case))
                if verbose:
                    print(f"{outcome} {case['kind']} #{i}: {detail}", flush=True)
    finally:
        runner.stop()
    return {"counts": counts, "findings": findings}


def self_test(timeout: float) -> int:
    """The negative control: a crash, a hang and a foreign exception must each be reported as such,
    and a documented refusal must not be."""
    actions = ["crash", "hang", "foreign", "refused", "ok"]
    result = run_cases([{"kind": "self-test", "data": a.encode()} for a in actions], timeout, None)
    got = [f[0] for f in result["findings"]]
    expected = ["crash", "hang", "foreign"]
    counts = result["counts"]["self-test"]
    if got != expected or counts.get("refused") != 1 or counts.get("ok") != 1:
        print(f"fuzz self-test FAILED: findings {got}, counts {counts}; expected {expected} + 1 refused + 1 ok")
        return 1
    print(f"fuzz self-test passed: {counts}")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=300, help="cases per kind")
    p.add_argument("--kinds", default="urdf,model,pickle,new")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--timeout", type=float, default=20.0, help="seconds before a case counts as a hang")
    p.add_argument("--out", type=Path, default=ROOT / "build" / "fuzz")
    p.add_argument("--replay", type=Path)
    p.add_argument("--self-test", action="store_true")
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.child:
        child_main()
        return 0
    if args.self_test:
        return self_test(min(args.timeout, 5.0))
    if args.replay:
        case = pickle.loads(args.replay.read_bytes())
        runner = Runner(args.timeout)
        try:
            outcome, detail = runner.run(case)
        finally:
            runner.stop()
        print(f"{outcome}: {detail}")
        return 1 if outcome in FINDINGS else 0
    cases = [c for kind in args.kinds.split(",") for c in generate(kind, args.cases, args.seed)]
    result = run_cases(cases, args.timeout, args.out, verbose=True)
    print("| kind | " + " | ".join(("ok", "refused") + FINDINGS) + " |\n|---" * 1 + "|---" * 5 + "|")
    for kind, c in result["counts"].items():
        print(f"| {kind} | " + " | ".join(str(c.get(o, 0)) for o in ("ok", "refused") + FINDINGS) + " |")
    n = len(result["findings"])
    print(f"{len(cases)} cases, {n} findings" + (f" (saved under {args.out})" if n else ""))
    return 1 if n else 0


if __name__ == "__main__":
    sys.exit(main())
