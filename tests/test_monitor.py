"""The web monitor in a real browser: Debian's chromium driven by Playwright (which downloads nothing here).

A toast run with the monitor: the page shows nodes turning RUNNING, then SUCCESS; the replay of the
run's trace: the slider moves through it. With SPARTA_BT_DOCS_PICTURES=1 the screenshot is the README's
(docs/monitor.png).
"""

import os
import shutil
import subprocess
import sys
import threading
import time

import pytest
from conftest import ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    pytest.skip("no chromium on PATH (Debian: apt-get install chromium)", allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (the dev extra has it)")


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
        yield b
        b.close()


def test_a_run_is_watched_live_and_replayed_with_a_slider(browser, tmp_path):
    from sparta_bt.run import learn_task, run_task
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "toast.yaml")
    skeleton = learn_task(task)
    where, out = {}, {}
    started = threading.Event()

    def url(u):
        where["url"] = u
        started.set()

    th = threading.Thread(
        target=lambda: out.update(
            report=run_task(task, seed=1, skeleton=skeleton, out_dir=tmp_path / "run", monitor=url, on_tick=slow)
        )
    )

    def slow(t, tip):  # the run in about real time: the page has something to watch
        time.sleep(0.004)

    th.start()
    try:
        assert started.wait(120), "the monitor never started"
        page = browser.new_page()
        page.goto(where["url"])
        page.wait_for_selector(".node", timeout=10000)
        grasp = page.locator(
            ".node", has=page.locator(":scope > .label .name", has_text="Grasp toast with right arm")
        ).first
        sync_api.expect(grasp).to_have_attribute("data-status", "RUNNING", timeout=60000)
        assert page.locator("#step").inner_text() != "-"
        sync_api.expect(grasp).to_have_attribute("data-status", "SUCCESS", timeout=120000)
        assert float(page.locator("#clock").inner_text()) > 0
        # the README's picture: written into docs/ when asked (SPARTA_BT_DOCS_PICTURES=1), else beside the run
        shot = ROOT / "docs" / "monitor.png" if os.environ.get("SPARTA_BT_DOCS_PICTURES") else tmp_path / "monitor.png"
        page.screenshot(path=str(shot), full_page=True)
        assert shot.stat().st_size > 10000
    finally:
        th.join(300)
    assert out["report"].success

    # the replay of the same run
    proc = subprocess.Popen(
        [sys.executable, "-m", "sparta_bt.cli", "trace", "replay", str(tmp_path / "run")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()
        assert "replay of" in line, proc.stderr.read()
        page = browser.new_page()
        page.goto(line.split(": ", 1)[1].split()[0])
        slider = page.locator("#slider")
        sync_api.expect(slider).to_be_visible(timeout=10000)
        last = int(slider.get_attribute("max"))
        assert last >= 5  # one frame per time a status changed
        first_grasp = page.locator(
            ".node", has=page.locator(":scope > .label .name", has_text="Grasp toast with right arm")
        ).first
        slider.fill("0")
        assert first_grasp.get_attribute("data-status") in ("INVALID", "RUNNING")
        slider.fill(str(last))
        sync_api.expect(first_grasp).to_have_attribute("data-status", "SUCCESS")
        assert page.locator("#frame").inner_text() == f"frame {last + 1} of {last + 1}"
        assert float(page.locator("#clock").inner_text()) > 5
    finally:
        proc.terminate()
        proc.wait(10)
