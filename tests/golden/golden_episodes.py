"""The golden episodes: a dozen campaign episodes whose outcomes are committed in ``outcomes.json``.

``test_golden.py`` re-runs each stored spec through its campaign's episode function and compares what the
episode *gives* with the stored outcome, so that no change to the code alters a published result silently:

- **exactly**: success and every verdict (booleans), statuses, failure reasons and messages *by kind* (their
  numbers left out, see :func:`kind_of`), collisions, how many skill runs and trials there were;
- **within a measured tolerance**: every number (errors, timings in robot time, particle shares, force
  errors, counts of attempts) and every array (TCP trajectories: the largest deviation of any element).

The tolerances come from a measurement, not a guess: ``--write`` runs every episode on this machine and again
under each stand-in for another machine (:mod:`perturbations`: other BLAS, numpy, OpenCV and libm kernels,
the initial state moved by 1e-9 rad; each in a child process that trains its own models), and stores each
number's observed spread and the tolerance it sets: :data:`SAFETY` times the spread, and at least
:data:`FLOOR_QUANTA` units of the number's last stored digit. An episode whose exact facts differ under any
perturbation has no margin and is not golden: the next candidate of its slot is taken instead.

    python tests/golden/golden_episodes.py --write               # measure and write outcomes.json
    python tests/golden/golden_episodes.py --write --jobs 2      # two child processes at a time

Wall-clock timings are left out (they measure the machine, not the code). GCBC is left out: training it on a
shipped skill takes minutes of CPU (tests/test_gcbc.py covers it on small data). The specs are built by the
campaigns' own ``build`` functions with small settings, on the development split with a base seed of their
own (:data:`GOLDEN_SEED`): never on the test scenes that reports use.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
OUTCOMES = Path(__file__).with_name("outcomes.json")
#: base seed of the golden scenes (``skilldsl eval --seed``): used for nothing else
GOLDEN_SEED = 7
#: outcome keys that measure the machine rather than the code
VOLATILE = frozenset({"wall_time", "episode_wall_time", "real_time_factor", "index"})
#: counts that are outcomes, compared exactly like verdicts
EXACT_COUNTS = frozenset({"collisions", "trial", "seed", "parts"})
#: a tolerance is this many times the largest deviation seen under the perturbations ...
SAFETY = 3.0
#: ... and at least this many units of the stored number's last digit
FLOOR_QUANTA = 2


def _pick(specs: list[dict], **wanted) -> dict:
    """The first spec whose options (or top-level fields) have the ``wanted`` values."""
    for spec in specs:
        fields = {**spec, **spec.get("options", {})}
        if all(fields.get(k) == v for k, v in wanted.items()):
            return spec
    raise LookupError(f"no spec with {wanted}")


def golden_candidates() -> list[list[tuple[str, dict]]]:
    """Per golden slot, its candidate (campaign name, spec dict) pairs in the order they are tried."""
    from skilldsl.evaluation import Settings, Target, campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    registry = campaigns()
    pour = Target(str(ROOT / "tasks" / "pour_drink.task"))
    slots: list[list[tuple[str, dict]]] = []

    gen = [s.to_dict() for s in registry["generalisation"].build(
        pour, Settings(("dmp", "gmr", "rdmp", "tpgmm"), trials=3, seed=GOLDEN_SEED, split="dev"))]
    for skill, encoder, first in (("pick", "dmp", 0), ("pick", "tpgmm", 1), ("place", "gmr", 0),
                                  ("place", "rdmp", 1), ("pour", "gmr", 1)):
        order = [first] + [t for t in range(3) if t != first]
        slots.append([("generalisation", _pick(gen, skill=skill, encoder=encoder, trial=t)) for t in order])

    task = [s.to_dict() for s in registry["task"].build(
        pour, Settings(("dmp", "gmr"), scenes=3, disturbed=3, seed=GOLDEN_SEED, split="dev"))]
    for variant, encoder, scene_set, first in (("pour_drink", "gmr", "study", 0),
                                               ("pour_drink_robust", "dmp", "random", 0),
                                               ("pour_drink", "gmr", "disturbed", 0),
                                               ("pour_drink_robust", "gmr", "disturbed", 1)):
        matching = [s for s in task if s["options"]["variant"] == variant and s["encoder"] == encoder
                    and s["options"]["scene_set"] == scene_set]
        slots.append([("task", matching[i]) for i in [first] + [i for i in range(len(matching)) if i != first]])

    peg_task = Target(str(ROOT / "tasks" / "peg_ring.task"))
    peg = {seed: registry["peg_ring"].build(peg_task, Settings((), trials=3, seed=seed, split="dev"))
           for seed in (GOLDEN_SEED, GOLDEN_SEED + 1, GOLDEN_SEED + 2)}
    slots.append([("peg_ring", _pick(peg[seed], variant="bls")) for seed in peg])
    # the blind spiral needs dozens of insertions a trial: one trial of it
    slots.append([("peg_ring", {**_pick(peg[seed], variant="spiral"), "trials": 1}) for seed in peg])

    wipe = [s.to_dict() for s in registry["wiping"].build(Target(str(ROOT / "tasks" / "wipe_table.task")),
                                                          Settings((), scenes=3, seed=GOLDEN_SEED, split="dev"))]
    slots.append([("wiping", _pick(wipe, name=f"random {i}")) for i in range(3)])
    return slots


#: what stands for the checkout's folder in the stored file, so that it holds wherever the project lives
ROOT_MARK = "{root}"


def run_golden(campaign: str, spec: dict, root: Path = ROOT) -> dict:
    """The facts of one golden episode (its outcome without the volatile keys), run on the project at
    ``root``; paths in ``spec`` and in the facts are written with :data:`ROOT_MARK` for that folder."""
    from skilldsl.evaluation import campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    outcome = campaigns()[campaign].episode(_with_root(spec, str(root)))
    return facts(_with_root(json.loads(json.dumps(outcome, default=float)), ROOT_MARK, str(root)))


def _with_root(value: Any, root: str, checkout: str = str(ROOT)) -> Any:
    """``value`` with every string's leading checkout folder (or :data:`ROOT_MARK`) replaced by ``root``."""
    if isinstance(value, dict):
        return {k: _with_root(v, root, checkout) for k, v in value.items()}
    if isinstance(value, list):
        return [_with_root(v, root, checkout) for v in value]
    if isinstance(value, str):
        for prefix in (ROOT_MARK, checkout):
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


