"""One self-contained HTML file that replays a run: no network, every asset inline.

The page (``assets/replay.html``, ``replay.css``, ``replay.js``: plain JS, no build step) gets the run as
one JSON document: the trace's events, the tree's outline, the robot's time series, the wrist images as
data URIs (scaled to :data:`WRIST_WIDTH`), and the overview video as a data URI of its MP4. Node colours
by status are in ``replay.js`` (``COLOURS``); the slider sets the time, the video drives it while playing.
"""

from __future__ import annotations

import base64
import json
from importlib import resources
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from skilldsl.files.inputs import problem, read_regular_file
from skilldsl.files.limits import MAX_IMAGE_BYTES, MAX_VIDEO_BYTES
from skilldsl.files.outputs import write_atomic
from skilldsl.replay.recording import MANIFEST, Recording, RecordingError
from skilldsl.replay.series import load_series
from skilldsl.replay.trace import Trace, read_trace

#: width [px] of the wrist images in the page (the recording keeps them full size)
WRIST_WIDTH = 320
#: the series keeps at most this many samples in the page (every n-th tick of a long run)
MAX_SAMPLES = 4000


def load_source(source: str | Path) -> tuple[Trace, Recording | None]:
    """A recording folder or a bare trace file -> its trace and recording (None for a bare trace)."""
    source = Path(source)
    if source.is_dir():
        recording = Recording.load(source)
        return read_trace(recording.trace), recording
    if not source.exists():
        raise RecordingError("no such recording folder or trace file", str(source))
    if source.name == MANIFEST:
        return load_source(source.parent)
    return read_trace(source), None


def replay_data(trace: Trace, recording: Recording | None = None) -> dict[str, Any]:
    """Everything the page shows, as one JSON-able dict (the video excepted: it goes in the markup)."""
    start, summary = trace.start, trace.summary
    duration = summary.get("duration", max((e.get("t", 0.0) for e in trace.events), default=0.0))
    outcome = outcome_text(summary)
    series = load_series(recording.series) if recording is not None and recording.series else None
    return {
        "title": f"{start.get('task', 'run')} on {start.get('robot', 'a robot')}, seed {start.get('seed', '-')}",
        "outcome": outcome,
        "duration": float(duration),
        "outline": trace.outline(),
        "events": trace.events,
        "series": _thinned(series) if series else None,
        "wrist": _wrist_images(recording) if recording is not None else [],
        "overview": [],
    }


def outcome_text(summary: dict[str, Any]) -> str:
    """How a run ended, from its trace's summary event ("did not finish" without one)."""
    if not summary:
        return "did not finish"
    text = f"{summary['status']} after {summary['duration']:.2f} s"
    return text + (f" ({summary['reason']})" if summary.get("reason") else "")


def build_page(source: str | Path) -> str:
    """The replay page of a recording folder or trace file, as HTML text."""
    trace, recording = load_source(source)
    data = replay_data(trace, recording)
    video = recording.video if recording is not None else None
    markup = ""
    if video is not None:
        encoded = base64.b64encode(_read(video, MAX_VIDEO_BYTES, "the recording's video")).decode("ascii")
        markup = (f'<video id="video" muted playsinline preload="auto" '
                  f'src="data:video/mp4;base64,{encoded}"></video>')
    return render_page(data, markup)


def render_page(data: dict[str, Any], video_markup: str = "") -> str:
    """The page around ``data`` (:func:`replay_data`'s shape; with a ``live`` entry the page connects to the live
    run's server, :mod:`skilldsl.live`) and the markup of its video, if any."""
    assets = resources.files("skilldsl.replay") / "assets"
    page = (assets / "replay.html").read_text(encoding="utf-8")
    replacements = {
        "__TITLE__": _escape(data["title"]),
        "__CSS__": (assets / "replay.css").read_text(encoding="utf-8"),
        "__VIDEO__": video_markup,
        "__DATA__": json.dumps(data, separators=(",", ":")).replace("</", "<\\/"),
        "__JS__": (assets / "replay.js").read_text(encoding="utf-8"),
    }
    for token, text in replacements.items():
        page = page.replace(token, text, 1)
    return page


def write_page(source: str | Path, output: str | Path) -> Path:
    """Write the replay page of ``source`` to ``output``; returns the path written."""
    output = Path(output)
    write_atomic(output, build_page(source))
    return output


def _thinned(series: dict[str, list[float]]) -> dict[str, list[float]]:
    step = max(1, -(-len(series["t"]) // MAX_SAMPLES))
    return {name: values[::step] for name, values in series.items()}


def _wrist_images(recording: Recording) -> list[dict[str, Any]]:
    images = []
    for entry in recording.wrist:
        data = _read(recording.folder / entry["file"], MAX_IMAGE_BYTES, "wrist image")
        image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
        source = jpeg_data_uri(image, WRIST_WIDTH) if image is not None else None
        if source is not None:
            images.append({"t": entry["t"], "markers": entry["markers"], "src": source})
    return images


def jpeg_data_uri(bgr: np.ndarray, width: int | None = None, quality: int = 80) -> str | None:
    """A BGR image (H, W, 3) as a ``data:image/jpeg`` URI, scaled to ``width`` [px] (None: as it is)."""
    if width is not None and bgr.shape[1] != width:
        height = round(bgr.shape[0] * width / bgr.shape[1])
        bgr = cv2.resize(bgr, (width, height), interpolation=cv2.INTER_AREA)
    ok, jpeg = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, quality])
    return "data:image/jpeg;base64," + base64.b64encode(jpeg.tobytes()).decode("ascii") if ok else None


def _read(path: Path, max_bytes: int, what: str) -> bytes:
    try:
        return read_regular_file(path, max_bytes)
    except OSError as error:
        raise RecordingError(problem(error, what), str(path)) from None


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
