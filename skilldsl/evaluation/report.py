"""Campaign reports: markdown tables laid out like the study's Tables V and VI, and a JSON dump.

Cells read ``k/n (p%, lo-hi%)``: the rate and its 95% Wilson interval (:mod:`~skilldsl.evaluation.rates`). The
study's own numbers (Blengini et al., Tables V-VI: GCBC, DMP, GMM-GMR on the real xArm6) are in
:data:`STUDY_TABLE_V` and :data:`STUDY_TABLE_VI`, shown next to ours for the encoders they share (gcbc, dmp,
gmr). """

from __future__ import annotations

import json
import re
from collections import Counter
from pathlib import Path
from typing import Any

from skilldsl.evaluation.rates import Comparison, fraction
from skilldsl.files.outputs import write_atomic

#: Table V of the study: successes / trials per skill and encoder
STUDY_TABLE_V = {"pick": {"gcbc": (9, 15), "dmp": (15, 15), "gmr": (14, 15)},
                 "place": {"gcbc": (5, 15), "dmp": (7, 15), "gmr": (15, 15)},
                 "pour": {"gcbc": (1, 6), "dmp": (4, 6), "gmr": (5, 6)}}
#: Table VI of the study (four scenarios): TSR and SSR per skill
STUDY_TABLE_VI = {"TSR": {"gcbc": 1, "dmp": 0, "gmr": 3}, "SSR_PICK": {"gcbc": 3, "dmp": 4, "gmr": 3},
                  "SSR_PLACE": {"gcbc": 2, "dmp": 0, "gmr": 3}, "SSR_POUR": {"gcbc": 1, "dmp": 0, "gmr": 3}}
STUDY_SCENARIOS = 4




