"""Does LeRobot's own loader read `skilldsl demos export SKILL --to lerobot DIR`?  (issue 30, item 3)

Run with the separate LeRobot venv (LeRobot cannot be installed beside skilldsl's pins):

    LEROBOT_VENV/bin/python tests/datasets/lerobot_own_loader.py [--skill skills/pick] [--skilldsl .venv/bin/skilldsl]
        [--root DIR]   # an existing export; default: a fresh export made with --skilldsl
        [--keep]       # keep that fresh export (in /tmp/lerobot_export_*/SKILL) instead of removing it

The venv (made once, from PyPI; the CUDA torchvision wheel's operators are stubbed, see below):

    python3 -m venv LEROBOT_VENV
    LEROBOT_VENV/bin/pip install torch==2.13.0
    LEROBOT_VENV/bin/pip install --no-deps lerobot                      # 0.4.4
    LEROBOT_VENV/bin/pip install torch==2.13.0 "datasets>=4.0,<5.0" "huggingface_hub>=0.34.2,<0.36" \
        pandas pyarrow "jsonlines>=4,<5" "packaging>=24.2,<26" "accelerate>=1.10,<2" "av>=15,<16" pillow
    LEROBOT_VENV/bin/pip install --no-deps torchvision==0.28.0

Everything is offline (HF_HUB_OFFLINE=1) and the Hugging Face caches go to a temporary folder. The reference
data are the skill's CSV files (t,x,y,z,qx,qy,qz,qw,gripper), read here with numpy, not with skilldsl. Beside
the reading checks, the script writes a small dataset with LeRobot's own writer and compares its files'
schemas with the export's, merges the two with LeRobot's aggregate_datasets, and appends one episode to a
copy of the export with LeRobot's writer.
Exit code 0 when every check passes, 1 otherwise; a DIFF line (a file's schema or a JSON number type that
differs from what LeRobot's writer makes, while LeRobot reads it) is reported but not a failure.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

CACHE = tempfile.mkdtemp(prefix="lerobot_check_hf_")
os.environ["HF_HUB_OFFLINE"] = "1"
os.environ["HF_HOME"] = CACHE                     # datasets' arrow cache of from_parquet goes here, not ~/.cache
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402  (after the environment above, which the imports read)

ROOT = Path(__file__).resolve().parents[2]

FAILURES: list[str] = []
NOTES: list[str] = []


def check(ok: bool, what: str, detail: str = "") -> bool:
    print(f"  {'PASS' if ok else 'FAIL'}  {what}" + (f": {detail}" if detail else ""))
    if not ok:
        FAILURES.append(what + (f": {detail}" if detail else ""))
    return ok


def note(same: bool, what: str, detail: str = "") -> None:
    """A difference from the files LeRobot's own writer makes that LeRobot still reads: reported, not failed."""
    print(f"  {'SAME' if same else 'DIFF'}  {what}" + ("" if same else f": {detail}"))
    if not same:
        NOTES.append(f"{what}: {detail}")


def import_torchvision() -> str:
    """PyPI's torchvision wheels are CUDA builds; beside the CPU torch its C++ ops (nms, roi_align) do not load,
    and torchvision 0.28's unguarded fake-kernel registrations then fail at import. LeRobot's dataset modules
    import torchvision but a dataset without images or videos never calls it, so skip only those registrations."""
    try:
        import torchvision
        return f"torchvision {torchvision.__version__} (ops loaded)"
    except RuntimeError as error:
        if "torchvision::" not in str(error):
            raise
        for name in [n for n in sys.modules if n == "torchvision" or n.startswith("torchvision.")]:
            del sys.modules[name]
        sys.modules["torchvision._meta_registrations"] = types.ModuleType("torchvision._meta_registrations")
        import torchvision
        return (f"torchvision {torchvision.__version__} without its C++ ops (CUDA build beside CPU torch; "
                f"its meta registrations skipped: {error})")


def read_demos(skill: Path) -> list[np.ndarray]:
    files = sorted((skill / "demos").glob("*.csv"))
    return [np.loadtxt(f, delimiter=",", skiprows=1, ndmin=2) for f in files]


