"""robomimic HDF5 files: ``data/demo_N`` groups of ``obs/*`` datasets, one row per control step.

A robomimic file (robomimic/utils/dataset.py; docs/datasets.md) holds ``data`` with ``env_args`` (JSON: the
environment and its ``control_freq``) and one group per demonstration, ``data/demo_0`` ... with a
``num_samples`` attribute, ``actions`` and ``obs/<key>`` datasets (robosuite's ``robot0_eef_pos`` [m],
``robot0_eef_quat`` (x, y, z, w), ``robot0_gripper_qpos`` (the two finger joints [m])). Samples carry no times:
sample ``i`` is at ``i / fps``, ``fps`` from the mapping, else ``env_args``' ``control_freq``, else 20 Hz.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from skilldsl.datasets.extra import require
from skilldsl.datasets.mapping import Episode, FieldRef, Mapping
from skilldsl.errors import UserError

DEFAULT_FPS = 20.0
DEMO = re.compile(r"demo_(\d+)")


def read_episodes(path, mapping: Mapping) -> tuple[list[Episode], Mapping]:
    """The demonstrations of the robomimic file ``path``, and ``mapping`` completed by robosuite's defaults."""
    h5py = require("h5py")
    path = Path(path)
    try:
        handle = h5py.File(path, "r")
    except FileNotFoundError:
        raise UserError("robomimic file not found", str(path)) from None
    except OSError as error:
        raise UserError(f"not an HDF5 file: {error}", str(path)) from None
    with handle:
        if "data" not in handle:
            raise UserError("not a robomimic file: no 'data' group", str(path))
        data = handle["data"]
        mapping = mapping.with_defaults(
            position=FieldRef.parse("obs/robot0_eef_pos", "robosuite"),
            orientation=FieldRef.parse("obs/robot0_eef_quat", "robosuite"),
            gripper=FieldRef.parse("obs/robot0_gripper_qpos[0]", "robosuite"),
            gripper_range=(0.0, 0.04), fps=_control_freq(data))
        names = sorted((n for n in data if DEMO.fullmatch(n)), key=lambda n: int(DEMO.fullmatch(n)[1]))
        if not names:
            raise UserError("the file's 'data' group has no demo_N groups", str(path))
        wanted = [ref for ref in (mapping.position, mapping.orientation, mapping.gripper, mapping.time) if ref]
        episodes = []
        for name in names:
            group = data[name]
            fields = {}
            for ref in wanted:
                if ref.name not in group:
                    raise UserError(f"data/{name} has no dataset {ref.name!r} (from {ref.text!r}; it has: "
                                    f"{', '.join(_datasets(group))})", str(path))
                values = np.asarray(group[ref.name][()], dtype=float)
                fields[ref.name] = values.reshape(len(values), -1)
            n = len(next(iter(fields.values())))
            if any(len(v) != n for v in fields.values()):
                raise UserError(f"data/{name}: the mapped datasets have different lengths "
                                f"({', '.join(f'{k}: {len(v)}' for k, v in fields.items())})", str(path))
            t = mapping.time.take(fields[mapping.time.name])[:, 0] if mapping.time else np.arange(n) / mapping.fps
            episodes.append(Episode(name, t, fields, str(path)))
    return episodes, mapping


def _control_freq(data) -> float:
    try:
        env = json.loads(data.attrs.get("env_args", "{}"))
        return float(env.get("env_kwargs", {}).get("control_freq", DEFAULT_FPS))
    except (TypeError, ValueError):
        return DEFAULT_FPS


def _datasets(group, prefix: str = "") -> list[str]:
    out = []
    for key, item in group.items():
        if hasattr(item, "keys"):
            out += _datasets(item, f"{prefix}{key}/")
        else:
            out.append(prefix + key)
    return out
