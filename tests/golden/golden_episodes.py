"""The golden episodes: a dozen campaign episodes whose outcomes are committed in ``outcomes.json``.

``test_golden.py`` re-runs each stored spec through its campaign's episode function and compares what the
episode *gives* -- success, per-skill results, reasons, the tree's verdict, timings in robot time, counts
and scores -- with the stored outcome, so that no change to the code alters a published result silently.
Wall-clock timings are left out (they measure the machine, not the code).

When a change is meant to alter outcomes, regenerate the file and commit it with the change::

    python tests/golden/golden_episodes.py --write

GCBC is left out: training it on a shipped skill takes minutes of CPU, more than the whole suite may spend
on it (tests/test_gcbc.py covers it on small data).

The specs are built by the campaigns' own ``build`` functions with small settings, on the development split
with a base seed of their own (:data:`GOLDEN_SEED`): never on the test scenes that reports use.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
OUTCOMES = Path(__file__).with_name("outcomes.json")
#: base seed of the golden scenes (``skilldsl eval --seed``): used for nothing else
GOLDEN_SEED = 7
#: outcome keys that measure the machine rather than the code
VOLATILE = frozenset({"wall_time", "episode_wall_time", "real_time_factor", "index"})
#: relative tolerance of floating-point facts (episodes are deterministic; this only absorbs the last digits
#: of BLAS reductions on another CPU)
REL_TOL, ABS_TOL = 1e-6, 1e-9


def _pick(specs: list[dict], **wanted) -> dict:
    """The first spec whose options (or top-level fields) have the ``wanted`` values."""
    for spec in specs:
        fields = {**spec, **spec.get("options", {})}
        if all(fields.get(k) == v for k, v in wanted.items()):
            return spec
    raise LookupError(f"no spec with {wanted}")


def golden_specs() -> list[tuple[str, dict]]:
    """(campaign name, spec dict) of every golden episode, in a fixed order."""
    from skilldsl.evaluation import Settings, Target, campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    registry = campaigns()
    pour = Target(str(ROOT / "tasks" / "pour_drink.task"))
    chosen: list[tuple[str, dict]] = []

    gen = [s.to_dict() for s in registry["generalisation"].build(
        pour, Settings(("dmp", "gmr", "rdmp", "tpgmm"), trials=2, seed=GOLDEN_SEED, split="dev"))]
    for skill, encoder, trial in (("pick", "dmp", 0), ("pick", "tpgmm", 1), ("place", "gmr", 0),
                                  ("place", "rdmp", 1), ("pour", "gmr", 1)):
        chosen.append(("generalisation", _pick(gen, skill=skill, encoder=encoder, trial=trial)))

    task = [s.to_dict() for s in registry["task"].build(
        pour, Settings(("dmp", "gmr"), scenes=1, disturbed=2, seed=GOLDEN_SEED, split="dev"))]
    for variant, encoder, scene_set, nth in (("pour_drink", "gmr", "study", 0),
                                             ("pour_drink_robust", "dmp", "random", 0),
                                             ("pour_drink", "gmr", "disturbed", 0),
                                             ("pour_drink_robust", "gmr", "disturbed", 1)):
        matching = [s for s in task if s["options"]["variant"] == variant and s["encoder"] == encoder
                    and s["options"]["scene_set"] == scene_set]
        chosen.append(("task", matching[nth]))

    peg = registry["peg_ring"].build(Target(str(ROOT / "tasks" / "peg_ring.task")),
                                     Settings((), trials=3, seed=GOLDEN_SEED))
    # the blind spiral needs dozens of insertions a trial: one trial of it
    chosen += [("peg_ring", _pick(peg, variant="bls")), ("peg_ring", {**_pick(peg, variant="spiral"), "trials": 1})]

    wipe = [s.to_dict() for s in registry["wiping"].build(Target(str(ROOT / "tasks" / "wipe_table.task")),
                                                          Settings((), scenes=1, seed=GOLDEN_SEED))]
    chosen.append(("wiping", _pick(wipe, name="random 0")))
    return chosen


#: what stands for the checkout's folder in the stored file, so that it holds wherever the project lives
ROOT_MARK = "{root}"


def run_golden(campaign: str, spec: dict) -> dict:
    """The facts of one golden episode (its outcome without the volatile keys); paths in ``spec`` and in the
    facts are written with :data:`ROOT_MARK` for this checkout's folder."""
    from skilldsl.evaluation import campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    outcome = campaigns()[campaign].episode(_with_root(spec, str(ROOT)))
    return facts(_with_root(json.loads(json.dumps(outcome, default=float)), ROOT_MARK))