def skill_description(skill: Path) -> str | None:
    import yaml

    data = yaml.safe_load((skill / "skill.yaml").read_text(encoding="utf-8"))
    return data.get("description")


def export(skill: Path, skilldsl: Path) -> Path:
    root = Path(tempfile.mkdtemp(prefix="lerobot_export_")) / skill.name
    command = [str(skilldsl), "demos", "export", str(skill), "--to", "lerobot", str(root)]
    print("$", " ".join(command))
    done = subprocess.run(command, check=False, capture_output=True, text=True)
    print(done.stdout.strip() or done.stderr.strip())
    if done.returncode:
        sys.exit(f"export failed with exit code {done.returncode}")
    return root


# ------------------------------------------------------------------------------------------------ checks

def check_metadata(root: Path, demos: list[np.ndarray], task: str | None):
    from lerobot.datasets.lerobot_dataset import LeRobotDatasetMetadata

    print("LeRobotDatasetMetadata")
    meta = LeRobotDatasetMetadata("local/skilldsl_export", root=root)
    rows = [len(d) for d in demos]
    check(str(meta._version) == "3.0", "codebase_version", str(meta._version))
    check(meta.total_episodes == len(demos), "total_episodes == number of CSVs",
          f"{meta.total_episodes} vs {len(demos)}")
    check(meta.total_frames == sum(rows), "total_frames == rows of the CSVs", f"{meta.total_frames} vs {sum(rows)}")
    fps = meta.fps
    csv_dt = {round(float(np.median(np.diff(d[:, 0]))), 6) for d in demos}
    check(csv_dt == {round(1 / fps, 6)}, "fps matches the CSVs' sampling", f"fps {fps}, CSV dt {sorted(csv_dt)}")
    check(meta.total_tasks == 1 and list(meta.tasks.index) == [task], "one task, its text the skill's description",
          repr(list(meta.tasks.index))[:100])
    want = {"observation.state": ("float32", (8,)), "action": ("float32", (8,)), "timestamp": ("float32", (1,)),
            **{k: ("int64", (1,)) for k in ("frame_index", "episode_index", "index", "task_index")}}
    got = {k: (v["dtype"], tuple(v["shape"])) for k, v in meta.features.items()}
    check(got == want, "features (dtype, shape)", str(got))
    check(meta.names["observation.state"] == ["x", "y", "z", "qx", "qy", "qz", "qw", "gripper"],
          "observation.state names", str(meta.names["observation.state"]))
    check(meta.video_keys == [] and meta.image_keys == [], "no camera keys")
    eps = meta.episodes
    check(len(eps) == len(demos), "meta.episodes rows", str(len(eps)))
    starts, stops = list(eps["dataset_from_index"]), list(eps["dataset_to_index"])
    check(starts == [0, *stops[:-1]] and stops[-1] == sum(rows), "dataset_from/to_index contiguous")
    check(list(eps["length"]) == rows, "episode lengths == CSV rows", f"{list(eps['length'])}")
    check(all(t == [task] for t in eps["tasks"]), "episodes' tasks")
    check(set(meta.stats) == set(meta.features), "meta.stats covers every feature", str(sorted(meta.stats)))
    return meta


