"""Session-wide checks of the test run itself."""

import pytest

from tests.dependencies import declared, loaded_files, undeclared

EXTRAS = ("dev", "cluster")
#: what the interpreter, pytest and its plugins loaded before the tests: not the tests' doing
BEFORE_TESTS = frozenset(loaded_files())


def pytest_sessionfinish(session, exitstatus):
    """Fail the run when the tests loaded code of a distribution that ``pyproject.toml`` (its
    dependencies and extras, transitively) does not bring: a package once installed by hand that
    a fresh install lacks (issue 18: trimesh's ``closest_point`` needs ``rtree``, which it loads
    only when called)."""
    loaded = {name: file for name, file in loaded_files().items() if name not in BEFORE_TESTS}
    wrong = undeclared(loaded, declared(EXTRAS))
    if wrong:
        reporter = session.config.pluginmanager.get_plugin("terminalreporter")
        listing = "; ".join(f"{d} (module {m})" for d, m in sorted(wrong.items()))
        reporter.write_line(f"ERROR the tests loaded packages that pyproject.toml does not declare, "
                            f"so a fresh install lacks them: {listing}", red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
