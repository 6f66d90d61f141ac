"""The resumable batch runner: keys, atomic records, resuming, failures, killed jobs and workers."""

import hashlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from tests.batch_trials import (
    calls_of,
    counted_trial,
    doomed_trial,
    failing_trial,
    square_trial,
    suicidal_trial,
    wrapped_interrupt_trial,
)
from tests.extras import require_extra
from toolphys import ConfigError, EvaluationError
from toolphys.batch import (
    TrialRecord,
    load_records,
    record_path,
    run_batch,
    run_trial,
    trial_key,
    write_atomic,
)

REPO = Path(__file__).resolve().parents[1]


def _results(report):
    return [r.result for r in report.records]


def test_key_is_the_hash_of_the_canonical_spec():
    spec = {"x": 1.5, "demo": "hammer-01", "material": {"E": 1e7, "nu": 0.3}}
    canonical = '{"demo":"hammer-01","material":{"E":10000000.0,"nu":0.3},"x":1.5}'
    assert trial_key(spec) == hashlib.sha256(canonical.encode()).hexdigest()[:16]
    reordered = {"material": {"nu": 0.3, "E": 1e7}, "x": 1.5, "demo": "hammer-01"}
    assert trial_key(reordered) == trial_key(spec)
    assert trial_key({**spec, "x": 1.5000000000000002}) != trial_key(spec)


@pytest.mark.parametrize(
    "spec, message",
    [
        ({"x": object()}, "not JSON serialisable"),
        ({"x": float("nan")}, "not JSON serialisable"),
        ([1, 2], "must be a mapping, got list"),
    ],
)
def test_bad_specs_are_refused(spec, message):
    with pytest.raises(ConfigError, match=message):
        trial_key(spec)


def test_identical_specs_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="trial specs 0 and 2 are identical"):
        run_batch(square_trial, [{"x": 1}, {"x": 2}, {"x": 1}], tmp_path, executor="serial",
                  progress=False)


def test_serial_batch_writes_one_record_per_trial_and_resumes(tmp_path):
    specs = [{"x": x} for x in range(5)]
    report = run_batch(square_trial, specs, tmp_path, executor="serial", progress=False)
    assert (report.ok, report.skipped, report.ran) == (5, 0, 5)
    assert [r["square"] for r in _results(report)] == [0, 1, 4, 9, 16]
    paths = [record_path(tmp_path, trial_key(s)) for s in specs]
    assert all(p.exists() for p in paths)
    assert sorted(os.listdir(tmp_path / "trials")) == sorted(p.name for p in paths)
    on_disk = TrialRecord.from_json(paths[3].read_text())
    assert on_disk == report.records[3]
    assert on_disk.trial == "tests.batch_trials:square_trial"

    mtimes = [p.stat().st_mtime_ns for p in paths]
    again = run_batch(square_trial, [*specs, {"x": 5}], tmp_path, executor="serial", progress=False)
    assert (again.skipped, again.ran) == (5, 1)
    assert [p.stat().st_mtime_ns for p in paths] == mtimes
    assert [r.result for r in again.records[:5]] == _results(report)


def test_local_pool_and_dask_cluster_give_identical_records(tmp_path):
    require_extra("distributed", "cluster")
    specs = [{"x": 0.1 * x, "tag": f"t{x}"} for x in range(6)]
    serial = run_batch(square_trial, specs, tmp_path / "serial", executor="serial", progress=False)
    local = run_batch(square_trial, specs, tmp_path / "local", executor="local", workers=2,
                      progress=False)
    dask = run_batch(square_trial, specs, tmp_path / "dask", executor="dask", workers=2,
                     progress=False)
    assert _results(local) == _results(serial) == _results(dask)
    assert [r.key for r in local.records] == [r.key for r in dask.records]
    for folder in ("local", "dask"):
        loaded = load_records(tmp_path / folder, [trial_key(s) for s in specs])
        assert [r.result for r in loaded] == _results(serial)


def test_a_failing_trial_is_recorded_and_the_rest_finish(tmp_path):
    specs = [{"x": x} for x in range(6)]
    report = run_batch(failing_trial, specs, tmp_path, executor="local", workers=2, progress=False)
    assert report.ok == 5 and len(report.failures) == 1
    failure = report.failures[0]
    assert failure.spec == {"x": 3} and failure.result is None
    assert failure.error == "ValueError: x = 3 is not allowed"
    assert "raise ValueError" in failure.traceback and "batch_trials.py" in failure.traceback
    assert TrialRecord.from_json(record_path(tmp_path, failure.key).read_text()) == failure
    assert [r.result["square"] for r in report.records if r.status == "ok"] == [0, 1, 4, 16, 25]


