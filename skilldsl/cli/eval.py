"""``skilldsl eval TARGET``: run evaluation campaigns and write their tables, JSON and figures.

TARGET is a task file (every campaign that fits it runs: for tasks/pour_drink.task the generalisation campaign
of Table V and the task campaign of Table VI) or a skill folder (its skill is evaluated in place of the same-
named skill of a reference task, ``--task``, default tasks/pour_drink.task). Results go to ``--out`` (default
``eval/``): ``<campaign>.md``, ``<campaign>.json`` (the report, machine-readable: the summary and every rate
with its 95% interval), ``<campaign>.outcomes.json`` (every episode's outcome) and PNGs. The markdown is
printed, or with ``--json`` the summaries as one JSON object. ``--compare REPORT.json`` (a ``<campaign>.json``
published earlier, e.g. docs/eval/task.json) prints, cell by cell, the published rate, the new one and whether
they differ beyond what the two samples allow.

Every finished episode is appended to ``<campaign>.episodes.jsonl`` in ``--out`` as it completes; a
campaign interrupted (Ctrl-C, SIGTERM, a lost machine) and started again with the same arguments runs only
the episodes it had not finished, and ends with the same report. ``--fresh`` starts over. ``--backend ray``
runs the episodes on a Ray cluster (``--address``, else a local one; docs/evaluation.md).

Exit code 0 when every episode ran (whatever it scored), 1 when some episode raised or crashed (recorded
in the outcomes) or, with ``--compare``, some rate differs beyond noise; 2 for invalid input, 130 when
interrupted (143 for SIGTERM).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import signal
import sys
from pathlib import Path

from skilldsl.errors import Terminated, UserError
from skilldsl.evaluation.splits import DEFAULT_SPLIT, SPLITS

#: what a report says about the scenes it ran on
SPLIT_NOTE = {"dev": "the development split (scenes used to look for failures and tune; not for reporting).",
              "test": "the test split (scenes never used in development)."}

EXIT_OK, EXIT_EPISODE_ERRORS = 0, 1
#: 128 + the signal's number, as a shell reports a command the signal ended
EXIT_INTERRUPTED, EXIT_TERMINATED = 128 + signal.SIGINT, 128 + signal.SIGTERM
DEFAULT_OUT = "eval"
#: largest --compare report read [bytes] (a report holds summaries and rates, not episodes)
MAX_REPORT_BYTES = 50_000_000
REFERENCE_TASK = Path("tasks") / "pour_drink.task"
EXAMPLES = """
skilldsl eval tasks/pour_drink.task --trials 5 --scenes 5 --disturbed 2   # a small campaign
skilldsl eval skills/pick --encoders dmp,gmr --campaign generalisation --workers 2
skilldsl eval tasks/peg_ring.task --trials 100 --out eval/peg
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "eval", help="run evaluation campaigns (generalisation, high-level task, ...)",
        description="Run evaluation campaigns of episodes on the simulated cell and write markdown tables "
                    "like the study's Tables V-VI, JSON and PNG figures.")
    parser.add_argument("target", metavar="TARGET", help="a task file or a skill folder")
    parser.add_argument("--campaign", default="all", metavar="NAME",
                        help="campaign to run: generalisation, task, ... or all that fit TARGET (default)")
    parser.add_argument("--encoders", metavar="LIST", help="comma-separated encoders (default: all available)")
    parser.add_argument("--trials", type=_count, default=50, metavar="N",
                        help="trials per skill and encoder (generalisation; default 50)")
    parser.add_argument("--scenes", type=_count, default=50, metavar="N",
                        help="random scenes besides the study's four (task campaign; default 50)")
    parser.add_argument("--disturbed", type=_count, default=20, metavar="N",
                        help="random scenes with a scripted disturbance: camera covered or container moved "
                             "(task campaign; default 20)")
    parser.add_argument("--workers", type=_workers, default=1, metavar="N",
                        help="parallel processes, or the CPUs of the local Ray cluster (default 1)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local",
                        help="where episodes run: this machine's processes (default) or a Ray cluster")
    parser.add_argument("--address", metavar="ADDR",
                        help="Ray cluster to run on (HOST:PORT of its head, or 'auto'); default: a local one")
    parser.add_argument("--fresh", action="store_true",
                        help="start over: forget the episodes a previous run left in --out")
    parser.add_argument("--seed", type=int, default=0, help="base seed of scenes and episodes (default 0)")
    parser.add_argument("--split", choices=SPLITS, default=DEFAULT_SPLIT,
                        help="random scenes to run on: dev (to look for failures and tune) or test (to report; "
                             f"never used in development; default {DEFAULT_SPLIT})")
    parser.add_argument("--max-time", type=float, metavar="S", help="robot-time limit per episode [s]")
    parser.add_argument("--task", metavar="FILE", help="reference task when TARGET is a skill folder")
    parser.add_argument("--arm", metavar="NAME|FILE",
                        help="the simulated arm of every campaign: a shipped robot "
                             "(xarm6, the default) or a robot file (docs/robots.md)")
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default {DEFAULT_OUT})")
    parser.add_argument("--json", action="store_true", help="print the summaries as one JSON object")
    parser.add_argument("--compare", action="append", default=[], metavar="REPORT.json",
                        help="compare each rate with a published report of the same campaign (its <campaign>.json, "
                             "e.g. docs/eval/task.json; repeatable): Fisher exact test per cell, Holm-corrected")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    record = parser.add_mutually_exclusive_group()
    record.add_argument("--record-failures", action="store_true",
                        help="record every failed episode (video, wrist images, trace) into OUT/replays/ with "
                             "its replay page; the report links each failure to it")
    record.add_argument("--record-all", action="store_true", help="record every episode, like --record-failures")
    parser.set_defaults(handler=run)


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, not {text!r}")
    return value


