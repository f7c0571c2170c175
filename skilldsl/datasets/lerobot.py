"""LeRobot datasets (v2.x and v3.0 read, v3.0 written): parquet frames plus ``meta/info.json``.

The layout LeRobot's ``LeRobotDatasetMetadata`` and ``DatasetReader`` read (lerobot/datasets/utils.py,
io_utils.py, dataset_metadata.py of huggingface/lerobot; docs/datasets.md)::

    meta/info.json                              codebase_version, fps, features (dtype, shape, names), totals,
                                                data_path, splits
    meta/stats.json                             per feature: min, max, mean, std, count, q01 .. q99
    meta/tasks.parquet                          task_index, indexed by the task's text
    meta/episodes/chunk-000/file-000.parquet    per episode: episode_index, tasks, length, data/chunk_index,
                                                data/file_index, dataset_from_index, dataset_to_index, stats/...
    data/chunk-000/file-000.parquet             per frame: the features, one row group per episode

:func:`read_episodes` checks the metadata before the data (a mapped field that is not a feature, or has too few
components, is an error at its line of ``info.json``) and reads every ``data/**/*.parquet`` file, so v2.x
(one file per episode) and v3.0 (episodes concatenated) datasets read alike. :func:`write_dataset` writes a
skill's demonstrations as ``observation.state`` = (x, y, z, qx, qy, qz, qw, gripper) of the TCP in the base
frame (metres) and ``action`` = the next state (what the arm is sent), resampled to ``fps``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from skilldsl.datasets.extra import require
from skilldsl.datasets.mapping import Episode, Mapping
from skilldsl.demos.preprocess import hemisphere_continuity, resample
from skilldsl.demos.trajectory import Trajectory
from skilldsl.errors import UserError

CODEBASE_VERSION = "v3.0"
INFO_PATH = "meta/info.json"
STATS_PATH = "meta/stats.json"
TASKS_PATH = "meta/tasks.parquet"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
STATE_NAMES = ["x", "y", "z", "qx", "qy", "qz", "qw", "gripper"]
INDEX_FEATURES = ("timestamp", "frame_index", "episode_index", "index", "task_index")
QUANTILES = {"q01": 0.01, "q10": 0.10, "q50": 0.50, "q90": 0.90, "q99": 0.99}


# ------------------------------------------------------------------------------------------------- reading

def read_info(root: Path) -> tuple[dict, str]:
    """``meta/info.json`` of the dataset at ``root`` and its text (for line numbers)."""
    path = root / INFO_PATH
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"not a LeRobot dataset: no {INFO_PATH}", str(root)) from None
    try:
        info = json.loads(text)
    except json.JSONDecodeError as error:
        raise UserError(f"not valid JSON: {error.msg}", str(path), error.lineno, error.colno) from None
    for key in ("codebase_version", "fps", "features"):
        if key not in info:
            raise UserError(f"'{key}' is missing (a LeRobot dataset's info.json has it)", str(path), 1)
    if not str(info["codebase_version"]).startswith(("v2", "v3")):
        raise UserError(f"codebase_version {info['codebase_version']!r}: only LeRobot v2.x and v3.0 datasets are "
                        "read", str(path), _line_of(text, '"codebase_version"'))
    return info, text


def default_mapping(mapping: Mapping, info: dict) -> Mapping:
    """The mapping of a dataset skilldsl wrote (``observation.state`` named x .. gripper); the time from the
    ``timestamp`` feature."""
    state = info["features"].get("observation.state", {})
    defaults = {"time": _ref("timestamp") if "timestamp" in info["features"] else None, "fps": float(info["fps"])}
    if state.get("names") == STATE_NAMES:
        defaults |= {"position": _ref("observation.state[0:3]"), "orientation": _ref("observation.state[3:7]"),
                     "gripper": _ref("observation.state[7]")}
    return mapping.with_defaults(**defaults)


def read_episodes(root, mapping: Mapping) -> tuple[list[Episode], Mapping]:
    """The episodes of the dataset at ``root`` with the fields ``mapping`` names, and the mapping completed by
    the dataset's defaults."""
    root = Path(root)
    info, text = read_info(root)
    mapping = default_mapping(mapping, info)
    features = info["features"]
    wanted = _check_fields(mapping, features, str(root / INFO_PATH), text)
    pq = require("pyarrow.parquet")
    files = sorted((root / "data").glob("**/*.parquet"))
    if not files:
        raise UserError("the dataset has no data/**/*.parquet files", str(root))
    columns: dict[str, list] = {name: [] for name in (*wanted, "episode_index", "frame_index")}
    for file in files:
        table = pq.read_table(file)
        for name in columns:
            if name not in table.column_names:
                raise UserError(f"column {name!r} is missing (meta/info.json lists it as a feature)", str(file))
            columns[name].append(_as_array(table.column(name)))
    data = {name: np.concatenate(parts) for name, parts in columns.items()}
    episodes = []
    for index in np.unique(data["episode_index"]):
        rows = np.nonzero(data["episode_index"] == index)[0]
        rows = rows[np.argsort(data["frame_index"][rows], kind="stable")]
        fields = {name: data[name][rows].reshape(len(rows), -1) for name in wanted}
        if mapping.time is not None and mapping.time.name in fields:
            t = mapping.time.take(fields[mapping.time.name])[:, 0]
        else:
            t = data["frame_index"][rows] / float(info["fps"])
        episodes.append(Episode(f"{int(index)}", np.asarray(t, dtype=float), fields, str(root)))
    return episodes, mapping