def test_an_interrupt_wrapped_by_compiled_code_is_not_a_failed_trial(tmp_path):
    spec = {"x": 1}
    with pytest.raises(KeyboardInterrupt):
        run_trial(wrapped_interrupt_trial, spec, tmp_path)
    assert not record_path(tmp_path, trial_key(spec)).exists()  # not finished: it runs again on resume
    # the batch is marked interrupted: a trial a worker had already queued does not start
    calls = tmp_path / "calls"
    with pytest.raises(KeyboardInterrupt, match="not started: the batch in .* was interrupted"):
        run_trial(counted_trial, {"x": 2, "calls": str(calls)}, tmp_path)
    assert not calls.exists()
    failed = run_trial(failing_trial, {"x": 3}, tmp_path / "other")  # a failure proper is still recorded
    assert failed.status == "failed" and record_path(tmp_path / "other", failed.key).exists()


def test_failed_trials_are_retried_only_when_asked(tmp_path):
    calls = tmp_path / "calls"
    specs = [{"x": x, "calls": str(calls), "fail_at": 2} for x in range(4)]
    first = run_batch(counted_trial, specs, tmp_path / "out", executor="serial", progress=False)
    assert [r.status for r in first.records] == ["ok", "ok", "failed", "ok"]
    again = run_batch(counted_trial, specs, tmp_path / "out", executor="serial", progress=False)
    assert again.ran == 0 and len(again.failures) == 1
    assert [calls_of(calls, s) for s in specs] == [1, 1, 1, 1]
    (calls / "healed").touch()
    retried = run_batch(counted_trial, specs, tmp_path / "out", executor="serial",
                        retry_failed=True, progress=False)
    assert retried.ran == 1 and not retried.failures
    assert [calls_of(calls, s) for s in specs] == [1, 1, 2, 1]


def test_an_unpicklable_trial_is_recorded_as_an_executor_failure(tmp_path):
    report = run_batch(lambda spec: spec, [{"x": 1}], tmp_path, executor="local", workers=1,
                       progress=False)
    (failure,) = report.failures
    assert failure.error.startswith("the executor could not run this trial:")
    assert "pickle" in failure.error.lower()


def test_a_killed_worker_loses_nothing_and_the_pool_is_restarted(tmp_path):
    calls = tmp_path / "calls"
    specs = [{"x": x, "calls": str(calls), "die_at": 4, "sleep": 0.05} for x in range(8)]
    report = run_batch(suicidal_trial, specs, tmp_path / "out", executor="local", workers=2,
                       progress=False)
    assert report.worker_restarts == 1
    assert report.ok == 8
    assert [r.result["square"] for r in report.records] == [x * x for x in range(8)]
    assert (calls / "died").exists()


def test_a_worker_dying_every_time_ends_as_a_recorded_failure(tmp_path):
    specs = [{"x": 0}]
    report = run_batch(doomed_trial, specs, tmp_path, executor="local", workers=1,
                       progress=False, worker_restarts=1)
    (failure,) = report.failures
    assert report.worker_restarts == 1
    assert "the worker running this trial died 2 times" in failure.error
    assert TrialRecord.from_json(record_path(tmp_path, failure.key).read_text()) == failure


_DRIVER = textwrap.dedent(
    """
    import sys
    from tests.batch_trials import counted_trial
    from toolphys.batch import run_batch

    out, calls, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    sleep = float(sys.argv[4]) if len(sys.argv) > 4 else 0.3
    specs = [{"x": x, "calls": calls, "sleep": sleep} for x in range(n)]
    report = run_batch(counted_trial, specs, out, executor="local", workers=2, progress=False)
    print(report.ok, report.skipped, report.ran)
    """
)


