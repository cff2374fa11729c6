#!/usr/bin/env bash
# Regenerates python/directik/_core.pyi from the built extension, or with --check fails if
# the committed stub differs from what the current bindings generate.
#   bash scripts/stubs.sh [--check]      (needs pybind11-stubgen and an importable directik)
set -euo pipefail
cd "$(dirname "$0")/.."
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"${PYTHON:-python3}" -m pybind11_stubgen directik._core -o "$out" --enum-class-locations "JointType:directik._core" \
  --exit-code >/dev/null
if [ "${1:-}" = "--check" ]; then
  if ! diff -u python/directik/_core.pyi "$out/directik/_core.pyi"; then
    echo "python/directik/_core.pyi is out of date: run bash scripts/stubs.sh" >&2
    exit 1
  fi
  echo "stubs are current"
else
  cp "$out/directik/_core.pyi" python/directik/_core.pyi
  echo "wrote python/directik/_core.pyi"
fi
