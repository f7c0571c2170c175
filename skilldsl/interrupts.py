"""Ctrl-C and SIGTERM held back over a short stretch that must not be cut in the middle.

Python raises an interruption between any two bytecodes, also inside a library call that cannot be resumed:
the xArm SDK's bare ``except:`` would swallow it (:mod:`skilldsl.xarm.sdk`), and a ``zipfile.ZipFile`` cut
short in its constructor leaves an object whose ``__del__`` prints a traceback at exit
(:mod:`skilldsl.files.archive`). :func:`signals_deferred` holds both signals while its block runs and acts
on the first that came as soon as the block ends, so the run is interrupted right after it.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading

_DEFERRED = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def signals_deferred():
    """Hold SIGINT and SIGTERM while the block runs (in the main thread), then act on the first that came: call
    its handler, or deliver it again under the default action. A signal whose handler was not installed from
    Python is left as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending = []
    previous = {signum: signal.getsignal(signum) for signum in _DEFERRED}
    previous = {signum: handler for signum, handler in previous.items() if handler is not None}
    for signum in previous:
        signal.signal(signum, lambda signum, frame: pending.append((signum, frame)))
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        if pending:
            signum, frame = pending[0]
            handler = previous[signum]
            if callable(handler):
                handler(signum, frame)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), signum)
