"""The live page in a real browser (headless Chromium through selenium): a run served as it ticks, stopped at
breakpoints, stepped, forced and resumed from the page; two viewers seeing the same; a wrong token refused; the
page turning into the replay when the run ends."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from live_helpers import LiveThread, compiled, wait_for

from skilldsl.live import LiveRun
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.control import Breakpoint, RunController

TASK = """\
task live_fixture
tree {
    sequence memory "main" {
        set bb.phase = 1
        fallback memory "try" {
            wait(0.4 s)
            set bb.phase = 2
        }
        @break wait(0.2 s)
        set bb.phase = 3
    }
}
"""
WAIT, MARKED = "main/try/wait 0.4 s", "main/wait 0.2 s"

PYBULLET_TASK = """\
task live_cell
marker box = 2
tree {
    sequence memory "main" {
        look(box)
        wait(0.6 s)
        gripper close
        wait(0.2 s)
    }
}
"""
GRIPPER = "main/gripper close"


def live_state(browser) -> tuple[str, str]:
    return browser.execute_script(
        "return [document.body.dataset.liveState || '', document.getElementById('live-state').textContent]")


def wait_state(browser, state: str, contains: str = "", timeout: float = 20.0) -> str:
    return wait_for(lambda: (lambda s: s[1] or s[0] if s[0] == state and contains in s[1] else None)(
        live_state(browser)), timeout, f"the page to be {state} {contains!r}")


def shown_tree(browser) -> dict[str, dict]:
    rows = browser.execute_script("""
        return [...document.querySelectorAll('#tree .node')].map(row => [row.dataset.path, {
            status: row.dataset.status, forced: row.dataset.forced, force: row.dataset.force || '',
            breakpoints: row.dataset.breakpoints || '', message: row.querySelector('.message').textContent}]);""")
    return dict(rows)


def shown_blackboard(browser) -> dict:
    rows = browser.execute_script("""
        return [...document.querySelectorAll('#blackboard tbody tr')].map(
            row => [row.dataset.key, row.querySelector('.value').textContent]);""")
    return {key: json.loads(value) for key, value in rows}


def click_node(browser, path: str) -> None:
    browser.execute_script("document.querySelector(`#tree .node[data-path='${arguments[0]}'] .label`).click()", path)


def printed_url(process) -> str:
    """The URL a ``--live --live-wait`` command prints on stderr (after whatever else it says there)."""
    for line in process.stderr:
        if line.startswith("live page: "):
            assert line.startswith("live page: http://127.0.0.1:") and "waiting for a viewer" in line, line
            return line.split()[2]
    raise AssertionError(f"no URL printed; the command ended with {process.wait()}")


def console_errors(browser) -> list:
    return [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]


def test_forcing_failure_from_the_page_runs_the_fallbacks_next_child_and_two_viewers_see_it(browser, tmp_path):
    live = LiveRun(RunController([Breakpoint(WAIT)], marked=True), wait=True).start()
    assert live.url.startswith("http://127.0.0.1:")
    trace = tmp_path / "trace.jsonl"
    run = LiveThread(compiled(tmp_path, TASK), live, robot=KinematicRobot(), trace=trace)
    first = browser.current_window_handle
    browser.get(live.url)    # the run was waiting for this viewer
    wait_state(browser, "paused", f"before '{WAIT}' (breakpoint) at 0.00 s, tick 0")
    browser.switch_to.new_window("tab")
    second = browser.current_window_handle
    browser.get(live.url)    # joins late: starts from a snapshot
    wait_state(browser, "paused", f"before '{WAIT}'")
    assert shown_tree(browser)[WAIT]["breakpoints"] == "before"

    browser.switch_to.window(first)
    click_node(browser, WAIT)
    browser.find_element("css selector", "#node-tools button[data-action='force-FAILURE']").click()
    wait_for(lambda: shown_tree(browser)[WAIT]["force"] == "FAILURE", what="the force to be shown")
    browser.find_element("id", "live-resume").click()
    stopped = wait_state(browser, "paused", f"before '{MARKED}' (breakpoint)")   # the task's own @break
    tree, board = shown_tree(browser), shown_blackboard(browser)
    assert (tree[WAIT]["status"], tree[WAIT]["forced"], tree[WAIT]["message"]) == ("FAILURE", "true", "forced FAILURE")
    assert tree["main/try/set phase"]["status"] == "SUCCESS" and board["/phase"] == 2   # the next child ran

    browser.switch_to.window(second)
    wait_state(browser, "paused", f"before '{MARKED}'")
    assert shown_tree(browser) == tree and shown_blackboard(browser) == board
    assert live_state(browser)[1] == stopped
    browser.find_element("id", "live-resume").click()   # either viewer steers
    result = run.join()
    assert result.succeeded and result.duration == pytest.approx(0.2, abs=0.021)

    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [(e["node"], e["status"]) for e in events if e["event"] == "forced"] == [(WAIT, "FAILURE")]
    for tab in (second, first):   # both pages are now the replay: the slider moves through the run
        browser.switch_to.window(tab)
        wait_state(browser, "ended")
        assert "the run has ended" in browser.find_element("id", "outcome").text
        assert shown_tree(browser)[MARKED]["status"] == "SUCCESS" and shown_blackboard(browser)["/phase"] == 3
        browser.execute_script("const s = document.getElementById('slider'); s.value = 0.1;"
                               "s.dispatchEvent(new Event('input'));")
        assert shown_tree(browser)[MARKED]["status"] == "RUNNING" and shown_blackboard(browser)["/phase"] == 2
        assert "forced FAILURE" in browser.find_element("css selector", "#events li.forced").text
        assert console_errors(browser) == []
    browser.switch_to.window(second)
    browser.close()
    browser.switch_to.window(first)


def test_a_pybullet_run_stands_still_at_a_breakpoint_steps_and_resumes(browser, tmp_path):
    from skilldsl.sim import PyBulletRobot

    task = compiled(tmp_path, PYBULLET_TASK)
    with PyBulletRobot("scenario1", seed=3) as robot:
        plain = LiveThread(task, LiveRun(RunController()).start(), robot=robot, trace=tmp_path / "plain.jsonl").join()
    live = LiveRun(RunController([Breakpoint(GRIPPER)]), wait=True).start()
    with PyBulletRobot("scenario1", seed=3) as robot:
        run = LiveThread(task, live, robot=robot, trace=tmp_path / "stepped.jsonl")
        browser.get(live.url)
        text = wait_state(browser, "paused", f"before '{GRIPPER}' (breakpoint)", timeout=60)
        at, steps = robot.time, robot.world.steps
        time.sleep(0.5)   # stopped: no physics step, the robot's clock stands still
        assert (robot.time, robot.world.steps) == (at, steps)
        assert text.endswith(f"at {at:.2f} s, tick {round(at * 50)}")
        wrist = browser.execute_script("return [document.getElementById('wrist').naturalWidth,"
                                       "document.getElementById('wrist-caption').textContent]")
        assert wrist[0] == 320 and "tags 1, 2" in wrist[1]
        overview = wait_for(lambda: browser.execute_script(
            "const f = document.getElementById('overview-figure'); const i = document.getElementById('overview');"
            "return !f.hidden && i.naturalWidth"), what="an overview still")
        assert overview == 512

        browser.find_element("id", "live-step").click()
        wait_state(browser, "paused", f"(stepped one tick) at {at + 0.02:.2f} s")
        assert robot.time == pytest.approx(at + 0.02)
        assert shown_tree(browser)[GRIPPER]["status"] == "RUNNING"
        browser.find_element("id", "live-finish").click()    # to the end of the running node
        wait_state(browser, "paused", f"after '{GRIPPER}' ('{GRIPPER}' ended (SUCCESS))", timeout=30)
        assert shown_tree(browser)[GRIPPER]["status"] == "SUCCESS"
        browser.find_element("id", "live-resume").click()
        result = run.join()
    assert result.succeeded
    wait_state(browser, "ended")

    def changes(name):
        events = [json.loads(line) for line in (tmp_path / name).read_text().splitlines()]
        return [(e["t"], e["node"], e["to"]) for e in events if e["event"] == "status"]

    assert changes("stepped.jsonl") == changes("plain.jsonl")   # stopping changed nothing about the run
    assert result.duration == plain.duration
    assert console_errors(browser) == []


def test_the_command_prints_a_loopback_url_with_a_token_and_refuses_any_other(browser, tmp_path):
    from websockets.exceptions import InvalidStatus
    from websockets.sync.client import connect

    path = tmp_path / "live.task"
    path.write_text(TASK)
    command = [sys.executable, "-m", "skilldsl.cli", "run", str(path), "--robot", "kinematic", "--live", "--live-wait"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = printed_url(process)
        base, token = url.split("?token=")
        for wrong in (base, f"{base}?token=", f"{base}?token={token[:-1]}", f"{base}?token={token}x",
                      f"{base}ws?token=nope", f"{base}nothing?token=nope"):
            with pytest.raises(urllib.error.HTTPError) as refused:
                urllib.request.urlopen(wrong, timeout=5)
            assert refused.value.code == 403 and refused.value.read() == b""
        with pytest.raises(InvalidStatus, match="403"):
            connect(f"ws://{base.removeprefix('http://')}ws?token=wrong", open_timeout=5)
        assert process.poll() is None   # nobody with the token has connected: the run still waits

        browser.get(url)
        wait_state(browser, "paused", f"before '{MARKED}' (breakpoint)")   # @break counts in a live run
        browser.find_element("id", "live-resume").click()
        out, err = process.communicate(timeout=30)
    finally:
        process.kill()
    assert process.returncode == 0, err
    assert "task live_fixture: SUCCESS" in out
    assert "the open pages keep it as a replay" in err
    wait_state(browser, "ended")
    assert console_errors(browser) == []


def test_a_campaign_page_counts_the_episodes_and_links_each_failure_to_its_recording(browser, tmp_path):
    from live_campaign import TASK as CAMPAIGN_TASK

    path = tmp_path / "live_campaign.task"
    path.write_text(CAMPAIGN_TASK)
    out = tmp_path / "out"
    code = (f"import sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); import live_campaign; "
            "sys.exit(live_campaign.main(sys.argv[1:]))")
    command = [sys.executable, "-c", code, "eval", str(path), "--trials", "4", "--out", str(out), "--no-progress",
               "--record-failures", "--live", "--live-wait"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = printed_url(process)
        browser.get(url)
        text, href = wait_for(lambda: browser.execute_script(   # the page is redrawn at every outcome: read at once
            "const a = document.querySelector('ol.failures li a'); return a && [a.parentElement.textContent, a.href]"),
            what="a failure's link")
        assert browser.execute_script("return document.body.dataset.state") == "running"
        assert text.startswith("episode 1, enc, seed 1: dropped it (seed 1)")
        browser.get(href)   # the recording's replay page, served while the campaign runs
        assert [row.get_attribute("data-path") for row in browser.find_elements("css selector", "#tree .node")] == [
            "main", "main/set x", "main/wait 0.2 s"]
        browser.get(url)
        wait_for(lambda: browser.execute_script("return document.body.dataset.state") == "finished",
                 what="the campaign's end")
        counts = browser.find_element("css selector", ".counts")
        assert (counts.get_attribute("data-done"), counts.get_attribute("data-succeeded")) == ("4", "2")
        assert [li.get_attribute("data-index") for li in browser.find_elements("css selector", "ol.failures li")] \
            == ["1", "3"]
        cells = [td.text for td in browser.find_elements("css selector", ".report td")]
        assert cells == ["4", "2"]
        stdout, stderr = process.communicate(timeout=30)
    finally:
        process.kill()
    assert process.returncode == 0, stderr
    assert "[replay.html]" in (out / "livefake.md").read_text()
    assert console_errors(browser) == []
