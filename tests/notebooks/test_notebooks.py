"""Each notebook passes `marimo check` and runs as a script without error.

A notebook runs as a script with marimo's ``App.run()``, what ``python notebooks/NAME.py`` calls
(`tests.notebooks.displayed.run_notebook`; the run is shared with `test_values`, which checks what
it displays); a cell that raises makes it raise. Run as a script, a notebook also computes what
its buttons start (``SCRIPT``), so no cell is left waiting for a click.
"""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
NOTEBOOKS = ["simulate", "physics", "goals", "strategies"]


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_marimo_check_passes(name):
    done = subprocess.run([sys.executable, "-m", "marimo", "check", f"notebooks/{name}.py"], cwd=REPO,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and not done.stdout.strip(), done.stdout + done.stderr


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_as_a_script(name, notebook_runs):
    run = notebook_runs[name]
    assert "Traceback" not in run.stderr, run.stderr[-3000:]
    assert "Press " not in run.page.text, run.page.text  # a button's prompt: a cell waits for a click
