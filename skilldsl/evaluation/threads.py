"""One thread per episode: the native thread pools (BLAS, OpenMP, torch, OpenCV) pinned while an episode runs.

A dense solve or a matrix product sums in another order with another thread count, and a simulated episode
amplifies the last-bit difference into another outcome. So every episode runs single-threaded, wherever it
runs -- in this process, a pool worker or a Ray worker, on any machine -- and its outcome depends on its
spec only. (Campaigns get their parallelism from running many episodes at once.) A library first loaded
during an episode keeps its single thread afterwards.

>>> from threadpoolctl import threadpool_info
>>> with one_thread():
...     all(pool["num_threads"] == 1 for pool in threadpool_info())
True
"""

from __future__ import annotations

import contextlib
import os
import sys

#: read by OpenBLAS, MKL and OpenMP when they are loaded: covers libraries first imported inside an episode
THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


@contextlib.contextmanager
def one_thread():
    """Run the body with every native thread pool at one thread; the previous settings come back after."""
    import cv2  # its thread pool (marker detection) is one threadpoolctl does not see
    import numpy  # noqa: F401 - its BLAS must be loaded to be limited
    from threadpoolctl import threadpool_limits

    saved_env = {name: os.environ.get(name) for name in THREAD_ENV}
    os.environ.update({name: "1" for name in THREAD_ENV})
    torch = sys.modules.get("torch")
    saved_torch = torch.get_num_threads() if torch is not None else None
    saved_cv2 = cv2.getNumThreads()
    try:
        with threadpool_limits(limits=1):
            if torch is not None:
                torch.set_num_threads(1)
            cv2.setNumThreads(1)
            yield
    finally:
        cv2.setNumThreads(saved_cv2)
        if torch is not None:
            torch.set_num_threads(saved_torch)
        for name, value in saved_env.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
