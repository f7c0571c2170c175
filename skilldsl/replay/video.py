"""MP4 files that browsers play: H.264 (yuv420p) written by the ffmpeg that ``imageio-ffmpeg`` ships.

OpenCV's own writer only offers MPEG-4 part 2 (which Chromium does not play) or a VP9 encoder too slow to
keep up with a recording (about 150 ms a frame); libx264's ``veryfast`` preset takes about 10 ms.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


class Mp4Writer:
    """Appends RGB frames (H, W, 3) uint8 of one size to an MP4 at ``fps`` frames per second."""

    def __init__(self, path: str | Path, fps: float, size: tuple[int, int]) -> None:
        import imageio_ffmpeg

        self.path = Path(path)
        self.fps = float(fps)
        self.size = size
        self.frames = 0
        self._writer = imageio_ffmpeg.write_frames(
            str(self.path), size, fps=self.fps, codec="libx264", pix_fmt_out="yuv420p", macro_block_size=2,
            output_params=["-preset", "veryfast", "-movflags", "+faststart"], ffmpeg_log_level="error")
        self._writer.send(None)

    def write(self, rgb: np.ndarray) -> None:
        height, width = rgb.shape[:2]
        if (width, height) != tuple(self.size):
            raise ValueError(f"frame of {width}x{height} px in a video of {self.size[0]}x{self.size[1]} px")
        self._writer.send(np.ascontiguousarray(rgb, dtype=np.uint8))
        self.frames += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