def _with_root(value: Any, root: str) -> Any:
    """``value`` with every string's leading checkout folder (or :data:`ROOT_MARK`) replaced by ``root``."""
    if isinstance(value, dict):
        return {k: _with_root(v, root) for k, v in value.items()}
    if isinstance(value, list):
        return [_with_root(v, root) for v in value]
    if isinstance(value, str):
        for prefix in (ROOT_MARK, str(ROOT)):
            if value == prefix or value.startswith(prefix + "/"):
                return root + value[len(prefix):]
    return value


def facts(value: Any) -> Any:
    """``value`` without :data:`VOLATILE` keys, at any depth."""
    if isinstance(value, dict):
        return {k: facts(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [facts(v) for v in value]
    return value


def differences(expected: Any, actual: Any, where: str = "") -> list[str]:
    """Every place where ``actual`` differs from ``expected`` (floats within :data:`REL_TOL`)."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        found = [f"{where}.{k}: missing" for k in expected if k not in actual]
        found += [f"{where}.{k}: unexpected" for k in actual if k not in expected]
        for key in expected.keys() & actual.keys():
            found += differences(expected[key], actual[key], f"{where}.{key}")
        return found
    if isinstance(expected, list) and isinstance(actual, list):
        if len(expected) != len(actual):
            return [f"{where}: {len(actual)} items, expected {len(expected)}"]
        return [d for i, (e, a) in enumerate(zip(expected, actual, strict=True))
                for d in differences(e, a, f"{where}[{i}]")]
    numbers = (int, float)
    if isinstance(expected, numbers) and isinstance(actual, numbers) and not isinstance(expected, bool):
        same = math.isclose(expected, actual, rel_tol=REL_TOL, abs_tol=ABS_TOL) or (
            math.isnan(expected) and math.isnan(actual))
        return [] if same and isinstance(actual, bool) == isinstance(expected, bool) else \
            [f"{where}: {actual!r}, expected {expected!r}"]
    return [] if expected == actual else [f"{where}: {actual!r}, expected {expected!r}"]


def label(campaign: str, spec: dict) -> str:
    """A short name of a golden episode for test ids and messages."""
    options = spec.get("options", {})
    parts = [campaign, options.get("variant") or spec.get("variant"), options.get("skill"),
             spec.get("encoder"), options.get("scene_set"), options.get("scene_name") or options.get("name")]
    return "-".join(str(p).replace(" ", "_") for p in parts if p)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="regenerate tests/golden/outcomes.json")
    parser.add_argument("--write", action="store_true", help="run the golden episodes and write the file")
    args = parser.parse_args(argv)
    if not args.write:
        parser.print_help()
        return 2
    import subprocess
    import time

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    episodes = []
    for campaign, spec in golden_specs():
        spec = _with_root(json.loads(json.dumps(spec, default=float)), ROOT_MARK)   # what the test reads back
        started = time.perf_counter()
        episodes.append({"campaign": campaign, "spec": spec, "facts": run_golden(campaign, spec)})
        print(f"{label(campaign, spec)}: {time.perf_counter() - started:.1f} s", file=sys.stderr)
    document = {"command": "python tests/golden/golden_episodes.py --write", "commit": commit,
                "episodes": episodes}
    OUTCOMES.write_text(json.dumps(document, indent=1, sort_keys=True) + "\n")
    print(f"wrote {OUTCOMES} ({len(episodes)} episodes)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