def table(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub markdown table (first column left-aligned, the others right-aligned)."""
    lines = ["| " + " | ".join(header) + " |", "|" + ":---|" + "---:|" * (len(header) - 1)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _encoders(cells: dict[str, dict[str, Any]]) -> list[str]:
    seen: list[str] = []
    for by_encoder in cells.values():
        seen += [e for e in by_encoder if e not in seen]
    return seen


def reason_kind(reason: str) -> str:
    """A failure reason without its numbers, so that failures of one kind count together: "place failure:
    refused: unreachable pose at t=7.36 s (TCP [...])" -> "place failure: refused: unreachable pose",
    "pour: 71% of the particles in the box" -> "pour: #% of the particles in the box"."""
    kind = reason.split(" at t=")[0].split(" at ")[0] if " at t=" in reason or " hit " in reason else reason
    kind = re.sub(r"\[[^\]]*\]", "[...]", kind)
    return re.sub(r"(?<![A-Za-z_\d])-?\d+(\.\d+)?", "#", kind)


def _reasons(reasons: dict[str, int], top: int = 3) -> str:
    kinds: Counter = Counter()
    for text, count in reasons.items():
        kinds[reason_kind(text)] += count
    return "; ".join(f"{count}x {text}" for text, count in kinds.most_common(top)) or "-"


def generalisation_markdown(summary: dict) -> str:
    """Table V: success rate per skill and encoder from unseen start and goal poses, with the study's."""
    cells = summary["cells"]
    encoders = _encoders(cells)
    rows, notes, details = [], [], []
    for skill, by_encoder in cells.items():
        row = [skill.upper()]
        for encoder in encoders:
            cell = by_encoder.get(encoder)
            row.append(fraction(cell["success"], cell["valid"]) if cell else "-")
            if cell and (cell["invalid"] or cell["errors"]):
                notes.append(f"{skill}/{encoder}: {cell['invalid']} invalid, {cell['errors']} errors")
            if cell:
                details.append([skill.upper(), encoder, fraction(cell["success"], cell["valid"]),
                                _fmt(cell["sim_time_mean"]), _fmt(cell["wall_time_mean"]),
                                _fmt(cell["perception_mm_mean"]), _fmt(cell["perception_deg_mean"]),
                                _reasons(cell["reasons"])])
        rows.append(row)
    parts = ["### Generalisation: success rate from unseen start and goal poses (cf. the study's Table V)", "",
             table(["Skill"] + encoders, rows)]
    if notes:
        parts += ["", "Invalid trials (the setup failed, or the goal's tags were not in view) are left out of "
                  "the rate: " + "; ".join(notes) + "."]
    parts += ["", _study_v(), "", "#### Details", "",
              table(["Skill", "Encoder", "Success", "Sim time [s]", "Wall time [s]", "Perception [mm]",
                     "Perception [deg]", "Most frequent failures"], details)]
    return "\n".join(parts) + "\n"


def _study_v() -> str:
    encoders = ["gcbc", "dmp", "gmr"]
    rows = [[skill.upper()] + [fraction(*STUDY_TABLE_V[skill][e]) for e in encoders] for skill in STUDY_TABLE_V]
    return "The study's Table V (real xArm6):\n\n" + table(["Skill", "GCBC", "DMP", "GMM-GMR"], rows)


def task_markdown(summary: dict) -> str:
    """Table VI: TSR and SSR per encoder, plain and robust task side by side, per scene set."""
    parts = []
    titles = {"study": "the study's four scenarios", "random": "random scenes",
              "disturbed": "random scenes with a disturbance (camera covered, or container moved)"}
    for scene_set, by_variant in summary["cells"].items():
        variants = list(by_variant)
        encoders = _encoders(by_variant)
        header = ["Metric"] + [f"{e} {v}" for e in encoders for v in variants]
        metrics = [("TSR", lambda c: c["tsr"])] + [
            (f"SSR_{k.upper()}", lambda c, k=k: c["ssr"][k]) for k in ("pick", "place", "pour")]
        rows = []
        for label, value in metrics:
            row = [label]
            for encoder in encoders:
                for variant in variants:
                    cell = by_variant[variant].get(encoder)
                    row.append(fraction(value(cell), cell["total"]) if cell else "-")
            rows.append(row)
        parts += [f"### High-level task on {titles.get(scene_set, scene_set)} (cf. the study's Table VI)", "",
                  table(header, rows), "", _task_details(by_variant, encoders), ""]
    parts += [_study_vi()]
    scenarios = summary.get("study_scenarios")
    if scenarios:
        parts += ["", _scenario_grid(scenarios)]
    return "\n".join(parts) + "\n"


def _task_details(by_variant: dict, encoders: list[str]) -> str:
    rows = []
    for variant, by_encoder in by_variant.items():
        for encoder in encoders:
            c = by_encoder.get(encoder)
            if c is None:
                continue
            rows.append([variant, encoder, c["errors"], c["false_success"], _fmt(c["sim_time_mean"]),
                         _fmt(c["wall_time_mean"]), _fmt(c["real_time_factor_mean"]),
                         f"{_fmt(c['perception_mm_mean'])} / {_fmt(c['perception_mm_max'])}",
                         f"{_fmt(c['perception_deg_mean'])} / {_fmt(c['perception_deg_max'])}",
                         _reasons(c["reasons"])])
    return table(["Task", "Encoder", "Errors", "False successes", "Sim time [s]", "Wall time [s]", "x real time",
                  "Perception mean/max [mm]", "Perception mean/max [deg]", "Most frequent failures"], rows)


def _study_vi() -> str:
    encoders = ["gcbc", "dmp", "gmr"]
    rows = [[metric] + [fraction(values[e], STUDY_SCENARIOS) for e in encoders]
            for metric, values in STUDY_TABLE_VI.items()]
    return "The study's Table VI (real xArm6, four scenarios):\n\n" + table(["Metric", "GCBC", "DMP", "GMM-GMR"], rows)


def _scenario_grid(scenarios: dict[str, dict[str, int]]) -> str:
    from skilldsl.evaluation.progress import PROGRESS

    columns: list[str] = []
    for by_key in scenarios.values():
        columns += [k for k in by_key if k not in columns]
    rows = [[name] + [PROGRESS[by_key[k]] if k in by_key else "" for k in columns]
            for name, by_key in scenarios.items()]
    return "Per scenario (task/encoder):\n\n" + table(["Scenario"] + columns, rows)


def _fmt(value) -> str:
    return "-" if value is None else f"{value:.2f}" if isinstance(value, float) else str(value)


def write_json(path: str | Path, data: Any) -> Path:
    """Write ``data`` as indented JSON (creating folders), atomically; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, json.dumps(data, indent=1, sort_keys=False) + "\n")
    return path


def comparison_markdown(comparisons: list[Comparison]) -> str:
    """``skilldsl eval --compare``: each cell's published and new rate, the p-value, the verdict."""
    rows = []
    for c in comparisons:
        verdict = ("only published" if c.new is None else "only new" if c.published is None
                   else "DIFFERS" if c.differs else "same within noise")
        rows.append([c.cell, c.published.text() if c.published else "-", c.new.text() if c.new else "-",
                     "-" if c.p_value is None else f"{c.p_value:.3g}", verdict])
    return table(["Cell", "Published", "New", "p (Fisher exact)", "Verdict"], rows)
