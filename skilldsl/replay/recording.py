"""The folder a recorded run lives in, and reading it back.

    DIR/recording.json   what is there: the video's rate and size, the wrist images' index
    DIR/trace.jsonl      the runtime's trace (see :mod:`skilldsl.runtime.loop`)
    DIR/series.json      TCP pose, gripper and wrench at 25 Hz of robot time (see :mod:`skilldsl.replay.series`)
    DIR/overview.mp4     the fixed overview camera (simulated cells only)
    DIR/wrist/NNNN.jpg   the wrist camera at each observation, tags drawn (simulated cells only)
    DIR/replay.html      the replay page, once ``skilldsl view DIR`` has written it
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skilldsl.errors import UserError
from skilldsl.files.inputs import problem, read_text_file
from skilldsl.files.limits import MAX_MANIFEST_BYTES

MANIFEST = "recording.json"
TRACE = "trace.jsonl"
SERIES = "series.json"
VIDEO = "overview.mp4"
WRIST = "wrist"
PAGE = "replay.html"


class RecordingError(UserError):
    """A folder that is not a recording, or that cannot hold a new one."""


def prepare_folder(folder: str | Path) -> Path:
    """``folder`` ready for a new recording: created, or empty, or holding an earlier recording (replaced);
    a folder with anything else in it is refused, so nothing of the user's is overwritten."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise RecordingError("exists and is not a folder", str(folder))
    if folder.is_dir() and any(folder.iterdir()) and not (folder / MANIFEST).is_file():
        raise RecordingError("not empty and holds no recording; give a new or empty folder", str(folder))
    if (folder / MANIFEST).is_file():
        for name in (MANIFEST, TRACE, SERIES, VIDEO, PAGE):
            (folder / name).unlink(missing_ok=True)
        for image in (folder / WRIST).glob("*.jpg"):
            image.unlink()
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@dataclass
class Recording:
    """A recorded run: where its files are and what the manifest says about them."""

    folder: Path
    manifest: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def load(cls, folder: str | Path) -> Recording:
        folder = Path(folder)
        path = folder / MANIFEST
        try:
            manifest = json.loads(read_text_file(path, MAX_MANIFEST_BYTES))
        except FileNotFoundError:
            raise RecordingError(f"holds no recording (no {MANIFEST}); record one with "
                                 "`skilldsl run TASK --record DIR`", str(folder)) from None
        except OSError as error:
            raise RecordingError(problem(error, "the recording's manifest"), str(path)) from None
        except ValueError as error:
            raise RecordingError(f"cannot read the recording's manifest: {error}", str(path)) from None
        return cls(folder, manifest)

    @property
    def trace(self) -> Path:
        return self.folder / self.manifest.get("trace", TRACE)

    @property
    def series(self) -> Path | None:
        name = self.manifest.get("series")
        return self.folder / name if name and (self.folder / name).is_file() else None

    @property
    def video(self) -> Path | None:
        video = self.manifest.get("video")
        return self.folder / video["file"] if video and (self.folder / video["file"]).is_file() else None

    @property
    def wrist(self) -> list[dict[str, Any]]:
        """Index of the wrist images: ``{"t": run time [s], "file": path in the folder, "markers": [ids]}``."""
        return [entry for entry in self.manifest.get("wrist", []) if (self.folder / entry["file"]).is_file()]