def check_frames(root: Path, demos: list[np.ndarray], task: str | None):
    import torch
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    print("LeRobotDataset: every frame through __getitem__ and a DataLoader")
    ds = LeRobotDataset("local/skilldsl_export", root=root)
    print("  " + repr(ds).replace("\n", "\n  "))
    rows = [len(d) for d in demos]
    check(len(ds) == sum(rows) and ds.num_episodes == len(demos), "len / num_episodes",
          f"{len(ds)} / {ds.num_episodes}")
    item = ds[0]
    check(item["task"] == task, "item['task'] is the skill's description")
    check(tuple(item["observation.state"].shape) == (8,) and item["observation.state"].dtype == torch.float32,
          "item['observation.state'] shape/dtype",
          f"{tuple(item['observation.state'].shape)} {item['observation.state'].dtype}")
    batches = list(torch.utils.data.DataLoader(ds, batch_size=512, shuffle=False, num_workers=0))
    names = ("observation.state", "action", "timestamp", "frame_index", "episode_index", "index", "task_index")
    cat = {k: torch.cat([b[k] for b in batches]).numpy() for k in names}
    tasks = {t for b in batches for t in b["task"]}
    check(tasks == {task}, "every item's task text")
    check(np.array_equal(cat["index"], np.arange(sum(rows))), "index runs 0 .. total_frames-1")
    check(np.all(cat["task_index"] == 0), "task_index all 0")
    start = 0
    worst = {"pos": 0.0, "quat": 0.0, "grip": 0.0, "t": 0.0, "ts_fps": 0.0}
    action_ok = True
    for number, demo in enumerate(demos):
        sl = slice(start, start + len(demo))
        start += len(demo)
        ok = np.all(cat["episode_index"][sl] == number) and np.array_equal(cat["frame_index"][sl], np.arange(len(demo)))
        check(bool(ok), f"episode {number}: episode_index/frame_index")
        state, action, ts = cat["observation.state"][sl], cat["action"][sl], cat["timestamp"][sl]
        worst["pos"] = max(worst["pos"], float(np.abs(state[:, :3] - demo[:, 1:4]).max()))
        dot = np.abs(np.sum(state[:, 3:7] * demo[:, 4:8], axis=1))          # quaternions equal up to sign
        worst["quat"] = max(worst["quat"], float(np.abs(1 - dot).max()))
        worst["grip"] = max(worst["grip"], float(np.abs(state[:, 7] - demo[:, 8]).max()))
        worst["t"] = max(worst["t"], float(np.abs(ts - (demo[:, 0] - demo[0, 0])).max()))
        worst["ts_fps"] = max(worst["ts_fps"], float(np.abs(ts - np.arange(len(demo)) / ds.fps).max()))
        action_ok &= np.array_equal(action[:-1], state[1:]) and np.array_equal(action[-1], state[-1])
    check(worst["pos"] < 1e-6, "positions == CSV x,y,z (float32)", f"max |diff| {worst['pos']:.2e} m")
    check(worst["quat"] < 1e-6, "quaternions == CSV up to sign", f"max 1-|q.q'| {worst['quat']:.2e}")
    check(worst["grip"] < 1e-6, "gripper == CSV", f"max |diff| {worst['grip']:.2e}")
    check(worst["t"] < ds.tolerance_s, "timestamp == CSV t - t0 within LeRobot's tolerance_s",
          f"max |diff| {worst['t']:.2e} s (tolerance {ds.tolerance_s})")
    check(worst["ts_fps"] < ds.tolerance_s, "timestamp == frame_index / fps", f"max |diff| {worst['ts_fps']:.2e} s")
    check(bool(action_ok), "action == next frame's state (last repeats)")
    mean = ds.meta.stats["observation.state"]["mean"]
    check(np.allclose(mean, cat["observation.state"].mean(axis=0), atol=1e-5), "stats.json mean == mean of the frames")
    check(int(np.asarray(ds.meta.stats["observation.state"]["count"]).ravel()[0]) == sum(rows), "stats count")
    return ds


def check_windows_and_subsets(root: Path, demos: list[np.ndarray]):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    print("LeRobotDataset with delta_timestamps (episode boundaries, padding) and an episode subset")
    fps = 50
    deltas = {"observation.state": [-1 / fps, 0.0], "action": [i / fps for i in range(4)]}
    ds = LeRobotDataset("local/skilldsl_export", root=root, delta_timestamps=deltas)
    first_of_1 = len(demos[0])
    item = ds[first_of_1]                                   # first frame of episode 1
    check(item["observation.state_is_pad"].tolist() == [True, False], "state window padded before an episode start")
    check(bool((item["observation.state"][0] == item["observation.state"][1]).all()),
          "padded frame is the episode's first")
    last_of_0 = first_of_1 - 1
    item = ds[last_of_0]
    check(item["action_is_pad"].tolist() == [False, True, True, True], "action chunk padded past an episode end")
    check(tuple(item["action"].shape) == (4, 8), "action chunk shape", str(tuple(item["action"].shape)))
    sub = LeRobotDataset("local/skilldsl_export", root=root, episodes=[1, 4])
    check(len(sub) == len(demos[1]) + len(demos[4]), "episodes=[1, 4]: frames", f"{len(sub)}")
    check({int(sub[i]["episode_index"]) for i in (0, len(sub) - 1)} == {1, 4}, "episodes=[1, 4]: episode_index")
    item = sub[len(demos[1])]
    check(abs(float(item["observation.state"][0]) - demos[4][0, 1]) < 1e-6, "episodes=[1, 4]: frame 0 of episode 4")


