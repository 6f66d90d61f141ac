"""``python -m toolphys.run pipeline`` and ``reproduce``: the CLI runs and says where things are."""

import subprocess
import sys

import pytest


def _run(*args, cwd):
    return subprocess.run([sys.executable, "-m", "toolphys.run", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=900)


def test_pipeline_job_runs_small_and_prints_where_everything_is(tmp_path):
    out = tmp_path / "p"
    done = _run("pipeline", "--demos", "1", "--steps", "25", "--max-parts", "2", "--rolls", "1", "--learn-time", "1",
                "--executor", "serial", "--quiet", "--out", str(out), cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    text = done.stdout
    assert "[1/4] simulated 1 of 1" in text and "[4/4] executed the best strategy: ok, effect " in text
    assert "goal (" in text and "pipeline finished in" in text
    for name in ("dataset", "goal", "strategies", "summary"):
        assert f"  {name}" in text
    assert (out / "summary.json").is_file()


@pytest.mark.parametrize("job", ["pipeline", "reproduce"])
def test_jobs_have_help_and_reject_bad_options(job, tmp_path):
    help_ = _run(job, "--help", cwd=tmp_path)
    assert help_.returncode == 0 and "--out" in help_.stdout
    bad = _run(job, "--executor", "cluster", cwd=tmp_path)
    assert bad.returncode != 0 and "invalid choice: 'cluster'" in bad.stderr


def test_pipeline_job_rejects_zero_rolls(tmp_path):
    done = _run("pipeline", "--rolls", "0", "--out", str(tmp_path / "x"), cwd=tmp_path)
    assert done.returncode != 0 and "--rolls must be at least 1, got 0" in (done.stderr + done.stdout)


def test_reproduce_refuses_an_ablation_without_the_learned_goal(tmp_path):
    done = _run("reproduce", "--goal", "default", "--ablation", "--out", str(tmp_path / "x"), cwd=tmp_path)
    assert done.returncode != 0 and "--ablation sets the fixed goal beside the learned one" in (done.stderr + done.stdout)
