"""`reproduce` resumes: finished experiments load from their cache, Table I continues, and the
time each experiment took is kept over every invocation (the experiments themselves are
replaced by instant stand-ins here; test_experiments.py runs the real ones)."""

import sys
from types import SimpleNamespace

import pytest

import toolphys.evaluate.experiments as ex
import toolphys.evaluate.report as report
from toolphys.evaluate.experiments import ExperimentSize, reproduce
from toolphys.evaluate.experiments.reproduce import EXPERIMENTS, stored_timings


@pytest.fixture
def stand_ins(monkeypatch):
    """Every experiment and figure replaced by a stand-in that counts its calls; Table I is
    interrupted on its first call, as a stopped session would interrupt it."""
    calls = {key: 0 for key in EXPERIMENTS}
    clock = {"t": 0.0}
    module = sys.modules["toolphys.evaluate.experiments.reproduce"]
    monkeypatch.setattr(module, "time", SimpleNamespace(perf_counter=lambda: clock["t"]))

    def experiment(key, seconds):
        def run(**_):
            calls[key] += 1
            clock["t"] += seconds
            if key == "success_rates" and calls[key] == 1:
                raise KeyboardInterrupt
            return SimpleNamespace(name=key, goals={}, searches={}, strategies={("ur5", "best"): None})
        return run

    for key, seconds in zip(EXPERIMENTS, (10.0, 20.0, 30.0, 40.0, 500.0), strict=True):
        monkeypatch.setattr(ex, key, experiment(key, seconds))
        monkeypatch.setattr(ex, "draw_" + key, lambda result, path: path)
    monkeypatch.setattr(report, "write_report", lambda out, results, **kw: out / "report.md")
    return calls


def test_a_resumed_reproduction_loads_what_is_done_and_adds_up_table_one(tmp_path, stand_ins):
    size = ExperimentSize(robots=("ur5",), tools=("hammer",), goal="default")
    with pytest.raises(KeyboardInterrupt):
        reproduce(tmp_path, size, executor="serial", log=lambda *_: None)
    assert stored_timings(tmp_path) == {"human_strategies": 10.0, "mimic_vs_best": 20.0, "unconventional_tools": 30.0,
                                        "carrot_cutting": 40.0, "success_rates": 500.0}
    again = reproduce(tmp_path, size, executor="serial", log=lambda *_: None)
    assert stand_ins == {key: 1 for key in EXPERIMENTS[:4]} | {"success_rates": 2}
    assert again.resumed == EXPERIMENTS[:4]
    assert again.timings["success_rates"] == 1000.0  # both invocations' Table I time
    assert sum(again.timings.values()) == 1100.0
    assert again.duration == 500.0  # this invocation only
