#!/usr/bin/env python3
"""Run the code blocks of a Markdown file (default: README.md) as written.

    python3 scripts/readme_blocks.py [FILE.md ...]
    python3 scripts/readme_blocks.py --cpp PREFIX [--build DIR] [--jobs N] [FILE.md ...]
    python3 scripts/readme_blocks.py --cpp PREFIX --self-test [--build DIR]

Python (the default): every ```python block of one file runs in order, in one namespace, from
the repository root (so a block may use names an earlier block defined, and paths such as
tests/data/urdf/ur5_robot.urdf), like a reader following the guide.

C++ (--cpp PREFIX): every ```cpp block is compiled and linked against the directik package
installed under PREFIX exactly as a user's project would be (a generated CMake project:
find_package(directik CONFIG REQUIRED), target_link_libraries(... directik::directik),
CMAKE_PREFIX_PATH=PREFIX; one executable per block, -Wall -Wextra -Werror apart from unused
variables), then run from the repository root and must exit with status 0. The rule:

  * a block that defines `int main(` is a whole program and is built as written;
  * any other block is a fragment of main: its leading lines (#include and other preprocessor
    lines, comments, blank lines) stay at file scope and the rest becomes the body of
    `int main() { ... return 0; }`. `#line` directives keep the compiler's messages on the
    Markdown file's own line numbers.

Blocks are independent programs (nothing carries over from one C++ block to the next).
--self-test is the negative control: it runs this script on a generated file holding good
blocks, a block that does not compile, one that exits 3 and one that throws, and checks that
exactly the bad ones are reported, each with its line.

A block that is deliberately not runnable (it needs hardware, a network, or shows a shape
rather than code) is skipped, in either language, when the line right before its opening
fence is the marker

    <!-- readme-blocks: skip (the reason) -->

Exit status 0 when every block ran; 1 otherwise, naming each failing block by its number and
the line of its first code line in the file (python: at the first failure, with the traceback;
C++: every failing block, with the compiler's or the program's output).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import traceback

ROOT = pathlib.Path(__file__).resolve().parent.parent
SKIP = re.compile(r"^\s*<!--\s*readme-blocks:\s*skip\b.*-->\s*$")
FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*(\S*)")
PYTHON = ("python", "py")
CPP = ("cpp", "c++", "cxx")
HAS_MAIN = re.compile(r"\bint\s+main\s*\(")
RUN_TIMEOUT_S = 60


def code_blocks(text: str, languages: tuple[str, ...]) -> list[tuple[int, str, bool]]:
    """(first code line number, code, skipped) of every block in one of `languages`, in order."""
    blocks = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = m.groups()
        start = i + 1
        j = start
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        if lang.lower() in languages:
            skipped = i > 0 and bool(SKIP.match(lines[i - 1]))
            code = "\n".join(l[len(indent):] if l.startswith(indent) else l for l in lines[start:j])
            blocks.append((start + 1, code, skipped))
        i = j + 1
    return blocks


def python_blocks(text: str) -> list[tuple[int, str, bool]]:
    """(first line number, code, skipped) of every ```python block, in order."""
    return code_blocks(text, PYTHON)


def cpp_blocks(text: str) -> list[tuple[int, str, bool]]:
    """(first line number, code, skipped) of every ```cpp block, in order."""
    return code_blocks(text, CPP)


def run_file(path: pathlib.Path) -> bool:
    blocks = python_blocks(path.read_text(encoding="utf-8"))
    namespace: dict = {"__name__": "__readme__"}
    ran = skipped = 0
    for k, (line, code, skip) in enumerate(blocks, 1):
        if skip:
            skipped += 1
            print(f"{path.name}: block {k} (line {line}) skipped by marker")
            continue
        try:
            exec(compile(code, f"{path.name}:block{k}(line {line})", "exec"), namespace)
        except Exception:
            print(f"{path.name}: block {k} (line {line}) failed:", file=sys.stderr)
            print(code, file=sys.stderr)
            traceback.print_exc()
            return False
        ran += 1
    print(f"{path.name}: {ran} python blocks ran, {skipped} skipped by marker")
    if ran == 0 and not skipped:
        print(f"{path.name}: no python blocks found: that is a failure here", file=sys.stderr)
        return False
    return True


# --- C++ ---------------------------------------------------------------------------------


def _line_directive(line: int, source_name: str) -> str:
    escaped = source_name.replace("\\", "\\\\").replace('"', '\\"')
    return f'#line {line} "{escaped}"'


def cpp_program(code: str, line: int, source_name: str) -> str:
    """The translation unit built for a ```cpp block whose first line is `line` of `source_name`
    (see the module docstring for the rule)."""
    lines = code.split("\n")
    if HAS_MAIN.search(code):
        return "\n".join([_line_directive(line, source_name), *lines, ""])
    head = 0
    in_comment = False
    while head < len(lines):
        s = lines[head].strip()
        if in_comment:
            in_comment = "*/" not in s
        elif s.startswith("/*"):
            in_comment = "*/" not in s
        elif not (s == "" or s.startswith("#") or s.startswith("//")):
            break
        head += 1
    return "\n".join([
        _line_directive(line, source_name), *lines[:head],
        "int main() {",
        _line_directive(line + head, source_name), *lines[head:],
        _line_directive(line + len(lines), source_name),  # the closing fence
        "return 0; }", ""])


CMAKE_PROJECT = """\
# Generated by scripts/readme_blocks.py --cpp: the C++ blocks of {source}, one executable each,
# built against the installed directik package like any user project.
cmake_minimum_required(VERSION 3.18)
project(readme_cpp_blocks LANGUAGES CXX)
find_package(directik CONFIG REQUIRED)
foreach(block IN ITEMS {targets})
  add_executable(${{block}} ${{block}}.cpp)
  target_link_libraries(${{block}} PRIVATE directik::directik)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # A fragment's last result is often left unused; every other warning fails the block.
    target_compile_options(${{block}} PRIVATE -Wall -Wextra -Werror -Wno-unused-variable
      $<$<CXX_COMPILER_ID:GNU>:-Wno-unused-but-set-variable>)
  endif()
endforeach()
"""


def _display_name(path: pathlib.Path) -> str:
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(path)


def _tail(text: str, limit: int = 12000) -> str:
    return text if len(text) <= limit else "...\n" + text[-limit:]


def run_cpp_file(path: pathlib.Path, prefix: pathlib.Path, build: pathlib.Path, jobs: int) -> bool:
    blocks = cpp_blocks(path.read_text(encoding="utf-8"))
    name = _display_name(path)
    targets = []  # (block number, first line, target name)
    skipped = 0
    build.mkdir(parents=True, exist_ok=True)
    for k, (line, code, skip) in enumerate(blocks, 1):
        if skip:
            skipped += 1
            continue
        target = f"block{k}_line{line}"
        (build / f"{target}.cpp").write_text(cpp_program(code, line, name), encoding="utf-8")
        targets.append((k, line, target))
    if not targets:
        if not skipped:
            print(f"{path.name}: no cpp blocks found: that is a failure here", file=sys.stderr)
            return False
        print(f"{path.name}: 0 cpp blocks built, {skipped} skipped by marker")
        return True
    (build / "CMakeLists.txt").write_text(
        CMAKE_PROJECT.format(source=name, targets=" ".join(t for _, _, t in targets)), encoding="utf-8")

    binary = build / "build"
    ninja = shutil.which("ninja") is not None
    configure = ["cmake", "-S", str(build), "-B", str(binary), f"-DCMAKE_PREFIX_PATH={prefix}"]
    if ninja and not (binary / "CMakeCache.txt").exists():
        configure += ["-G", "Ninja"]
    out = subprocess.run(configure, capture_output=True, text=True)
    if out.returncode != 0:
        print(f"{path.name}: the CMake project of its cpp blocks did not configure "
              f"(find_package(directik) with CMAKE_PREFIX_PATH={prefix}):", file=sys.stderr)
        print(_tail(out.stdout + out.stderr), file=sys.stderr)
        return False
    exes = {t: binary / t for _, _, t in targets}
    for exe in exes.values():  # so that a block which no longer builds cannot pass on an old binary
        exe.unlink(missing_ok=True)
    generator_ninja = "Ninja" in (binary / "CMakeCache.txt").read_text(encoding="utf-8", errors="replace")
    keep_going = ["--", "-k", "0"] if generator_ninja else ["--", "-k"]
    out = subprocess.run(["cmake", "--build", str(binary), "-j", str(jobs), *keep_going],
                         capture_output=True, text=True)
    build_log = out.stdout + out.stderr

    failed = 0
    built = {k: target for k, _, target in targets}
    for k, (line, _, _) in enumerate(blocks, 1):
        if k not in built:
            print(f"{path.name}: cpp block {k} (line {line}) skipped by marker")
            continue
        target = built[k]
        exe = exes[target]
        if not exe.exists():
            failed += 1
            print(f"{path.name}: cpp block {k} (line {line}) failed to build (target {target}; build output below)", file=sys.stderr)
            continue
        try:
            run = subprocess.run([str(exe)], cwd=ROOT, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            failed += 1
            print(f"{path.name}: cpp block {k} (line {line}) failed at run time (still running after "
                  f"{RUN_TIMEOUT_S} s)", file=sys.stderr)
            continue
        if run.returncode != 0:
            failed += 1
            how = (f"exit status {run.returncode}" if run.returncode > 0
                   else f"killed by signal {-run.returncode}")
            print(f"{path.name}: cpp block {k} (line {line}) failed at run time ({how}):", file=sys.stderr)
            print(_tail(run.stdout + run.stderr), file=sys.stderr)
            continue
        print(f"{path.name}: cpp block {k} (line {line}) built and ran")
    if any(not exes[t].exists() for _, _, t in targets):
        print(f"--- build output ({binary}):", file=sys.stderr)
        print(_tail(build_log), file=sys.stderr)
    elif out.returncode != 0:  # every executable there, yet the build failed: say so
        failed += 1
        print(f"{path.name}: the build of its cpp blocks failed:", file=sys.stderr)
        print(_tail(build_log), file=sys.stderr)
    print(f"{path.name}: {len(targets) - failed} of {len(targets)} cpp blocks built and ran, "
          f"{skipped} skipped by marker")
    return failed == 0


# The negative control of the C++ mode: (expected outcome, block text). Each block is a
# complete fenced block; {fence} is ```. The lines are found in the generated file, not
# hard-coded.
SELF_TEST_BLOCKS = [
    ("ok", "{fence}cpp\n#include <directik/model_file.hpp>\n\n"
           "// a fragment: becomes main's body; runs from the repository root\n"
           "const auto robot = directik::Robot::from_file(\"python/directik/robots/planar3r.json\");\n"
           "if (robot.dof() != 3) return 1;\n{fence}\n"),
    ("ok", "{fence}cpp\n#include <directik/transform.hpp>\n\n"
           "int main() { return directik::Transform::identity().p.norm() == 0.0 ? 0 : 1; }\n{fence}\n"),
    ("build", "{fence}cpp\n#include <directik/transform.hpp>\n\n"
              "directik::NoSuchType broken;\n{fence}\n"),
    ("run", "{fence}cpp\nint main() { return 3; }\n{fence}\n"),
    ("run", "{fence}cpp\n#include <directik/model_file.hpp>\n\n"
            "directik::Robot::from_file(\"no/such/model.json\");  // throws: uncaught\n{fence}\n"),
    ("skip", "<!-- readme-blocks: skip (not C++ at all) -->\n{fence}cpp\nthis is not C++\n{fence}\n"),
]


