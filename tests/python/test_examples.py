"""The worked examples run and draw their plots (skipped without matplotlib, which only they need)."""

import os
import subprocess
import sys

import pytest

from conftest import BUILD, ROOT

pytest.importorskip("matplotlib")


def run_example(name, *args):
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "apps", "python"))
    return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "examples", name), *args], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=300)


def test_the_quickstart_example_prints_both_designs_and_plots_chirp_fit_and_run(tmp_path):
    p = run_example("quickstart.py", "--out", str(tmp_path), "--chirp-s", "20")
    assert p.returncode == 0, p.stderr
    assert "paper's ISMC + DOB" in p.stdout and "recommended" in p.stdout
    for f in ("chirp.png", "fit.png", "run.png", "model.json", "controller.json", "controller-recommended.json",
              "chirp.csv", "run-design.csv", "run-design-recommended.csv"):
        assert (tmp_path / f).stat().st_size > 0, f


def test_the_front_example_sweeps_the_q_cutoff_over_the_models_and_plots_the_front(tmp_path):
    p = run_example("design_front.py", "--out", str(tmp_path), "--points", "4")
    assert p.returncode == 0, p.stderr
    rows = [line for line in p.stdout.splitlines() if line.startswith(("paper", "spring", "mass"))]
    assert len(rows) == 3 * 4
    assert (tmp_path / "front.png").stat().st_size > 0
