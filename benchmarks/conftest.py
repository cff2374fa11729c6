"""Benchmark-suite policy: with DIRECTIK_REQUIRE_PEERS=1 (set by scripts/test.sh, which
installs every peer) a benchmark that skips — a peer missing or its C++ program failing
to build — fails instead, so a rotted peer row cannot hide behind a green run."""

import os

import pytest

REQUIRE_PEERS = os.environ.get("DIRECTIK_REQUIRE_PEERS") == "1"


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    if REQUIRE_PEERS and report.skipped and call.excinfo is not None:
        report.outcome = "failed"
        report.longrepr = f"skipped, but DIRECTIK_REQUIRE_PEERS=1: {call.excinfo.value}"
    return report