def self_test(prefix: pathlib.Path, build: pathlib.Path | None, jobs: int) -> bool:
    """Runs this script (--cpp) on a file of good and bad blocks; True when exactly the bad
    ones are reported as failing, each with its line, and the good ones ran."""
    with tempfile.TemporaryDirectory(dir=build) as tmp:
        doc = pathlib.Path(tmp) / "selftest.md"
        text, expected = "# readme_blocks.py --cpp self-test\n\n", []
        for k, (outcome, block) in enumerate(SELF_TEST_BLOCKS, 1):
            before = text.count("\n")
            block = block.replace("{fence}", "```")
            fence_at = next(i for i, l in enumerate(block.split("\n")) if l.startswith("```"))
            expected.append((k, before + fence_at + 2, outcome))  # first code line, 1-based
            text += block + "\nSome prose.\n\n"
        doc.write_text(text, encoding="utf-8")
        cmd = [sys.executable, str(pathlib.Path(__file__).resolve()), "--cpp", str(prefix),
               "--build", str(pathlib.Path(tmp) / "build"), "--jobs", str(jobs), str(doc)]
        out = subprocess.run(cmd, capture_output=True, text=True)
    problems = []
    if out.returncode != 1:
        problems.append(f"exit status {out.returncode}, expected 1")
    for k, line, outcome in expected:
        want = {"ok": (out.stdout, f"cpp block {k} (line {line}) built and ran"),
                "build": (out.stderr, f"cpp block {k} (line {line}) failed to build"),
                "run": (out.stderr, f"cpp block {k} (line {line}) failed at run time"),
                "skip": (out.stdout, f"cpp block {k} (line {line}) skipped by marker")}[outcome]
        if want[1] not in want[0]:
            problems.append(f"missing: {want[1]!r}")
        if outcome == "build" and f"selftest.md:{line + 2}" not in out.stderr:
            problems.append(f"the compiler's error does not name selftest.md:{line + 2} (the #line directives)")
    if "exit status 3" not in out.stderr:
        problems.append("the exit status of the failing program is not reported")
    if "2 of 5 cpp blocks built and ran, 1 skipped by marker" not in out.stdout:
        problems.append("summary line missing or wrong")
    if problems:
        print("readme_blocks.py --cpp self-test FAILED:\n  " + "\n  ".join(problems), file=sys.stderr)
        print("--- its stdout:\n" + out.stdout + "--- its stderr:\n" + _tail(out.stderr), file=sys.stderr)
        return False
    print("readme_blocks.py --cpp self-test passed: a block that does not compile, one that exits 3 and "
          "one that throws are each reported with their line; the good blocks built and ran")
    return True


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="*", type=pathlib.Path, help="Markdown files (default: README.md)")
    parser.add_argument("--cpp", metavar="PREFIX", type=pathlib.Path,
                        help="build and run the ```cpp blocks against the directik installed under PREFIX")
    parser.add_argument("--build", metavar="DIR", type=pathlib.Path,
                        help="where the C++ blocks' CMake project goes (default: a temporary folder)")
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("DIRECTIK_JOBS", "2")))
    parser.add_argument("--self-test", action="store_true",
                        help="with --cpp: check that broken C++ blocks are reported as failing")
    args = parser.parse_args(argv)
    files = [f.resolve() for f in args.files] or [ROOT / "README.md"]
    if args.self_test and args.cpp is None:
        parser.error("--self-test needs --cpp PREFIX")
    if args.cpp is None:
        os.chdir(ROOT)
        return 0 if all(run_file(f) for f in files) else 1

    prefix = args.cpp.resolve()
    build = args.build.resolve() if args.build else None
    if build:
        build.mkdir(parents=True, exist_ok=True)
    if args.self_test:
        return 0 if self_test(prefix, build, args.jobs) else 1
    with tempfile.TemporaryDirectory() as tmp:
        base = build or pathlib.Path(tmp)
        ok = [run_cpp_file(f, prefix, base if len(files) == 1 else base / f"{i}_{f.stem}", args.jobs)
              for i, f in enumerate(files)]
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