# --- comparing ---------------------------------------------------------------------------------------------

def kind_of(text: str) -> str:
    """A message or reason without its numbers: "reached the goal to 0.5 mm in 13.94 s" -> "reached the goal
    to # mm in # s" (digits inside names, as in "random7000" or "link5", stay)."""
    return re.sub(r"(?<![A-Za-z_\d.])-?\d+(\.\d+)?", "#", text)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_array(value: Any) -> bool:
    """A non-empty list of numbers, or of such lists (a trajectory, a point, a start offset)."""
    return isinstance(value, list) and bool(value) and all(_is_number(v) or _is_array(v) for v in value)


def _flat(value: Any) -> list[float]:
    return [float(value)] if _is_number(value) else [x for v in value for x in _flat(v)]


def _shape(value: Any) -> tuple:
    return () if _is_number(value) else (len(value), *{_shape(v) for v in value})


def deviations(expected: Any, actual: Any, where: str = "") -> tuple[dict[str, float], list[str]]:
    """(the absolute deviation of every number and array of ``actual`` from ``expected``, by path; every
    difference of an exact fact, as a message)."""
    numbers: dict[str, float] = {}
    exact: list[str] = []
    _walk(expected, actual, where, numbers, exact)
    return numbers, exact


def _walk(expected: Any, actual: Any, where: str, numbers: dict[str, float], exact: list[str]) -> None:
    if isinstance(expected, dict) and isinstance(actual, dict):
        exact += [f"{where}.{k}: missing" for k in expected if k not in actual]
        exact += [f"{where}.{k}: unexpected" for k in actual if k not in expected]
        for key in expected.keys() & actual.keys():
            _walk(expected[key], actual[key], f"{where}.{key}", numbers, exact)
    elif _is_array(expected) and _is_array(actual):
        if _shape(expected) != _shape(actual):
            exact.append(f"{where}: shape {_shape(actual)}, expected {_shape(expected)}")
        else:
            numbers[where] = max(abs(a - e) for a, e in zip(_flat(actual), _flat(expected), strict=True))
    elif isinstance(expected, list) and isinstance(actual, list):
        if len(expected) != len(actual):
            exact.append(f"{where}: {len(actual)} items, expected {len(expected)}")
        else:
            for i, (e, a) in enumerate(zip(expected, actual, strict=True)):
                _walk(e, a, f"{where}[{i}]", numbers, exact)
    elif _is_number(expected) and _is_number(actual) and where.rsplit(".", 1)[-1] not in EXACT_COUNTS:
        both_nan = isinstance(expected, float) and isinstance(actual, float) and math.isnan(expected) \
            and math.isnan(actual)
        numbers[where] = 0.0 if both_nan else abs(actual - expected)
    elif isinstance(expected, str) and isinstance(actual, str):
        if kind_of(expected) != kind_of(actual):
            exact.append(f"{where}: {actual!r}, expected {expected!r}")
    elif expected != actual or type(expected) is not type(actual):
        exact.append(f"{where}: {actual!r}, expected {expected!r}")


