"""``skilldsl train SKILL_DIR --encoder NAME|all [--set key=value ...]``: fit encoders, save them in the skill.

Each model is written to ``SKILL_DIR/models/<encoder>.npz`` (with its fingerprint next to it) and the
command prints where. ``--set`` values are YAML scalars (``epochs=200``, ``hidden=[64,64]``,
``verbose=false``) and override the skill.yaml hyperparameters; a key may be qualified with the encoder
(``gcbc.epochs=200``), which is required when it does not belong to every selected encoder.
"""

from __future__ import annotations

import argparse
import json
import logging

from skilldsl.errors import UserError

log = logging.getLogger(__name__)
DESCRIPTION = ("Train a skill's motion encoders on its demonstrations "
               "and save the models into the skill folder.")
EXAMPLES = """
skilldsl train skills/pick                           # the skill's own encoder (skill.yaml)
skilldsl train skills/pick --encoder all             # every encoder
skilldsl train skills/pour --encoder gmr --set n_components=8
skilldsl train skills/pick --encoder gcbc --set gcbc.epochs=200   # needs pip install 'skilldsl[gcbc]'
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("train", help="train a skill's motion encoders and save the models",
                                   description=DESCRIPTION)
    parser.add_argument("skill_dir", metavar="SKILL_DIR", help="skill folder (with skill.yaml and demos/)")
    parser.add_argument("--encoder", default=None, metavar="NAME|all",
                        help="encoder to train (default: the skill's encoder; 'all' for every encoder)")
    parser.add_argument("--set", dest="settings", action="append", default=[], metavar="KEY=VALUE",
                        help="override a hyperparameter (YAML value; KEY or ENCODER.KEY); repeatable")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON list: encoder, skill, demonstrations and model path per model")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from skilldsl.skills.folder import Skill

    skill = Skill.load(args.skill_dir)
    names = selected_encoders(args.encoder, skill)
    overrides = parse_settings(args.settings, names)
    trained = []
    for name in names:
        log.debug(f"training {name} on {skill.folder} with overrides {overrides.get(name) or {}}")
        encoder, path = skill.train(name, overrides.get(name))
        trained.append({"encoder": name, "skill": skill.name, "demonstrations": len(skill.demo_files()),
                        "model": str(path)})
        if not args.json:
            print(f"trained {name} for skill {skill.name!r} on {len(skill.demo_files())} demonstrations -> {path}")
    if args.json:
        print(json.dumps(trained, indent=1))
    return 0


def selected_encoders(choice: str | None, skill) -> list[str]:
    """Encoder names for ``--encoder`` (None: the skill's default, 'all': every registered encoder)."""
    from skilldsl.encoders import available_encoders, encoder_class

    if choice is None:
        return [skill.default_encoder]
    if choice == "all":
        return available_encoders()
    encoder_class(choice)  # raises UserError listing the available encoders
    return [choice]


def parse_settings(settings: list[str], encoders: list[str]) -> dict[str, dict]:
    """``["gcbc.epochs=200", "seed=1"]`` -> ``{"gcbc": {"epochs": 200, "seed": 1}, ...}`` (validated)."""
    from skilldsl.encoders import encoder_class
    from skilldsl.skills.folder import check_hyperparameter

    result: dict[str, dict] = {name: {} for name in encoders}
    for setting in settings:
        key, value = _split(setting)
        prefix, _, short = key.rpartition(".")
        targets = [prefix] if prefix else [n for n in encoders if short in encoder_class(n)._param_names()]
        if prefix and prefix not in encoders:
            raise UserError(f"--set {setting}: encoder {prefix!r} is not being trained ({', '.join(encoders)})")
        if not targets:
            raise UserError(f"--set {setting}: no selected encoder has a hyperparameter {short!r}")
        if not prefix and len(encoders) > 1 and len(targets) < len(encoders):
            missing = [n for n in encoders if n not in targets]
            raise UserError(f"--set {setting}: {', '.join(missing)} {'has' if len(missing) == 1 else 'have'} no "
                            f"hyperparameter {short!r}; write ENCODER.{short}=VALUE")
        for name in targets:
            try:
                check_hyperparameter(name, short, value)
            except UserError as exc:
                raise UserError(f"--set {setting}: {exc.message}") from None
            result[name][short] = value
    return result


def _split(setting: str):
    import yaml

    from skilldsl.skills.folder import yaml_value

    key, sep, text = setting.partition("=")
    key = key.strip()
    if not sep or not key:
        raise UserError(f"--set {setting!r}: expected KEY=VALUE")
    try:
        value = yaml_value(text) if text.strip() else None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc)
        raise UserError(f"--set {setting}: value is not valid YAML ({problem})") from None
    if value is None:
        raise UserError(f"--set {setting}: missing value")
    return key, value