def _sigint_default():
    """In the driver, before it starts: SIGINT at its default, so Python installs its handler (a
    test run started in the background inherits SIGINT ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_sigkill_in_the_middle_then_rerun_completes_without_recomputing(tmp_path):
    out, calls, n = tmp_path / "out", tmp_path / "calls", 12
    command = [sys.executable, "-c", _DRIVER, str(out), str(calls), str(n)]
    job = subprocess.Popen(command, cwd=REPO, start_new_session=True)
    deadline = time.monotonic() + 60
    while len(list((out / "trials").glob("*.json"))) < 3:
        assert job.poll() is None, "the driver ended before it could be killed"
        assert time.monotonic() < deadline, "no trial finished within 60 s"
        time.sleep(0.02)
    os.killpg(job.pid, signal.SIGKILL)
    job.wait()
    finished = {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.json")}
    assert 3 <= len(finished) < n

    rerun = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=120)
    assert rerun.returncode == 0, rerun.stderr
    ok, skipped, ran = map(int, rerun.stdout.split())
    assert ok == n and skipped == len(finished) and ran == n - len(finished)
    for name, mtime in finished.items():
        assert (out / "trials" / name).stat().st_mtime_ns == mtime
    specs = [{"x": x, "calls": str(calls), "sleep": 0.3} for x in range(n)]
    for spec in specs:
        key = trial_key(spec)
        assert record_path(out, key).exists()
        if f"{key}.json" in finished:
            assert calls_of(calls, spec) == 1
    assert [r.result["square"] for r in load_records(out, [trial_key(s) for s in specs])] == [
        x * x for x in range(n)
    ]


def test_ctrl_c_keeps_every_finished_trial(tmp_path):
    out, calls, n = tmp_path / "out", tmp_path / "calls", 12
    command = [sys.executable, "-c", _DRIVER, str(out), str(calls), str(n)]
    job = subprocess.Popen(command, cwd=REPO, start_new_session=True, stderr=subprocess.PIPE, text=True,
                           preexec_fn=_sigint_default)
    deadline = time.monotonic() + 60
    while len(list((out / "trials").glob("*.json"))) < 2:
        assert job.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    os.killpg(job.pid, signal.SIGINT)  # what Ctrl-C sends to the terminal's process group
    _, err = job.communicate(timeout=60)
    assert job.returncode != 0 and "KeyboardInterrupt" in err
    finished = {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.json")}
    assert 2 <= len(finished) < n
    assert all(TrialRecord.from_json((out / "trials" / name).read_text()).status == "ok"
               for name in finished)
    rerun = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=120)
    ok, skipped, ran = map(int, rerun.stdout.split())
    assert (ok, skipped, ran) == (n, len(finished), n - len(finished))
    assert all((out / "trials" / name).stat().st_mtime_ns == m for name, m in finished.items())


def test_ctrl_c_stops_the_running_trials_and_starts_no_other(tmp_path):
    # trials of 2 s on 2 workers: when the first two records appear the next two have just begun
    out, calls, n = tmp_path / "out", tmp_path / "calls", 8
    job = subprocess.Popen([sys.executable, "-c", _DRIVER, str(out), str(calls), str(n), "2.0"], cwd=REPO,
                           start_new_session=True, stderr=subprocess.PIPE, text=True, preexec_fn=_sigint_default)
    deadline = time.monotonic() + 60
    while len(list((out / "trials").glob("*.json"))) < 2 or len(list(calls.glob("*"))) < 4:
        assert job.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    started = len(list(calls.glob("*")))
    os.killpg(job.pid, signal.SIGINT)
    _, err = job.communicate(timeout=60)
    assert job.returncode != 0 and "KeyboardInterrupt" in err
    # the two running trials were stopped unfinished (no record: they run on resume), none queued ran
    assert len(list(calls.glob("*"))) == started == 4
    assert sorted(TrialRecord.from_json(p.read_text()).status for p in (out / "trials").glob("*.json")) == ["ok"] * 2


def test_a_corrupt_record_is_rerun_with_a_warning(tmp_path):
    specs = [{"x": 2}]
    run_batch(square_trial, specs, tmp_path, executor="serial", progress=False)
    path = record_path(tmp_path, trial_key(specs[0]))
    path.write_text('{"key": "trunc')
    with pytest.warns(UserWarning, match=r"is not a trial record: .*; the trial will run again"):
        report = run_batch(square_trial, specs, tmp_path, executor="serial", progress=False)
    assert report.ran == 1 and report.records[0].result["square"] == 4
    assert json.loads(path.read_text())["status"] == "ok"


def test_load_records_of_a_folder_without_a_batch(tmp_path):
    with pytest.raises(EvaluationError, match="holds no batch: no 'trials' folder"):
        load_records(tmp_path)


def test_atomic_write_keeps_the_old_file_when_the_rename_fails(tmp_path, monkeypatch):
    path = tmp_path / "r.json"
    write_atomic(path, b"old")

    def refuse(src, dst):
        raise OSError("disk gone")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OSError, match="disk gone"):
        write_atomic(path, b"new")
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["r.json"]