def differences(expected: Any, actual: Any, tolerances: dict[str, float]) -> list[str]:
    """Every place where ``actual`` differs from ``expected``: an exact fact, or a number or array beyond its
    tolerance (a number without one must be equal)."""
    numbers, exact = deviations(expected, actual)
    beyond = [f"{path}: off by {deviation:.6g}, tolerance {tolerances.get(path, 0.0):.6g} "
              f"(expected {_shown(expected, path)}, got {_shown(actual, path)})"
              for path, deviation in sorted(numbers.items()) if deviation > tolerances.get(path, 0.0) + 1e-12]
    return exact + beyond


def _at(value: Any, path: str) -> Any:
    """The value at ``path`` (".runs[0].end", ".trials[1].points")."""
    for key, index in re.findall(r"\.([^.\[]+)|\[(\d+)\]", path):
        value = value[key] if key else value[int(index)]
    return value


def _shown(value: Any, path: str) -> str:
    found = _at(value, path)
    return f"[{len(found)} items]" if isinstance(found, list) else repr(found)


# --- measuring ---------------------------------------------------------------------------------------------

#: facts are rounded to two decimals or more (a float stored as 13.0 was 13.00)
FEWEST_DIGITS = 2


def quantum(value: Any) -> float:
    """One unit of the last digit a stored float (or the elements of an array) was rounded to."""
    for digits in range(FEWEST_DIGITS, 9):
        if all(round(x, digits) == x for x in _flat(value)):
            return 10.0 ** -digits
    return 1e-9


def tolerances_of(stored: Any, spreads: dict[str, float]) -> dict[str, float]:
    """The tolerance of every number and array of ``stored`` from its observed spread."""
    found: dict[str, float] = {}
    numbers, _ = deviations(stored, stored)
    for path in numbers:
        value = _at(stored, path)
        integral = all(isinstance(x, int) for x in _iter_numbers(value))
        spread = spreads.get(path, 0.0)
        found[path] = float(math.ceil(SAFETY * spread)) if integral else \
            round(max(SAFETY * spread, FLOOR_QUANTA * quantum(value)), 9)
    return found


def _iter_numbers(value: Any):
    if _is_number(value):
        yield value
    else:
        for v in value:
            yield from _iter_numbers(v)


def _measure(slots: list[list[tuple[str, dict]]], jobs: int) -> tuple[list[dict], list[str]]:
    """The golden episodes with their facts, spreads and tolerances, and the report of what was dropped."""
    from perturbations import PERTURBATIONS, fresh_copy, run_in_child

    report: list[str] = []
    with tempfile.TemporaryDirectory(prefix="skilldsl-golden-") as folder:
        conditions = [(None, ROOT)] + [(p, fresh_copy(Path(folder) / p.name)) for p in PERTURBATIONS]
        pending = [0] * len(slots)
        chosen: list[dict | None] = [None] * len(slots)
        while any(c is None and pending[i] < len(slots[i]) for i, c in enumerate(chosen)):
            batch = [i for i, c in enumerate(chosen) if c is None and pending[i] < len(slots[i])]
            episodes = [{"campaign": slots[i][pending[i]][0],
                         "spec": _with_root(json.loads(json.dumps(slots[i][pending[i]][1], default=float)),
                                            ROOT_MARK)} for i in batch]
            started = time.perf_counter()
            with ThreadPoolExecutor(max_workers=jobs) as pool:
                found = list(pool.map(run_in_child, [p for p, _ in conditions], [episodes] * len(conditions),
                                      [root for _, root in conditions]))
            results = {(p.name if p else None): facts_of
                       for (p, _), facts_of in zip(conditions, found, strict=True)}
            print(f"ran {len(episodes)} episodes under {len(conditions)} conditions in "
                  f"{time.perf_counter() - started:.0f} s", file=sys.stderr)
            for position, slot in enumerate(batch):
                base = results[None][position]
                spreads: dict[str, float] = {}
                flips = []
                for perturbation in PERTURBATIONS:
                    numbers, exact = deviations(base, results[perturbation.name][position])
                    flips += [f"{perturbation.name}: {message}" for message in exact]
                    for path, deviation in numbers.items():
                        spreads[path] = max(spreads.get(path, 0.0), deviation)
                name = label(episodes[position]["campaign"], episodes[position]["spec"])
                if flips:
                    report.append(f"{name}: not golden, its outcome flips ({'; '.join(flips[:4])})")
                    pending[slot] += 1
                    continue
                spreads = {k: round(v, 9) for k, v in sorted(spreads.items()) if v}      # as stored
                chosen[slot] = {**episodes[position], "facts": base, "spread": spreads,
                                "tolerances": tolerances_of(base, spreads)}
                report.append(f"{name}: golden (largest spreads: {_largest(spreads)})")
    missing = [i for i, c in enumerate(chosen) if c is None]
    if missing:
        report.append(f"slots without a stable candidate: {missing}")
    return [c for c in chosen if c is not None], report