def write_reference(folder: Path):
    """A two-episode dataset with the export's features, written by LeRobot's own writer."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    names = ["x", "y", "z", "qx", "qy", "qz", "qw", "gripper"]
    features = {"observation.state": {"dtype": "float32", "shape": (8,), "names": names},
                "action": {"dtype": "float32", "shape": (8,), "names": names}}
    ds = LeRobotDataset.create("local/reference", fps=50, root=folder, robot_type="xarm6", features=features,
                               use_videos=False)
    rng = np.random.default_rng(0)
    for _ in range(2):
        for _ in range(5):
            ds.add_frame({"observation.state": rng.random(8, dtype=np.float32),
                          "action": rng.random(8, dtype=np.float32), "task": "reference task"})
        ds.save_episode()
    ds.finalize()


def schema(path: Path) -> dict:
    import pyarrow.parquet as pq

    s = pq.read_schema(path)
    return {f.name: str(f.type) for f in s}


def compare_with_lerobot_writer(root: Path, work: Path):
    print("Files written by LeRobot's own writer (LeRobotDataset.create/add_frame/save_episode) vs the export")
    ref = work / "reference"
    write_reference(ref)
    info, ours = (json.loads((p / "meta/info.json").read_text()) for p in (ref, root))
    check(set(ours) == set(info), "info.json keys", f"only LeRobot's: {sorted(set(info) - set(ours))}, "
          f"only ours: {sorted(set(ours) - set(info))}")
    for key in ("chunks_size", "data_files_size_in_mb", "video_files_size_in_mb", "data_path", "video_path"):
        check(info.get(key) == ours.get(key), f"info.json {key}", f"LeRobot {info.get(key)!r}, ours {ours.get(key)!r}")
    feats = {k: (v["dtype"], list(v["shape"]), v.get("names")) for k, v in info["features"].items()}
    mine = {k: (v["dtype"], list(v["shape"]), v.get("names")) for k, v in ours["features"].items()}
    check(feats == mine, "info.json features", "" if feats == mine else f"LeRobot {feats}\n        ours {mine}")
    for rel in ("data/chunk-000/file-000.parquet", "meta/episodes/chunk-000/file-000.parquet", "meta/tasks.parquet"):
        a, b = schema(ref / rel), schema(root / rel)
        diff = {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)}
        note(not diff, f"{rel} schema", "; ".join(f"{k}: LeRobot {x}, ours {y}" for k, (x, y) in diff.items()))
    stats_ref, stats_ours = (json.loads((p / "meta/stats.json").read_text()) for p in (ref, root))
    for feature in stats_ref:
        check(set(stats_ref[feature]) == set(stats_ours.get(feature, {})), f"stats.json {feature}: statistics",
              f"LeRobot {sorted(stats_ref[feature])}, ours {sorted(stats_ours.get(feature, {}))}")
        kinds = {stat: (type(v[0]).__name__, type(stats_ours[feature][stat][0]).__name__)
                 for stat, v in stats_ref[feature].items() if stat in stats_ours.get(feature, {})}
        note(all(a == b for a, b in kinds.values()), f"stats.json {feature}: JSON number types",
             ", ".join(f"{s} LeRobot {a}, ours {b}" for s, (a, b) in kinds.items() if a != b))


def aggregate_with_lerobot(root: Path, work: Path, demos: list[np.ndarray]):
    """LeRobot's aggregate_datasets merges the export with the dataset its own writer made (compare_with_...)."""
    from lerobot.datasets.aggregate import aggregate_datasets
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    print("LeRobot's aggregate_datasets merges the export with a LeRobot-written dataset")
    try:
        aggregate_datasets(["local/skilldsl_export", "local/reference"], "local/merged",
                           roots=[root, work / "reference"], aggr_root=work / "merged")
        merged = LeRobotDataset("local/merged", root=work / "merged")
        check(merged.num_episodes == len(demos) + 2 and len(merged) == sum(map(len, demos)) + 10,
              "merged dataset loads", f"{merged.num_episodes} episodes, {len(merged)} frames")
        check({merged[0]["task"], merged[len(merged) - 1]["task"]} == {merged.meta.tasks.index[0], "reference task"},
              "merged tasks", str(list(merged.meta.tasks.index))[:100])
    except Exception as error:  # noqa: BLE001  (report it, do not stop the other checks)
        check(False, "aggregate with LeRobot", f"{type(error).__name__}: {error}")