def _workers(text: str) -> int:
    value = _count(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1 worker, not {text!r}")
    return value


def resolve_target(path: str, task: str | None = None):
    """A :class:`~skilldsl.evaluation.Target` for a task file or a skill folder (UserError otherwise)."""
    from skilldsl.evaluation import Target

    target = Path(path)
    if target.is_dir() or target.name == "skill.yaml":
        from skilldsl.skills.folder import Skill

        skill = Skill.load(target)
        folder = target if target.is_dir() else target.parent
        candidates = [Path(task)] if task else [folder.resolve().parent.parent / REFERENCE_TASK, REFERENCE_TASK]
        reference = next((c for c in candidates if c.is_file()), None)
        if reference is None:
            raise UserError(f"no reference task for skill {skill.name!r} (looked for "
                            f"{', '.join(map(str, candidates))}); pass --task FILE")
        return Target(str(reference), skill.name, str(folder.resolve()))
    if not target.is_file():
        raise UserError("no such task file or skill folder", str(target))
    return Target(str(target))


def _encoders(text: str | None) -> tuple[str, ...]:
    from skilldsl.encoders import available_encoders

    known = available_encoders()
    if not text:
        return tuple(known)
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise UserError(f"unknown encoder(s) {', '.join(unknown) or '(none given)'} (available: {', '.join(known)})")
    return names


def _chosen(name: str, target):
    from skilldsl.evaluation import campaigns
    from skilldsl.evaluation.campaign import campaigns_for

    registry = campaigns()
    if name != "all":
        if name not in registry:
            raise UserError(f"unknown campaign {name!r} (available: {', '.join(registry)}, all)")
        if not registry[name].applies(target):
            raise UserError(f"campaign {name!r} ({registry[name].description}) does not fit this target",
                            target.task)
        return [registry[name]]
    chosen = campaigns_for(target)
    if not chosen:
        raise UserError(f"no evaluation campaign fits {target.task}", target.task)
    return chosen


def run(args) -> int:
    from skilldsl.api import load_task
    from skilldsl.evaluation import Settings, run_campaign
    from skilldsl.evaluation.provenance import provenance, provenance_markdown
    from skilldsl.evaluation.rates import compare
    from skilldsl.evaluation.report import comparison_markdown, write_json
    from skilldsl.files.outputs import write_atomic
    from skilldsl.replay.episodes import keep_replays, replay_section, with_recording

    if args.address and args.backend != "ray":
        raise UserError("--address names a Ray cluster: use it with --backend ray")
    published = _published(args.compare)
    target = resolve_target(args.target, args.task)
    if target.skill is not None and load_task(target.task).skill(target.skill) is None:
        raise UserError(f"task {target.task} declares no skill {target.skill!r}", target.task)
    load_task(target.task)   # a TaskError (a UserError) with every diagnostic, before any episode
    chosen = _chosen(args.campaign, target)
    arm = _arm(args.arm)
    # experiment-specific campaigns run the task with the encoders it declares, unless told otherwise
    own_encoders = args.encoders is None and all(campaign.exclusive for campaign in chosen)
    encoders = () if own_encoders else _encoders(args.encoders)
    settings = Settings(encoders, args.trials, args.scenes, args.seed, args.max_time, args.disturbed, args.split)
    out = Path(args.out)
    made_by = provenance(canonical_command(args, settings))
    _prepare(target, settings.encoders, not args.no_progress)
    unknown = sorted(set(published) - {campaign.name for campaign in chosen})
    if unknown:
        raise UserError(f"--compare: a report of campaign {unknown[0]!r}, which this command does not run",
                        published[unknown[0]][0])
    summaries, errors, differing = {}, 0, 0
    for campaign in chosen:
        try:
            specs = campaign.build(target, settings)
        except ValueError as error:
            raise UserError(f"campaign {campaign.name}: {error}") from None
        if arm is not None:
            specs = [_with_arm(spec, arm) for spec in specs]
        recording = args.record_failures or args.record_all
        if recording:
            specs = with_recording(specs, out / "replays" / campaign.name)
        results = episode_log_path(out, campaign.name)
        try:   # SIGTERM arrives as Terminated, a KeyboardInterrupt (the handler of skilldsl.cli.main)
            outcomes = run_campaign(specs, campaign.episode, workers=args.workers,
                                    progress=False if args.no_progress else None, description=campaign.name,
                                    backend=args.backend, address=args.address, results=results,
                                    fresh=args.fresh)
        except KeyboardInterrupt as stop:
            print(f"skilldsl eval: interrupted; the finished episodes of {campaign.name} are in {results}: run the "
                  "same command again to resume", file=sys.stderr)
            return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED
        errors += sum(o["status"] != "ok" for o in outcomes)
        summary = campaign.summarise(outcomes)
        scenes = f"\nScenes: {SPLIT_NOTE[settings.split]}\n" if campaign.scenes else ""
        markdown = provenance_markdown(made_by) + scenes + "\n" + campaign.render(summary)
        if recording:
            kept = keep_replays(outcomes, only_failures=args.record_failures)
            markdown += replay_section(kept, out / f"{campaign.name}.md", only_failures=args.record_failures)
        (out / f"{campaign.name}.md").parent.mkdir(parents=True, exist_ok=True)
        write_atomic(out / f"{campaign.name}.md", markdown)
        figures = campaign.plot(outcomes, summary, out) if campaign.plot else []
        rates = campaign.rates(summary)
        report = {"campaign": campaign.name, "provenance": made_by, "settings": settings.__dict__,
                  "target": target.__dict__, "summary": summary, "rates": [rate.to_dict() for rate in rates],
                  "outcomes": f"{campaign.name}.outcomes.json"}
        comparison = None
        if campaign.name in published:
            comparison = compare(published[campaign.name][1], rates)
            report["comparison"] = {"published": published[campaign.name][0],
                                    "cells": [c.to_dict() for c in comparison]}
            differing += sum(c.differs for c in comparison)
        write_json(out / f"{campaign.name}.json", report)
        write_json(out / f"{campaign.name}.outcomes.json", {"campaign": campaign.name, "outcomes": outcomes})
        summaries[campaign.name] = summary
        if comparison is not None and not args.json:
            print(f"{campaign.name} against {published[campaign.name][0]}:\n\n{comparison_markdown(comparison)}\n")
        if not args.json:
            print(markdown)
            for path in [out / f"{campaign.name}.md", out / f"{campaign.name}.json",
                         out / f"{campaign.name}.outcomes.json", *figures]:
                print(f"wrote {path}")
    figure = _demonstrations(target, out)
    if figure is not None and not args.json:
        print(f"wrote {figure}")
    if args.json:
        json.dump(summaries, sys.stdout, indent=1)
        print()
    if errors:
        print(f"skilldsl eval: {errors} episode(s) raised or crashed; see the outcomes in {out}", file=sys.stderr)
    if differing:
        print(f"skilldsl eval: {differing} rate(s) differ from the published report(s) beyond noise",
              file=sys.stderr)
    return EXIT_EPISODE_ERRORS if errors or differing else EXIT_OK


def _published(paths: list[str]) -> dict[str, tuple[str, list]]:
    """``--compare`` reports by campaign name: (path, rates), read and checked before any episode runs."""
    from skilldsl.evaluation.rates import Rate
    from skilldsl.files.inputs import read_regular_file

    found: dict[str, tuple[str, list]] = {}
    for path in paths:
        try:
            report = json.loads(read_regular_file(path, MAX_REPORT_BYTES))
            name = report["campaign"]
            rates = [Rate.from_dict(rate) for rate in report["rates"]]
        except FileNotFoundError:
            raise UserError("no such report", path) from None
        except OSError as error:
            raise UserError(f"cannot read the report: {error.strerror or error}", path) from None
        except ValueError as error:
            raise UserError(f"not a report's JSON: {error}", path) from None
        except (KeyError, TypeError):
            raise UserError("not a campaign report (<campaign>.json with 'campaign' and 'rates', as skilldsl eval "
                            "writes it)", path) from None
        if name in found:
            raise UserError(f"a second report of campaign {name!r} (the first: {found[name][0]})", path)
        found[name] = (path, rates)
    return found


def canonical_command(args, settings) -> list[str]:
    """The arguments of this campaign with every setting explicit (a later change of a default does not
    change what the recorded command means); ``--out``, ``--json`` and progress are left out."""
    command = ["eval", args.target, "--campaign", args.campaign]
    if settings.encoders:
        command += ["--encoders", ",".join(settings.encoders)]
    command += ["--trials", str(settings.trials), "--scenes", str(settings.scenes), "--disturbed",
                str(settings.disturbed), "--seed", str(settings.seed), "--split", settings.split,
                "--workers", str(args.workers)]
    if settings.max_time is not None:
        command += ["--max-time", f"{settings.max_time:g}"]
    if args.task:
        command += ["--task", args.task]
    if getattr(args, "arm", None):
        command += ["--arm", args.arm]
    return command


def _arm(arm: str | None) -> str | None:
    """The robot file of ``--arm`` (checked now, before any episode), None for the default xArm6."""
    if arm is None:
        return None
    from skilldsl.sim.description import DEFAULT_ARM, load_robot

    description = load_robot(arm)
    return None if description.source == load_robot(DEFAULT_ARM).source else description.source


def _with_arm(spec, arm: str):
    """An episode spec (or its dict) whose episode builds the cell with the robot file ``arm``."""
    if isinstance(spec, dict):
        return {**spec, "options": {**spec.get("options", {}), "arm": arm}}
    return dataclasses.replace(spec, options={**spec.options, "arm": arm})


def episode_log_path(out: Path, campaign: str) -> Path:
    """The results file of ``campaign`` in ``out`` (:mod:`skilldsl.evaluation.episode_log`)."""
    return out / f"{campaign}.episodes.jsonl"


def _demonstrations(target, out: Path):
    """demonstrations.png of the task's skill folders (like the study's Figure 4), None without demos."""
    from skilldsl.evaluation.plots import demonstrations_figure

    task = target.load()
    base = Path(task.path).parent if task.path else Path(".")
    return demonstrations_figure([base / s.path for s in task.skills], out / "demonstrations.png")


def _prepare(target, encoders, progress: bool) -> None:
    """Train missing models before any episode (episodes in parallel processes then only load them)."""
    from skilldsl.evaluation.episode import prepare_models
    from skilldsl.evaluation.tasks import variants

    for _, variant in variants(target):
        prepare_models(variant.load(), encoders, progress=None if progress else False)
