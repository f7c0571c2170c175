"""Ctrl-C and SIGTERM held back over a stretch that must not be cut (skilldsl.interrupts), and the model archive
read and written under it."""

import os
import signal
import zipfile

import numpy as np
import pytest

from skilldsl.files.archive import read_archive, write_archive
from skilldsl.interrupts import signals_deferred


class Stop(Exception):
    pass


@pytest.fixture
def sigterm_raises_stop():
    def handler(signum, frame):
        raise Stop()

    previous = signal.signal(signal.SIGTERM, handler)
    yield
    signal.signal(signal.SIGTERM, previous)


def test_a_signal_inside_the_block_acts_right_after_it(sigterm_raises_stop):
    done = []
    with pytest.raises(Stop):
        with signals_deferred():
            os.kill(os.getpid(), signal.SIGTERM)
            done.append("the block ran to its end")
    assert done == ["the block ran to its end"]
    with pytest.raises(Stop):             # the handler is back
        os.kill(os.getpid(), signal.SIGTERM)


def test_without_a_signal_the_block_runs_and_nothing_is_raised(sigterm_raises_stop):
    with signals_deferred():
        value = 1
    assert value == 1 and signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL


@pytest.mark.parametrize("mode", ["r", "w"])
def test_a_sigterm_as_a_zip_archive_opens_is_acted_on_once_it_is_closed(tmp_path, monkeypatch, sigterm_raises_stop,
                                                                       mode):
    path = tmp_path / "model.npz"
    write_archive(path, {"format": "test", "format_version": 1}, {"w": np.arange(3.0)})
    opened, closed = [], []
    original_init, original_close = zipfile.ZipFile.__init__, zipfile.ZipFile.close

    def init(self, file, *args, **kwargs):
        if (args[0] if args else kwargs.get("mode", "r")) == mode:
            os.kill(os.getpid(), signal.SIGTERM)     # arrives before the constructor has set anything
        original_init(self, file, *args, **kwargs)
        opened.append(self)

    def close(self):
        original_close(self)
        closed.append(self)

    monkeypatch.setattr(zipfile.ZipFile, "__init__", init)
    monkeypatch.setattr(zipfile.ZipFile, "close", close)
    with pytest.raises(Stop):
        if mode == "r":
            read_archive(path, "test", 1)
        else:
            write_archive(path, {"format": "test", "format_version": 1}, {"w": np.arange(4.0)})
    assert len(opened) == 1 and closed == opened