def append_with_lerobot_writer(root: Path, work: Path, demos: list[np.ndarray]):
    """Resume recording: LeRobot's writer adds an episode to a copy of the export, then the whole reloads."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    print("LeRobot's writer appends an episode to a copy of the export")
    copy = work / "appended"
    shutil.copytree(root, copy)
    try:
        ds = LeRobotDataset("local/skilldsl_export", root=copy)
        for row in demos[0][:20]:
            state = row[1:9].astype(np.float32)
            ds.add_frame({"observation.state": state, "action": state, "task": "appended by lerobot"})
        ds.save_episode()
        ds.finalize()
        again = LeRobotDataset("local/skilldsl_export", root=copy)
        check(again.num_episodes == len(demos) + 1 and len(again) == sum(map(len, demos)) + 20,
              "appended dataset reloads", f"{again.num_episodes} episodes, {len(again)} frames")
        check(again[len(again) - 1]["task"] == "appended by lerobot" and again[0]["episode_index"] == 0,
              "appended episode's task; old frames intact")
    except Exception as error:  # noqa: BLE001  (report it, do not stop the other checks)
        check(False, "append with LeRobot's writer", f"{type(error).__name__}: {error}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", type=Path, default=ROOT / "skills" / "pick")
    parser.add_argument("--skilldsl", type=Path, default=ROOT / ".venv" / "bin" / "skilldsl",
                        help="the skilldsl command of skilldsl's own venv (default: .venv/bin/skilldsl)")
    parser.add_argument("--root", type=Path, help="an existing export (default: export the skill afresh)")
    parser.add_argument("--keep", action="store_true", help="keep the fresh export (its folder is printed)")
    args = parser.parse_args()
    began = time.perf_counter()
    print(import_torchvision())
    import lerobot

    print(f"lerobot {lerobot.__version__}")
    root = args.root or export(args.skill, args.skilldsl)
    made = None if args.root else root.parent
    demos, task = read_demos(args.skill), skill_description(args.skill)
    print(f"skill {args.skill}: {len(demos)} CSVs, {sum(map(len, demos))} rows; dataset {root}")
    work = Path(tempfile.mkdtemp(prefix="lerobot_check_work_"))
    try:
        check_metadata(root, demos, task)
        check_frames(root, demos, task)
        check_windows_and_subsets(root, demos)
        compare_with_lerobot_writer(root, work)
        aggregate_with_lerobot(root, work, demos)
        append_with_lerobot_writer(root, work, demos)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        shutil.rmtree(CACHE, ignore_errors=True)
        if made is not None and not args.keep:
            shutil.rmtree(made, ignore_errors=True)
    print(f"{len(FAILURES)} failed" if FAILURES else "all checks passed", f"({time.perf_counter() - began:.1f} s)")
    for failure in FAILURES:
        print("  -", failure)
    if NOTES:
        print(f"{len(NOTES)} differences from LeRobot's own writer that LeRobot reads all the same:")
    for difference in NOTES:
        print("  -", difference)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
