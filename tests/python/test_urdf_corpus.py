"""Every serial chain of the example-robot-data URDF corpus loads with directik (or is refused
for a documented reason) and its FK equals Pinocchio's to 1e-12 (scripts/urdf_corpus.py; the
summary table is docs/urdf_corpus.md). The corpus and Pinocchio are test dependencies that
scripts/test.sh installs: in CI (CI=true) their absence is a failure, elsewhere a skip."""

import importlib.util
import os
import pathlib
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "urdf_corpus.py"
# scripts/test.sh installs both unless DIRECTIK_SKIP_PEERS is set.
REQUIRED = os.environ.get("CI") == "true" and not os.environ.get("DIRECTIK_SKIP_PEERS")


def _load_survey():
    spec = importlib.util.spec_from_file_location("urdf_corpus", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while the script runs
    spec.loader.exec_module(module)
    return module


corpus = _load_survey()


def _need(what: str, ok: bool):
    if not ok:
        if REQUIRED:
            pytest.fail(f"{what} is required in CI (scripts/test.sh installs it) but missing")
        pytest.skip(f"{what} not installed")


@pytest.fixture(scope="module")
def results():
    _need("example-robot-data", corpus.corpus_dir() is not None)
    _need("pinocchio (pip: pin)", importlib.util.find_spec("pinocchio") is not None)
    return corpus.survey(corpus.corpus_dir())


def test_every_chain_loads_or_is_refused_for_a_documented_reason(results):
    assert len(results) >= 60  # the corpus is there (69 files in example-robot-data 6.0.0)
    errors = [(r.name, chain, msg) for r in results for chain, msg in r.errors]
    assert errors == []
    chains = sum(r.chains for r in results)
    compared = sum(r.compared for r in results)
    refused = sum(sum(r.refusals.values()) for r in results)
    assert compared + refused == chains
    assert compared >= 0.95 * chains  # refused: floating / planar joints, mimic joints of a missing master
    # no loader error from inertia round-off: icub's files load
    icub = [r for r in results if r.name.endswith(("icub.urdf", "icub_reduced.urdf"))]
    assert icub and all(r.compared == r.chains for r in icub)


def test_fk_matches_pinocchio_on_every_loaded_chain(results):
    worst = {r.name: r.worst for r in results if r.compared}
    assert worst and max(worst.values()) <= 1e-12, sorted(worst.items(), key=lambda kv: -kv[1])[:5]


def test_mimic_chains_load_and_match_pinocchio_mimic_models(results):
    # Files with <mimic> joints (talos, pr2, baxter, panda, hands, ...): every chain with one loads as a
    # coupled robot and is compared with Pinocchio's mimic model, or where Pinocchio 4.1 builds none (a
    # master after its mimic in its joint order) with its plain model at the mimic values (the FK test
    # above bounds them all).
    coupled = sum(r.coupled + r.coupled_plain for r in results)
    # 50 chains were refused for <mimic> before couplings existed; 8 of them name a missing master.
    assert coupled == 42, coupled
    assert sum(r.coupled for r in results) >= 15  # against Pinocchio's own mimic model
    assert all(r.compared == r.chains - sum(r.refusals.values()) for r in results)
    mimic_files = [r for r in results if r.coupled or r.coupled_plain]
    assert any(r.name.endswith("panda.urdf") for r in mimic_files)
    assert max(r.worst for r in mimic_files) <= 1e-12
    # alex_psyonic_hands.urdf names masters that it lacks ('index_q1' for 'Left_index_q1'): refused by name.
    assert sum(r.refusals[corpus.REFUSAL_REASONS[0][0]] for r in results) == 8


def test_the_comparison_detects_a_one_nanometre_error(tmp_path):
    # Negative control: a URDF whose first joint origin is moved by 1e-9 m differs from
    # Pinocchio's model of the original by more than the 1e-12 the corpus test allows.
    _need("pinocchio (pip: pin)", importlib.util.find_spec("pinocchio") is not None)
    import numpy as np
    import pinocchio as pin

    import directik

    original = pathlib.Path(__file__).resolve().parents[1] / "data" / "urdf" / "ur5_robot.urdf"
    text = original.read_text()
    moved = tmp_path / "moved.urdf"
    moved.write_text(text.replace('<origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.089159"/>',
                                  '<origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.089159001"/>', 1))
    assert moved.read_text() != text
    model = pin.buildModelFromUrdf(str(original))
    frame = model.getFrameId("tool0", pin.FrameType.BODY)
    Q = np.random.default_rng(1).uniform(-1, 1, size=(5, 6))
    for path, expect_equal in ((original, True), (moved, False)):
        robot = directik.Robot.from_urdf(path, "base_link", "tool0")
        worst = np.max(np.abs(robot.fk(Q) - corpus.pinocchio_fk(pin, model, model.createData(), robot.joint_names,
                                                               frame, Q)))
        assert (worst <= 1e-12) == expect_equal, worst
