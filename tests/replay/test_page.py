"""The replay page as a file: self-contained (no network, assets inline) and carrying the run's data."""

import json
import re

from skilldsl.replay import build_page, read_trace
from skilldsl.replay.page import replay_data


def embedded_data(html: str) -> dict:
    match = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', html, re.S)
    return json.loads(match.group(1))


def test_the_page_needs_nothing_from_outside(pybullet_recording):
    html = build_page(pybullet_recording)
    # every src and href is inline data; no stylesheet, script or font is fetched
    for url in re.findall(r'(?:src|href)="([^"]*)"', html):
        assert url.startswith("data:"), url
    assert "<script src" not in html and "@import" not in html and "url(" not in html
    assert '<video id="video"' in html and 'src="data:video/mp4;base64,' in html


def test_the_page_carries_the_trace_the_series_and_the_wrist_images(pybullet_recording):
    data = embedded_data(build_page(pybullet_recording))
    trace = read_trace(pybullet_recording / "trace.jsonl")
    assert data["events"] == trace.events
    assert data["duration"] == trace.summary["duration"]
    assert [n["node"] for n in data["outline"]] == [n["node"] for n in trace.outline()]
    assert len(data["series"]["t"]) == (trace.summary["ticks"] + 1) // 2  # 25 Hz of a 50 Hz tick
    assert len(data["wrist"]) == 1 and data["wrist"][0]["src"].startswith("data:image/jpeg;base64,")


def test_a_bare_trace_makes_a_page_without_video_or_plots(kinematic_recording):
    html = build_page(kinematic_recording / "trace.jsonl")
    assert "<video" not in html
    data = embedded_data(html)
    assert data["series"] is None and data["wrist"] == []


def test_text_in_the_trace_cannot_end_the_script(kinematic_recording, tmp_path):
    trace = read_trace(kinematic_recording / "trace.jsonl")
    trace.events[1]["message"] = "</script><script>alert(1)</script>"
    lines = [json.dumps(e) for e in trace.events]
    (tmp_path / "t.jsonl").write_text("\n".join(lines) + "\n")
    html = build_page(tmp_path / "t.jsonl")
    assert html.count("</script>") == 2  # the data's and the code's
    assert embedded_data(html)["events"][1]["message"] == "</script><script>alert(1)</script>"
    assert replay_data(read_trace(tmp_path / "t.jsonl"))["events"] == embedded_data(html)["events"]