def _largest(spreads: dict[str, float], top: int = 3) -> str:
    worst = sorted(spreads.items(), key=lambda item: -item[1])[:top]
    return ", ".join(f"{path} {value:.3g}" for path, value in worst if value) or "none"


def label(campaign: str, spec: dict) -> str:
    """A short name of a golden episode for test ids and messages."""
    options = spec.get("options", {})
    parts = [campaign, options.get("variant") or spec.get("variant"), options.get("skill"),
             spec.get("encoder"), options.get("scene_set"), options.get("scene_name") or options.get("name")]
    if campaign == "peg_ring":
        parts.append(f"seed{spec.get('seed')}")
    return "-".join(str(p).replace(" ", "_") for p in parts if p)


def _against(path: Path, jobs: int) -> int:
    """Measure here the tolerances of the episodes stored in ``path`` (written on another machine), then
    check that machine's facts against them: the test of the tolerances on a real other machine."""
    stored = json.loads(path.read_text())["episodes"]
    measured, report = _measure([[(e["campaign"], e["spec"])] for e in stored], jobs)
    print("\n".join(report), file=sys.stderr)
    beyond = 0
    for there in stored:
        here = next((m for m in measured if m["campaign"] == there["campaign"] and m["spec"] == there["spec"]), None)
        name = label(there["campaign"], there["spec"])
        if here is None:
            print(f"{name}: no margin here (its outcome flips under the perturbations)")
            continue
        found = differences(here["facts"], there["facts"], here["tolerances"])
        numbers, _ = deviations(here["facts"], there["facts"])
        worst = max(((d / here["tolerances"][k] if here["tolerances"][k] else math.inf if d else 0.0), k)
                    for k, d in numbers.items())
        beyond += bool(found)
        print(f"{name}: {len(found)} facts beyond the tolerances measured here; the largest deviation is "
              f"{worst[0]:.2f} of its tolerance ({worst[1]})")
        for line in found[:10]:
            print(f"    {line}")
    return 1 if beyond else 0


def _child(episodes_file: str, root: str) -> int:
    """Run the episodes of ``episodes_file`` on the project at ``root``; print their facts as JSON."""
    from perturbations import apply_joint_shift

    apply_joint_shift()
    episodes = json.loads(Path(episodes_file).read_text())
    found = [run_golden(e["campaign"], e["spec"], Path(root)) for e in episodes]
    json.dump(found, sys.stdout)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="measure the golden episodes' tolerances and write outcomes.json")
    parser.add_argument("--write", action="store_true", help="run and measure the golden episodes, write the file")
    parser.add_argument("--jobs", type=int, default=2, help="child processes at a time (default 2)")
    parser.add_argument("--campaigns", metavar="LIST",
                        help="with --write: measure again only these campaigns' episodes (comma-separated), "
                             "keeping the others as the file has them")
    parser.add_argument("--against", metavar="OUTCOMES.json",
                        help="measure the tolerances of the episodes of another machine's outcomes file here, and "
                             "say whether that machine's facts lie within them (writes nothing)")
    parser.add_argument("--child", metavar="EPISODES.json", help=argparse.SUPPRESS)
    parser.add_argument("--root", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.child, args.root)
    if args.against:
        return _against(Path(args.against), args.jobs)
    if not args.write:
        parser.print_help()
        return 2
    import subprocess

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    slots = golden_candidates()
    kept: dict[int, dict] = {}
    kept_report: list[str] = []
    if args.campaigns:
        wanted = set(args.campaigns.split(","))
        previous = json.loads(OUTCOMES.read_text())
        kept = {i: previous["episodes"][i] for i, slot in enumerate(slots) if slot[0][0] not in wanted}
        slots = [slot for i, slot in enumerate(slots) if i not in kept]
        # the lines of the episodes not measured again stay (a line starts with its episode's campaign)
        kept_report = [line for line in previous["report"] if line.split("-", 1)[0] not in wanted]
    measured, report = _measure(slots, args.jobs)
    report = kept_report + report
    episodes = [kept[i] if i in kept else measured.pop(0) for i in range(len(kept) + len(measured))]
    print("\n".join(report), file=sys.stderr)
    from perturbations import PERTURBATIONS

    document = {"command": "python tests/golden/golden_episodes.py --write", "commit": commit,
                "safety": SAFETY, "floor_quanta": FLOOR_QUANTA,
                "perturbations": [{"name": p.name, "why": p.why, "env": p.env, "joint_shift": p.joint_shift}
                                  for p in PERTURBATIONS],
                "report": report, "episodes": episodes}
    OUTCOMES.write_text(json.dumps(document, indent=1, sort_keys=True) + "\n")
    print(f"wrote {OUTCOMES} ({len(episodes)} episodes)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    sys.exit(main())
