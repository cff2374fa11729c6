#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs what it needs (Debian + PyPI packages),
# builds and runs the C++ tests (ctest), installs the C++ package into a temporary prefix
# and builds/runs the consumer project, the examples and README.md's C++ blocks against it,
# installs the Python package, builds the docs (Sphinx, -W), runs the Python tests (pytest) and
# the benchmark suite in short mode.
#
#   bash scripts/test.sh            # everything
#   DIRECTIK_SKIP_PEERS=1 bash scripts/test.sh   # without installing the benchmark peers
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${DIRECTIK_JOBS:-2}"
PY="${PYTHON:-python3}"
step() { printf '\n=== %s ===\n' "$*"; }

step "system packages"
APT_PACKAGES="libeigen3-dev libtinyxml2-dev nlohmann-json3-dev doctest-dev doxygen cmake ninja-build g++ python3-venv python3-dev"
[ -n "${DIRECTIK_SKIP_PEERS:-}" ] || APT_PACKAGES="$APT_PACKAGES liborocos-kdl-dev"
missing=""
for p in $APT_PACKAGES; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
fi

step "python environment"
# The tests get their own virtual environment under build/ (the peers and tools they install come
# to about 1.4 GB): the Python that runs this script, an active venv included, is left as it was.
# DIRECTIK_TEST_VENV names another place for it.
CALLER_PY="$PY"
CALLER_PACKAGES="$("$CALLER_PY" -m pip freeze 2>/dev/null || true)"
VENV="${DIRECTIK_TEST_VENV:-$PWD/build/test-venv}"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
PY="$VENV/bin/python"
echo "using $PY ($("$PY" --version))"

step "python packages"
# pybind11 and pybind11-stubgen pinned: the committed _core.pyi is checked against their output.
PIP_PACKAGES="scikit-build-core>=0.10 pybind11==3.1.0 pybind11-stubgen==3.0.0 numpy pytest pytest-benchmark hypothesis matplotlib dask distributed tqdm"
# example-robot-data: the URDF corpus of tests/python/test_urdf_corpus.py (compared with pin).
[ -n "${DIRECTIK_SKIP_PEERS:-}" ] || PIP_PACKAGES="$PIP_PACKAGES pin roboticstoolbox-python example-robot-data eaik"
# shellcheck disable=SC2086
"$PY" -m pip install -q --disable-pip-version-check $PIP_PACKAGES

step "C++ layering (cpp/src/<module> includes only modules below it; negative control first)"
"$PY" scripts/check_layers.py --self-test
"$PY" scripts/check_layers.py

step "C++ library and unit tests (ctest)"
PYBIND11_DIR="$("$PY" -c 'import pybind11; print(pybind11.get_cmake_dir())')"
cmake -S . -B build/test -G Ninja -DDIRECTIK_BUILD_TESTS=ON -Dpybind11_DIR="$PYBIND11_DIR" >/dev/null
cmake --build build/test -j "$JOBS"
ctest --test-dir build/test --output-on-failure

step "C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer, with EIGEN_RUNTIME_NO_MALLOC"
cmake -S . -B build/hardened -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDIRECTIK_BUILD_TESTS=ON \
  -DDIRECTIK_NO_MALLOC_CHECKS=ON -DDIRECTIK_INSTALL=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build/hardened -j "$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build/hardened --output-on-failure

step "C++ package install + consumer project (find_package(directik))"
PREFIX="$(mktemp -d)"
trap 'rm -rf "$PREFIX"' EXIT
cmake --install build/test --prefix "$PREFIX/install" >/dev/null
cmake -S tests/packaging -B "$PREFIX/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$PREFIX/install" >/dev/null
cmake --build "$PREFIX/consumer" -j "$JOBS"
"$PREFIX/consumer/consumer"
cmake -S examples -B "$PREFIX/examples" -G Ninja -DCMAKE_PREFIX_PATH="$PREFIX/install" >/dev/null
cmake --build "$PREFIX/examples" -j "$JOBS"
for exe in "$PREFIX"/examples/[0-9][0-9]_*; do echo "--- $(basename "$exe")"; "$exe" >/dev/null; done

step "README C++ blocks (each built against the installed package and run; negative control first)"
"$PY" scripts/readme_blocks.py --cpp "$PREFIX/install" --build "$PREFIX/readme_selftest" --jobs "$JOBS" --self-test
"$PY" scripts/readme_blocks.py --cpp "$PREFIX/install" --build "$PREFIX/readme_cpp" --jobs "$JOBS" README.md

step "Python package (pip install .)"
"$PY" -m pip install -q --disable-pip-version-check --no-build-isolation .

step "API reference and docs (Sphinx, warnings as errors)"
"$PY" -m pip install -q --disable-pip-version-check -r docs/requirements.txt
"$PY" -m sphinx -W -b html docs build/docs

step "C++ consumer's URDF FK equals Python's (installed C++ package vs installed Python package)"
"$PREFIX/consumer/consumer" tests/data/urdf/panda.urdf panda_link0 panda_link8 tests/data/robots/panda.json \
  > "$PREFIX/consumer_fk.txt"
"$PY" tests/packaging/compare_fk.py "$PREFIX/consumer_fk.txt" tests/data/urdf/panda.urdf panda_link0 panda_link8

step "generated stubs are current (python/directik/_core.pyi)"
PYTHON="$PY" bash scripts/stubs.sh --check

step "Python examples"
for ex in examples/[0-9][0-9]_*.py; do echo "--- $ex"; "$PY" "$ex" >/dev/null; done

step "README python blocks (every python block, in order, from the repository root)"
"$PY" scripts/readme_blocks.py README.md

step "Python tests (pytest)"
# Run from outside the source tree so the installed package (not python/) is imported.
rc=0
(cd tests && "$PY" -m pytest -c ../pyproject.toml --rootdir .. python) || rc=$?
if [ "$rc" = 5 ]; then echo "pytest collected no tests: that is a failure here" >&2; exit 1; fi
[ "$rc" = 0 ] || exit "$rc"

step "benchmarks (short mode: few rounds, fewer targets)"
# The peers were installed above, so a skipped peer row means it rotted: fail on it.
[ -n "${DIRECTIK_SKIP_PEERS:-}" ] || export DIRECTIK_REQUIRE_PEERS=1
rc=0
(cd benchmarks && "$PY" -m pytest -c ../pyproject.toml --rootdir .. -p no:cacheprovider . \
   --benchmark-min-rounds=3 --benchmark-max-time=0.02 --benchmark-warmup=off --benchmark-columns=median,ops,rounds -o testpaths=) || rc=$?
if [ "$rc" = 5 ]; then echo "no benchmarks collected: that is a failure here" >&2; exit 1; fi
[ "$rc" = 0 ] || exit "$rc"
step "peer protocol script (short: 20 targets per robot; table + figure in build/peer_protocol/)"
"$PY" benchmarks/peer_protocol.py --count 20

step "the calling Python's packages are as they were"
if [ "$("$CALLER_PY" -m pip freeze 2>/dev/null || true)" != "$CALLER_PACKAGES" ]; then
  echo "scripts/test.sh changed the packages of $CALLER_PY; it must install only into $VENV" >&2
  exit 1
fi

echo
echo "all tests passed"
