"""Tests of an optional extra (``pyproject.toml``'s ``[project.optional-dependencies]``).

The README's install names only the ``dev`` extra, so a test that needs another extra skips, with
the command that installs it, when the extra is absent. CI installs every extra and sets
``TOOLPHYS_REQUIRE_EXTRAS=1`` (``.ci/run``): there a missing extra fails the test instead of
skipping it, so these tests cannot silently stop running.
"""

import importlib
import os

import pytest

REQUIRE_EXTRAS = "TOOLPHYS_REQUIRE_EXTRAS"


def require_extra(module: str, extra: str):
    """Import ``module`` from the optional ``extra``, or skip (fail under CI) when it is absent."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        message = f"needs the '{extra}' extra ({module}: {error}); pip install -e '.[{extra}]'"
        if os.environ.get(REQUIRE_EXTRAS) == "1":
            pytest.fail(f"{message}; {REQUIRE_EXTRAS}=1 requires every extra")
        pytest.skip(message)