def _check_fields(mapping: Mapping, features: dict, path: str, text: str) -> list[str]:
    wanted = []
    for setting in ("position", "orientation", "gripper", "time"):
        ref = getattr(mapping, setting)
        if ref is None:
            continue
        if ref.name not in features:
            raise UserError(f"{setting} {ref.text!r} ({mapping.origin(setting)}): the dataset has no feature "
                            f"{ref.name!r} (its features: {', '.join(features)})", path, _line_of(text, '"features"'))
        shape = features[ref.name].get("shape") or [1]
        width = int(np.prod(shape))
        taken = len(range(width)[ref.start:ref.stop])
        need = {"position": 3, "orientation": 3 if mapping.orientation_format == "rotvec" else 4}.get(setting, 1)
        if taken != need:
            raise UserError(f"{setting} {ref.text!r} ({mapping.origin(setting)}) takes {taken} of the {width} "
                            f"components of feature {ref.name!r} (shape {list(shape)}); {setting} needs {need}",
                            path, _line_of(text, f'"{ref.name}"'))
        wanted.append(ref.name)
    return list(dict.fromkeys(wanted))


def _as_array(column) -> np.ndarray:
    """A parquet column (numbers, or fixed or variable lists of numbers) as an (N, k) or (N,) float array."""
    values = column.combine_chunks()
    if hasattr(values, "flatten") and hasattr(values.type, "value_type"):
        flat = np.asarray(values.flatten().to_numpy(zero_copy_only=False), dtype=float)
        return flat.reshape(len(values), -1) if len(values) else flat.reshape(0, 1)
    return np.asarray(values.to_numpy(zero_copy_only=False), dtype=float)


def _line_of(text: str, needle: str) -> int | None:
    index = text.find(needle)
    return text.count("\n", 0, index) + 1 if index >= 0 else None


def _ref(text: str):
    from skilldsl.datasets.mapping import FieldRef

    return FieldRef.parse(text, "the format's default")


# ------------------------------------------------------------------------------------------------- writing

def write_dataset(folder, episodes: list[tuple[str, Trajectory]], fps: int = 50, robot_type: str = "xarm6") -> dict:
    """Write ``episodes`` ((task text, trajectory) pairs) as a LeRobot v3.0 dataset into the new or empty
    ``folder``; its info.json as a dict."""
    pa = require("pyarrow")
    pq = require("pyarrow.parquet")
    folder = Path(folder)
    tasks = list(dict.fromkeys(task for task, _ in episodes))
    frames, spans = _frames(episodes, tasks, fps)
    data = folder / DATA_PATH.format(chunk_index=0, file_index=0)
    data.parent.mkdir(parents=True, exist_ok=True)
    table = pa.table({
        "observation.state": _fixed_list(pa, frames["observation.state"]),
        "action": _fixed_list(pa, frames["action"]),
        "timestamp": pa.array(frames["timestamp"], pa.float32()),
        **{name: pa.array(frames[name], pa.int64()) for name in INDEX_FEATURES[1:]},
    })
    with pq.ParquetWriter(str(data), table.schema, compression="snappy") as writer:
        for start, stop in spans:                       # one row group per episode, as LeRobot's writer does
            writer.write_table(table.slice(start, stop - start))
    features = _features()
    stats = {name: _stats(np.asarray(frames[name]).reshape(len(frames["index"]), -1))
             for name in features}
    _write_episodes(pa, pq, folder, episodes, tasks, frames, spans)
    _write_tasks(pa, pq, folder, tasks)
    info = {"codebase_version": CODEBASE_VERSION, "robot_type": robot_type, "total_episodes": len(episodes),
            "total_frames": len(frames["index"]), "total_tasks": len(tasks), "chunks_size": 1000,
            "data_files_size_in_mb": 100, "video_files_size_in_mb": 200, "fps": int(fps),
            "splits": {"train": f"0:{len(episodes)}"}, "data_path": DATA_PATH, "video_path": None,
            "features": features}
    (folder / STATS_PATH).write_text(json.dumps(stats, indent=2), encoding="utf-8")
    (folder / INFO_PATH).write_text(json.dumps(info, indent=4), encoding="utf-8")
    return info


