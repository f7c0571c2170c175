"""``skilldsl demos check SKILL`` and ``skilldsl demos plot SKILL -o demos.png``.

``check`` reads every demonstration of a skill folder and reports what :mod:`skilldsl.demos.checks` finds as
``path:line: severity: message [check]``; exit code 2 when a file cannot be read or an error was found, 1 with
``--strict`` when only warnings were, 0 otherwise. ``plot`` draws them (:mod:`skilldsl.demos.plot`).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from skilldsl.errors import DemoError, UserError

EXIT_OK, EXIT_WARNINGS, EXIT_INVALID = 0, 1, 2


def register(commands) -> None:
    check = commands.add_parser("check", help="check a skill's demonstrations before training",
                                description="Check every demonstration of SKILL: gaps, jumps, quaternion sign "
                                            "flips, millimetres for metres, a gripper that never moves, and "
                                            "demonstrations that disagree in how they end.")
    check.add_argument("skill", metavar="SKILL", help="skill folder (or NAME for skills/NAME)")
    check.add_argument("--strict", action="store_true", help="exit 1 when there are warnings")
    check.add_argument("--format", choices=("text", "json"), default="text",
                       help="text (default) or json (a list of findings: severity, check, message, path, line)")
    check.set_defaults(handler=run_check)
    plot = commands.add_parser("plot", help="draw a skill's demonstrations",
                               description="Draw every demonstration of SKILL: paths from above and from the "
                                           "side, position, orientation and gripper against time (PNG).")
    plot.add_argument("skill", metavar="SKILL", help="skill folder (or NAME for skills/NAME)")
    plot.add_argument("-o", "--output", required=True, metavar="PNG", help="the figure to write")
    plot.set_defaults(handler=run_plot)


def skill_folder(text: str) -> Path:
    """A skill folder as the demos commands take one: a folder, else ``skills/NAME``."""
    given = Path(text)
    if given.is_dir():
        return given
    if (Path("skills") / text).is_dir():
        return Path("skills") / text
    raise UserError("skill folder not found (nor is there a skills/NAME folder)", text)


def demo_files(folder: Path) -> tuple[list[Path], float | str]:
    """The demonstration files of a skill folder and its gripper scale (skill.yaml's, if it has one)."""
    from skilldsl.skills.settings import SKILL_FILE, SkillSettings

    demos, scale = folder / "demos", "unit"
    if (folder / SKILL_FILE).is_file():
        settings = SkillSettings.load(folder)
        demos, scale = folder / settings.demos_folder, settings.gripper_scale
    files = sorted(demos.glob("*.csv")) if demos.is_dir() else []
    if not files:
        raise DemoError("no demonstrations (*.csv) in folder", str(demos))
    return files, scale


def run_check(args) -> int:
    from skilldsl.demos.checks import Demo, Finding, check_demos
    from skilldsl.demos.io import load_demo_lines

    files, scale = demo_files(skill_folder(args.skill))
    demos, findings = [], []
    for path in files:
        try:
            trajectory, lines = load_demo_lines(path, scale)
        except DemoError as error:
            findings.append(Finding("error", "format", error.message, error.path or str(path), error.line))
            continue
        demos.append(Demo(trajectory, str(path), lines))
    findings += check_demos(demos)
    if args.format == "json":
        print(json.dumps([f.to_dict() for f in findings], indent=1))
    else:
        for finding in findings:
            print(finding, file=sys.stderr if finding.severity == "error" else sys.stdout)
        errors = sum(f.severity == "error" for f in findings)
        print(f"{len(files)} demonstrations: {errors} error{'s' * (errors != 1)}, "
              f"{len(findings) - errors} warning{'s' * (len(findings) - errors != 1)}")
    if any(f.severity == "error" for f in findings):
        return EXIT_INVALID
    return EXIT_WARNINGS if findings and args.strict else EXIT_OK


def run_plot(args) -> int:
    from skilldsl.demos.io import load_demo
    from skilldsl.demos.plot import demonstrations_plot
    from skilldsl.files.outputs import check_output

    folder = skill_folder(args.skill)
    files, scale = demo_files(folder)
    out = check_output(args.output, inputs=files)
    demos = [(path.name, load_demo(path, scale)) for path in files]
    demonstrations_plot(demos, out, f"{folder.resolve().name}: {len(demos)} demonstrations")
    print(out)
    return EXIT_OK
