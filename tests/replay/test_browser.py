"""The replay page in a real browser (headless Chromium through selenium): the tree's colours, the
blackboard and the messages follow the slider as the trace says, the events move the slider, the video
plays and drives it, and the console stays free of errors.

Chromium and its driver: tests/headless_chromium.py.
"""

import json

import headless_chromium
import pytest

from skilldsl.replay import read_trace, write_page

headless_chromium.require()

#: the page's colours by status (skilldsl/replay/assets/replay.js), as the browser computes them
COLOURS = {"SUCCESS": "rgb(165, 214, 167)", "FAILURE": "rgb(239, 154, 154)", "RUNNING": "rgb(255, 224, 130)",
           "INVALID": "rgb(238, 238, 238)"}


@pytest.fixture(scope="module")
def browser():
    driver = headless_chromium.start()
    yield driver
    driver.quit()


def open_page(browser, source, tmp_path):
    page = write_page(source, tmp_path / "replay.html")
    browser.get(page.resolve().as_uri())
    browser.get_log("browser")  # start each test with an empty console
    return page


def state_in_trace(events, t):
    """Status, latest message and blackboard after every event at or before ``t``."""
    status, message, blackboard = {}, {}, {}
    for event in events:
        if event["t"] > t + 1e-9:
            break
        if event["event"] == "status":
            status[event["node"]], message[event["node"]] = event["to"], event.get("message", "")
        elif event["event"] == "feedback":
            message[event["node"]] = event["message"]
        elif event["event"] == "blackboard":
            blackboard[event["key"]] = event["value"]
    return status, message, blackboard


def move_slider(browser, t):
    browser.execute_script("const s = document.getElementById('slider'); s.value = arguments[0];"
                           "s.dispatchEvent(new Event('input'));", t)


def shown_tree(browser):
    return browser.execute_script("""
        return [...document.querySelectorAll('#tree .node')].map(row => [row.dataset.path, row.dataset.status,
            getComputedStyle(row.querySelector('.label')).backgroundColor, row.querySelector('.message').textContent]);
    """)


def shown_blackboard(browser):
    rows = browser.execute_script("""
        return [...document.querySelectorAll('#blackboard tbody tr')].map(
            row => [row.dataset.key, row.querySelector('.value').textContent]);""")
    return {key: json.loads(value) for key, value in rows}


def console_errors(browser):
    return [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]


@pytest.mark.parametrize("t", [0.75, 1.5])
def test_tree_colours_messages_and_blackboard_follow_the_slider(browser, kinematic_recording, tmp_path, t):
    events = read_trace(kinematic_recording / "trace.jsonl").events
    open_page(browser, kinematic_recording, tmp_path)
    move_slider(browser, t)
    status, message, blackboard = state_in_trace(events, t)
    shown = shown_tree(browser)
    assert len(shown) == 11
    for path, shown_status, colour, shown_message in shown:
        expected = status.get(path, "INVALID")
        assert (path, shown_status, colour) == (path, expected, COLOURS[expected])
        assert shown_message == message.get(path, "")
    assert shown_blackboard(browser) == blackboard
    # the two times differ where it matters: the timeout runs at 0.75 s and has failed by 1.5 s
    assert status["main/try/timeout 0.3 s"] == ("RUNNING" if t < 0.9 else "FAILURE")
    assert blackboard["/phase"] == (1 if t < 0.9 else 2)
    assert console_errors(browser) == []


def test_clicking_an_event_moves_the_slider_to_it(browser, kinematic_recording, tmp_path):
    open_page(browser, kinematic_recording, tmp_path)
    halted = browser.find_element("css selector", "#events li.halted")
    assert "wait 1 s halted" in halted.text
    halted.click()
    assert float(browser.find_element("id", "slider").get_attribute("value")) == pytest.approx(0.9)
    rows = {path: status for path, status, _, _ in shown_tree(browser)}
    assert rows["main/try/timeout 0.3 s/wait 1 s"] == "INVALID" and rows["main/try/timeout 0.3 s"] == "FAILURE"
    assert console_errors(browser) == []


def test_the_video_plays_and_drives_the_slider(browser, pybullet_recording, tmp_path):
    from selenium.webdriver.support.ui import WebDriverWait

    open_page(browser, pybullet_recording, tmp_path)
    browser.find_element("id", "play").click()
    WebDriverWait(browser, 10).until(
        lambda b: b.execute_script("return document.getElementById('video').currentTime") > 0.5)
    video = browser.execute_script("""
        const v = document.getElementById('video');
        return {ready: v.readyState, error: v.error && v.error.code, width: v.videoWidth, time: v.currentTime,
                slider: parseFloat(document.getElementById('slider').value)};""")
    assert video["error"] is None and video["ready"] >= 2 and video["width"] == 512
    assert video["slider"] == pytest.approx(video["time"], abs=0.25)
    wrist = browser.execute_script("return document.getElementById('wrist').naturalWidth")
    assert wrist == 320
    assert console_errors(browser) == []
