"""The sizes skilldsl accepts for motions, demonstrations and encoders, in one place.

Inputs beyond them (a per-call ``dt = 1e-7 s``, ``duration = 1e7 s``, ``n_basis = 100000000``, a
demonstration spanning days) would need gigabytes or hours; they are refused with a clear message before
anything is allocated. The bounds are generous for robot skills: a motion of an hour sampled at 10 kHz.
"""

from __future__ import annotations

#: longest integer in any input file [digits]: beyond 64-bit integers a number is a typo (thousands of digits end
#: in Python's integer-conversion limit, hundreds overflow a float)
MAX_INTEGER_DIGITS = 18
#: sampling period of a generated or resampled motion [s], and its default
MIN_DT, MAX_DT = 1e-4, 1.0
DEFAULT_DT = 0.02
#: duration of a generated motion [s]
MAX_DURATION = 3600.0
#: samples of one motion (duration / dt)
MAX_SAMPLES = 1_000_000
#: time spanned by one demonstration [s]: enough samples to learn from at the coarsest dt, at most an hour
MIN_DEMO_SPAN, MAX_DEMO_SPAN = 1e-3, 3600.0
#: rows of one demonstration file
MAX_DEMO_ROWS = 1_000_000
#: counts in encoder hyperparameters (basis functions, mixture components, layer widths, iterations)
MAX_BASIS_FUNCTIONS = 10_000
MAX_COMPONENTS = 200
MAX_LAYER_WIDTH = 4096
MAX_ITERATIONS = 1_000_000


def check_sampling(duration: float | None, dt: float) -> None:
    """Raise ValueError unless ``dt`` and ``duration`` [s] are a motion skilldsl generates."""
    if not MIN_DT <= dt <= MAX_DT:
        raise ValueError(f"dt must be between {MIN_DT:g} and {MAX_DT:g} s, got {dt:g}")
    if duration is not None:
        if not 0 < duration <= MAX_DURATION:
            raise ValueError(f"duration must be positive and at most {MAX_DURATION:g} s, got {duration:g}")
        if duration / dt > MAX_SAMPLES:
            raise ValueError(f"duration {duration:g} s at dt {dt:g} s is {duration / dt:.0f} samples "
                             f"(at most {MAX_SAMPLES})")


#: one image file a camera source or a calibration reads [bytes]: a 40-megapixel PNG
MAX_IMAGE_BYTES = 200_000_000
