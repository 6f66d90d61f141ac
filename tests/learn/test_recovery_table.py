"""The recovery benchmark's table: every (law, noise, method) fit once, in a fixed order, journalled
as it finishes so that a stopped run resumes without refitting, on one or several workers."""

import json

from toolphys.learn import benchmark
from toolphys.learn.benchmark import NOISE_LEVELS, recovery_table
from toolphys.learn.engine import OperonEngine
from toolphys.learn.feynman import QUICK_FEYNMAN_LAWS

LAWS = QUICK_FEYNMAN_LAWS[:2]
ENGINE = OperonEngine(population_size=100, generations=20, max_evaluations=5_000, restarts=1)


def _keys(records):
    return [(r["law"], r["noise"], r["method"]) for r in records]


def _expected_keys(methods):
    return [(law.name, noise, method) for law in LAWS for noise in NOISE_LEVELS for method in methods]


def test_every_fit_is_journalled_and_a_rerun_refits_none(tmp_path, monkeypatch):
    journal = tmp_path / "fits.jsonl"
    records = recovery_table(LAWS, rows=60, max_time=2.0, engine=ENGINE, methods=("units", "plain"), journal=journal)
    assert _keys(records) == _expected_keys(("units", "plain"))
    journalled = [json.loads(line) for line in journal.read_text().splitlines()]
    assert sorted(_keys(journalled)) == sorted(_keys(records))

    def refit(*args):
        raise AssertionError("a journalled fit was run again")

    monkeypatch.setattr(benchmark, "_fit_record", refit)
    assert recovery_table(LAWS, rows=60, max_time=2.0, engine=ENGINE, methods=("units", "plain"), journal=journal) == records


def test_a_stopped_run_resumes_with_only_the_missing_fits(tmp_path, monkeypatch):
    journal = tmp_path / "fits.jsonl"
    first = recovery_table(LAWS[:1], rows=60, max_time=2.0, engine=ENGINE, journal=journal)
    with journal.open("a") as stream:
        stream.write('{"law": "cut off by a sto')  # the last line of a killed run
    ran = []
    fit = benchmark._fit_record

    def counted(law, noise, method, *rest):
        ran.append((law.name, noise, method))
        return fit(law, noise, method, *rest)

    monkeypatch.setattr(benchmark, "_fit_record", counted)
    records = recovery_table(LAWS, rows=60, max_time=2.0, engine=ENGINE, journal=journal)
    assert records[: len(first)] == first
    assert ran == [(LAWS[1].name, noise, "plain") for noise in NOISE_LEVELS]


def test_two_workers_give_the_same_table_layout_as_one(tmp_path):
    records = recovery_table(LAWS, rows=60, max_time=2.0, engine=ENGINE, workers=2, journal=tmp_path / "fits.jsonl")
    assert _keys(records) == _expected_keys(("plain",))
    assert all(r["seconds"] > 0.0 and isinstance(r["exact"], bool) for r in records)
