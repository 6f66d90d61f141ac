"""Tests of an optional extra (``pyproject.toml``'s ``[project.optional-dependencies]``) or of a
program from Debian's packages (Chromium for the notebook browser tests).

The README's install names only the ``dev`` extra and installs no Debian package, so a test that
needs more skips, with the command that installs it, when it is absent. CI installs every extra
and the Debian packages and sets ``TOOLPHYS_REQUIRE_EXTRAS=1`` (``.ci/run``): there a missing one
fails the test instead of skipping it, so these tests cannot silently stop running.
"""

import importlib
import os
from pathlib import Path

import pytest

REQUIRE_EXTRAS = "TOOLPHYS_REQUIRE_EXTRAS"


def _missing(message: str):
    if os.environ.get(REQUIRE_EXTRAS) == "1":
        pytest.fail(f"{message}; {REQUIRE_EXTRAS}=1 requires every extra and Debian package")
    pytest.skip(message)


def require_extra(module: str, extra: str):
    """Import ``module`` from the optional ``extra``, or skip (fail under CI) when it is absent."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        _missing(f"needs the '{extra}' extra ({module}: {error}); pip install -e '.[{extra}]'")


def require_program(path: str, debian_package: str) -> None:
    """Skip (fail under CI) unless the program ``path`` from a Debian package is installed."""
    if not Path(path).is_file():
        _missing(f"needs {path}: apt-get install {debian_package}")
