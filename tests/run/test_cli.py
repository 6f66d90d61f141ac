import subprocess
import sys

from toolphys.run.cli import job_names, main


def test_help_lists_every_job():
    out = subprocess.run(
        [sys.executable, "-m", "toolphys.run", "--help"], capture_output=True, text=True, check=True
    ).stdout
    for name in job_names():
        assert name in out


def test_every_job_has_help():
    for name in job_names():
        result = subprocess.run(
            [sys.executable, "-m", "toolphys.run", name, "--help"], capture_output=True, text=True
        )
        assert result.returncode == 0, result.stderr
        assert "usage:" in result.stdout


def test_unknown_job_lists_valid_jobs(capsys):
    assert main(["no-such-job"]) == 2
    err = capsys.readouterr().err
    assert "unknown job 'no-such-job'" in err
    for name in job_names():
        assert name in err


def _options(job):
    """{option string: argparse action} of a job's parser."""
    import argparse

    from toolphys.run.cli import _job_module

    parser = argparse.ArgumentParser()
    _job_module(job).configure(parser)
    return {s: a for a in parser._actions for s in a.option_strings}


def test_the_executor_options_mean_the_same_in_every_job():
    """Every job that runs work in parallel takes --executor/--workers/--address with the same
    choices and defaults (defined once, toolphys.run.options)."""
    from toolphys.parallel import EXECUTORS

    parallel = [job for job in job_names() if "--executor" in _options(job)]
    assert {"calibrate", "dataset", "pipeline", "placement", "plan", "reproduce"} <= set(parallel)
    for job in parallel:
        options = _options(job)
        assert tuple(options["--executor"].choices) == EXECUTORS and options["--executor"].default == "local"
        assert options["--workers"].type is int and options["--workers"].default is None
        assert options["--address"].default is None
