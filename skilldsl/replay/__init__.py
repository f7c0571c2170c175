"""Runs people can watch: recording a run (:class:`RunRecorder`), and replaying it in one HTML page
(:func:`write_page`); :func:`read_trace` reads a run's trace back."""

from skilldsl.replay.page import build_page, write_page
from skilldsl.replay.recorder import RunRecorder
from skilldsl.replay.recording import Recording, RecordingError
from skilldsl.replay.trace import Trace, read_trace

__all__ = ["Recording", "RecordingError", "RunRecorder", "Trace", "build_page", "read_trace", "write_page"]