def _frames(episodes, tasks: list[str], fps: int) -> tuple[dict[str, list], list[tuple[int, int]]]:
    frames: dict[str, list] = {"observation.state": [], "action": [], **{name: [] for name in INDEX_FEATURES}}
    spans, index = [], 0
    for number, (task, trajectory) in enumerate(episodes):
        demo = hemisphere_continuity(resample(trajectory.with_time_offset(0.0), 1.0 / fps))
        state = np.column_stack([demo.position, demo.quaternion, demo.gripper])
        n = len(state)
        frames["observation.state"].append(state)
        frames["action"].append(np.vstack([state[1:], state[-1:]]))
        frames["timestamp"] += (np.arange(n) / fps).tolist()
        frames["frame_index"] += list(range(n))
        frames["episode_index"] += [number] * n
        frames["index"] += list(range(index, index + n))
        frames["task_index"] += [tasks.index(task)] * n
        spans.append((index, index + n))
        index += n
    frames["observation.state"] = np.vstack(frames["observation.state"])
    frames["action"] = np.vstack(frames["action"])
    return frames, spans


def _fixed_list(pa, values: np.ndarray):
    flat = pa.array(np.asarray(values, dtype=np.float32).reshape(-1), pa.float32())
    return pa.FixedSizeListArray.from_arrays(flat, values.shape[1])


def _features() -> dict:
    state = {"dtype": "float32", "shape": [len(STATE_NAMES)], "names": STATE_NAMES}
    return {"observation.state": state, "action": dict(state),
            "timestamp": {"dtype": "float32", "shape": [1], "names": None},
            **{name: {"dtype": "int64", "shape": [1], "names": None} for name in INDEX_FEATURES[1:]}}


def _stats(values: np.ndarray) -> dict:
    """LeRobot's per-feature statistics of (N, k) ``values`` (an index's min and max stay integers, as LeRobot
    writes them)."""
    out = {"min": values.min(axis=0), "max": values.max(axis=0), "mean": values.mean(axis=0),
           "std": values.std(axis=0), **{k: np.quantile(values, q, axis=0) for k, q in QUANTILES.items()}}
    return {**{k: v.tolist() for k, v in out.items()}, "count": [int(len(values))]}


def _write_episodes(pa, pq, folder: Path, episodes, tasks, frames, spans) -> None:
    columns: dict[str, list] = {"episode_index": [], "tasks": [], "length": [], "data/chunk_index": [],
                                "data/file_index": [], "dataset_from_index": [], "dataset_to_index": [],
                                "meta/episodes/chunk_index": [], "meta/episodes/file_index": []}
    for number, ((task, _), (start, stop)) in enumerate(zip(episodes, spans, strict=True)):
        for key, value in (("episode_index", number), ("tasks", [task]), ("length", stop - start),
                           ("data/chunk_index", 0), ("data/file_index", 0), ("dataset_from_index", start),
                           ("dataset_to_index", stop), ("meta/episodes/chunk_index", 0),
                           ("meta/episodes/file_index", 0)):
            columns[key].append(value)
        for name in ("observation.state", "action", *INDEX_FEATURES):
            values = np.asarray(frames[name][start:stop]).reshape(stop - start, -1)
            for stat, value in _stats(values).items():
                columns.setdefault(f"stats/{name}/{stat}", []).append(value)
    path = folder / EPISODES_PATH.format(chunk_index=0, file_index=0)
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.Table.from_pydict(columns), str(path))


def _write_tasks(pa, pq, folder: Path, tasks: list[str]) -> None:
    """``meta/tasks.parquet`` as pandas writes a frame indexed by the task's text (LeRobot reads it with
    ``pandas.read_parquet`` and looks tasks up by that index)."""
    table = pa.table({"task_index": pa.array(range(len(tasks)), pa.int64()), "task": pa.array(tasks, pa.string())})
    pandas_metadata = {"index_columns": ["task"], "column_indexes": [{"name": None, "field_name": None,
                       "pandas_type": "unicode", "numpy_type": "object", "metadata": {"encoding": "UTF-8"}}],
                       "columns": [{"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
                                    "numpy_type": "int64", "metadata": None},
                                   {"name": "task", "field_name": "task", "pandas_type": "unicode",
                                    "numpy_type": "object", "metadata": None}],
                       "creator": {"library": "pyarrow", "version": pa.__version__}, "pandas_version": "2.2.3"}
    table = table.replace_schema_metadata({b"pandas": json.dumps(pandas_metadata).encode()})
    pq.write_table(table, str(folder / TASKS_PATH))
