"""Each notebook served as an app on 127.0.0.1 and driven in headless Chromium: its key outputs
render with no error, changing one control updates a dependent output, and a screenshot is saved
under runs/notebooks/ (git-ignored)."""

import time
from pathlib import Path

import pytest

from tests.extras import require_program
from tests.notebooks.browser import (
    CHROMIUM,
    REPO,
    browser_page,
    full_screenshot,
    page_errors,
    served,
)

SHOTS = REPO / "runs" / "notebooks"
LONG = 240_000  # ms: a cell that runs a simulation, IDSR or a strategy search


def wait_changed(page, text: str, old: str, timeout: float = 60.0) -> str:
    """Wait until the first element containing ``text`` no longer reads ``old``; return its text."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        now = page.get_by_text(text).first.inner_text()
        if now != old:
            return now
        page.wait_for_timeout(250)
    raise AssertionError(f"'{text}' still reads {old!r} after {timeout} s")


def press_slider(page, index: int, key: str, times: int = 1):
    slider = page.locator("[role=slider]").nth(index)
    slider.focus()
    for _ in range(times):
        page.keyboard.press(key)


def check_clean(page, server):
    assert page_errors(page) == []
    assert server.errors() == [], server.log()[-4000:]


@pytest.fixture
def app(request):
    require_program(CHROMIUM, "chromium")
    name = request.param
    with served(Path("notebooks") / f"{name}.py") as server, browser_page() as page:
        page.goto(server.url)
        yield name, page, server
        full_screenshot(page, SHOTS / f"{name}.png")


@pytest.mark.parametrize("app", ["simulate"], indirect=True)
def test_simulate(app):
    _, page, server = app
    page.get_by_text("Press Run trial").wait_for(timeout=LONG)
    page.get_by_role("button", name="Run trial").click()
    page.get_by_text("peak contact force").wait_for(timeout=LONG)
    frame = page.get_by_text("Frame 30: t =")
    frame.wait_for(timeout=LONG)
    press_slider(page, -1, "ArrowLeft")
    assert wait_changed(page, "contact force", frame.inner_text()).startswith("Frame 29: t =")
    page.get_by_role("button", name="Write the rerun recording").click()
    page.get_by_text("Recording written").wait_for(timeout=LONG)
    assert page.get_by_text("trial.rrd").count() >= 1
    check_clean(page, server)


@pytest.mark.parametrize("app", ["physics"], indirect=True)
def test_physics(app):
    _, page, server = app
    step = page.get_by_text("Iteration 0 (explaining")
    step.wait_for(timeout=LONG)
    for text in ("The variable hierarchy", "The Physical Relation Graph", "Download prg.json",
                 "effect.pieces = sqrt(simulation.contact_force)/4"):
        page.get_by_text(text).first.wait_for(timeout=LONG)
    press_slider(page, -1, "ArrowRight")
    page.get_by_text("Iteration 1 (explaining").wait_for(timeout=30_000)
    page.get_by_role("button", name="Compare with plain symbolic regression").click()
    page.get_by_text("plain regression", exact=True).wait_for(timeout=LONG)
    check_clean(page, server)


@pytest.mark.parametrize("app", ["goals"], indirect=True)
def test_goals(app):
    _, page, server = app
    goal = page.get_by_text("Goal for effect.pieces =")
    goal.wait_for(timeout=LONG)
    assert page.get_by_text("action.velocity.z").count() >= 1  # the chain reaches the planted action
    before = goal.first.inner_text()
    press_slider(page, 0, "ArrowRight", times=5)
    assert wait_changed(page, "Goal for effect.pieces =", before) != before
    page.get_by_text("Download goal.json").wait_for(timeout=LONG)
    check_clean(page, server)


@pytest.mark.parametrize("app", ["strategies"], indirect=True)
def test_strategies(app):
    _, page, server = app
    page.get_by_text("Press Run the search").wait_for(timeout=LONG)
    page.get_by_role("button", name="Run the search").click()
    at = page.get_by_text("At t =")
    at.wait_for(timeout=LONG)
    page.get_by_role("heading", name="Ranked strategies").wait_for(timeout=LONG)
    page.get_by_text("Download the ranked table (CSV)").wait_for(timeout=LONG)
    before = at.first.inner_text()
    press_slider(page, -1, "ArrowLeft", times=3)
    assert wait_changed(page, "At t =", before) != before
    check_clean(page, server)
