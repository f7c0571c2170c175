"""Skill folders: demonstrations, encoder settings and the trained models cached next to them.

A skill lives in ``skills/<name>/``::

    skills/pick/
        skill.yaml          settings (below)
        demos/*.csv         demonstrations (t,x,y,z,qx,qy,qz,qw,gripper)
        models/gmr.npz      trained models, written on first use (and their fingerprints, models/gmr.json)

``skill.yaml``::

    name: pick                      # defaults to the folder name
    description: grasp an object from above
    encoder: gmr                    # default encoder of the skill
    encoders:                       # per-encoder hyperparameter overrides
      gmr: {n_components: 4}
      gcbc: {epochs: 2000}
    gripper_scale: unit             # "unit" (0..1) or "xarm" (0..850) in the demonstration files
    demos: demos                    # demonstration folder, relative to the skill folder
    duration: 3.0                   # default duration of a generated motion [s] (optional)
    dt: 0.02                        # default sampling period of a generated motion [s]

Use::

    skill = Skill.load("skills/pick")
    encoder = skill.encoder()                 # trains on first use, then loads the cached model
    trajectory = skill.generate(start, goal)

A model is retrained when its fingerprint (hash of the demonstration files, the encoder name, its
hyperparameters and the gripper scale) no longer matches the one recorded when it was trained.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from skilldsl.demos import DEFAULT_DT, Trajectory, load_demos
from skilldsl.demos.io import read_demo_bytes
from skilldsl.encoders import Encoder, encoder_class, load_encoder, make_encoder
from skilldsl.errors import ModelError, SkillError, UserError
from skilldsl.files.inputs import MAX_YAML_BYTES, NoAliasLoader, is_dir, is_file, read_regular_file
from skilldsl.files.outputs import check_output, write_atomic
from skilldsl.geometry import Pose

SKILL_FILE = "skill.yaml"
MODELS_FOLDER = "models"
GRIPPER_SCALES = ("unit", "xarm")
#: hyperparameters that change how training looks, not what it learns (left out of fingerprints)
NON_LEARNING_PARAMS = frozenset({"verbose"})


class SkillYamlLoader(NoAliasLoader):
    """YAML's safe loader without aliases that also reads ``1e-3`` as a number (YAML 1.2 floats; PyYAML's 1.1
    needs ``1.0e-3``)."""


SkillYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def yaml_value(text: str) -> Any:
    """``text`` parsed as a YAML value the way skill.yaml is (raises yaml.YAMLError)."""
    return yaml.load(text, Loader=SkillYamlLoader)


_KEYS = ("name", "description", "encoder", "encoders", "gripper_scale", "demos", "duration", "dt")


@dataclass
class Skill:
    """A skill folder: where it is, its settings and (after loading) its cached encoders."""

    folder: Path
    name: str
    description: str = ""
    default_encoder: str = "gmr"
    hyperparameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    gripper_scale: str = "unit"
    demos_folder: str = "demos"
    duration: float | None = None
    dt: float = DEFAULT_DT
    #: encoder name -> (fingerprint, fitted encoder)
    _cache: dict[str, tuple[str, Encoder]] = field(default_factory=dict, init=False, repr=False, compare=False)

    # --- loading ------------------------------------------------------------------------------------------
    @classmethod
    def load(cls, path) -> Skill:
        """Read ``path`` (a skill folder or its skill.yaml); raises :class:`SkillError` with path:line:col."""
        path = Path(path)
        file = path if path.name == SKILL_FILE or path.suffix in (".yaml", ".yml") else path / SKILL_FILE
        if not is_dir(file.parent):
            raise SkillError("skill folder not found", str(file.parent))
        if not is_file(file):
            raise SkillError(f"no {SKILL_FILE} in skill folder", str(file.parent))
        return _SkillReader(file).read()

    @classmethod
    def find(cls, name: str, roots=("skills",)) -> Skill:
        """The skill folder ``<root>/<name>`` in the first of ``roots`` that has one (SkillError if none)."""
        for root in roots:
            if (Path(root) / name / SKILL_FILE).is_file():
                return cls.load(Path(root) / name)
        searched = ", ".join(str(Path(root) / name) for root in roots)
        raise SkillError(f"skill {name!r} not found (looked for {SKILL_FILE} in {searched})")

    def demos(self) -> list[Trajectory]:
        """The demonstrations, sorted by file name (raises DemoError for a missing folder or a bad file)."""
        return load_demos(self.folder / self.demos_folder, gripper_scale=self.gripper_scale)

    def demo_files(self) -> list[Path]:
        return sorted((self.folder / self.demos_folder).glob("*.csv"))

    def input_files(self) -> list[Path]:
        """Every file of the skill a command reads: skill.yaml, the demonstrations, the models."""
        models = self.folder / MODELS_FOLDER
        cached = sorted(models.iterdir()) if models.is_dir() else []
        return [self.folder / SKILL_FILE, *self.demo_files(), *cached]

    # --- models -------------------------------------------------------------------------------------------
    def model_path(self, encoder: str | None = None) -> Path:
        """Where the trained model of ``encoder`` (default: the skill's) is cached."""
        return self.folder / MODELS_FOLDER / f"{encoder or self.default_encoder}.npz"

    def encoder_params(self, name: str | None = None, overrides: dict | None = None) -> dict[str, Any]:
        """Hyperparameters of ``name``: the skill's overrides from skill.yaml, then ``overrides``."""
        name = name or self.default_encoder
        params = dict(self.hyperparameters.get(name, {}))
        for key, value in (overrides or {}).items():
            check_hyperparameter(name, key, value)
            params[key] = value
        return params

    def fingerprint(self, name: str | None = None, overrides: dict | None = None) -> str:
        """SHA-256 of the demonstration files, encoder name, learning hyperparameters and gripper scale."""
        name = name or self.default_encoder
        params = {k: v for k, v in make_encoder(name, **self.encoder_params(name, overrides)).get_params().items()
                  if k not in NON_LEARNING_PARAMS}
        digest = hashlib.sha256()
        header = {"encoder": name, "params": params, "gripper_scale": self.gripper_scale}
        digest.update(json.dumps(header, sort_keys=True, default=str).encode())
        files = self.demo_files()
        if not files:
            self.demos()  # raises the DemoError that explains what is missing
        for file in files:
            digest.update(file.name.encode() + b"\0" + read_demo_bytes(file) + b"\0")
        return digest.hexdigest()

    def encoder(self, name: str | None = None, overrides: dict | None = None,
                train_if_missing: bool = True) -> Encoder:
        """The fitted encoder ``name`` (default: the skill's).

        Returned from memory, else loaded from the skill folder when its model is up to date, else trained
        (when ``train_if_missing``; SkillError otherwise) and saved. Up to date means trained on the current
        demonstration files with the current hyperparameters: skill.yaml's plus ``overrides``, or, when
        ``overrides`` is None, the overrides the model was trained with (``skilldsl train --set``).
        """
        name = name or self.default_encoder
        encoder_class(name)
        if overrides is None:
            overrides = self.recorded(name).get("overrides") or {}
        fingerprint = self.fingerprint(name, overrides)
        cached = self._cache.get(name)
        if cached is not None and cached[0] == fingerprint:
            return cached[1]
        path = self.model_path(name)
        encoder = None
        if self.recorded(name).get("fingerprint") == fingerprint and path.is_file():
            try:
                encoder = load_encoder(path, expected=name)
            except ModelError:
                if not train_if_missing:
                    raise
        if encoder is None:
            if not train_if_missing:
                state = "out of date" if path.is_file() else "missing"
                raise SkillError(f"model of encoder {name!r} is {state}; run `skilldsl train {self.folder} "
                                 f"--encoder {name}`", str(path))
            encoder, _ = self.train(name, overrides)
        self._cache[name] = (fingerprint, encoder)
        return encoder

    def train(self, name: str | None = None, overrides: dict | None = None) -> tuple[Encoder, Path]:
        """Fit encoder ``name`` on the demonstrations, save it into the skill folder; returns (encoder, path)."""
        name = name or self.default_encoder
        params = self.encoder_params(name, overrides)
        fingerprint = self.fingerprint(name, overrides)
        path = self._writable_model_path(name)
        try:
            encoder = make_encoder(name, **params).fit(self.demos())
        except (ValueError, TypeError) as exc:
            raise SkillError(f"cannot train encoder {name!r} with {params}: {exc}", str(self.folder)) from None
        not_finite = [key for key, array in encoder._learned_state().items() if not np.all(np.isfinite(array))]
        if not_finite:
            raise SkillError(f"training encoder {name!r} gave non-finite values ({', '.join(not_finite)}); the "
                             "demonstrations are degenerate (too short, or without motion)", str(self.folder))
        encoder.save(path)
        record = {"encoder": name, "fingerprint": fingerprint, "params": params, "overrides": overrides or {},
                  "demos": [f.name for f in self.demo_files()]}
        write_atomic(path.with_suffix(".json"), json.dumps(record, indent=1, default=str) + "\n")
        self._cache[name] = (fingerprint, encoder)
        return encoder, path

    def _writable_model_path(self, name: str) -> Path:
        """Where to save the model of ``name``, checked before training: the models folder must be a real
        folder inside the skill folder (a link elsewhere would write outside it), the model not a folder."""
        folder = self.folder / MODELS_FOLDER
        if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
            what = "a symbolic link" if folder.is_symlink() else "not a folder"
            raise SkillError(f"{MODELS_FOLDER} is {what}; models are written only into a {MODELS_FOLDER} folder "
                             "inside the skill folder", str(folder))
        try:
            folder.mkdir(exist_ok=True)
        except OSError as error:
            raise SkillError(f"cannot create the models folder: {error.strerror or error}", str(folder)) from None
        path = self.model_path(name)
        for target in (path, path.with_suffix(".json")):
            check_output(target)
        return path

    def recorded(self, name: str) -> dict:
        """What was recorded when the model of ``name`` was trained (fingerprint, params, overrides, demos);
        empty when there is no (readable) record."""
        sidecar = self.model_path(name).with_suffix(".json")
        try:
            record = json.loads(sidecar.read_text())
        except (OSError, ValueError):
            return {}
        return record if isinstance(record, dict) else {}

    def generate(self, start: Pose, goal: Pose, encoder: str | None = None, duration: float | None = None,
                 dt: float | None = None, **skill_params) -> Trajectory:
        """A motion from ``start`` to ``goal`` with the skill's (or the given) encoder and default timing."""
        return self.encoder(encoder).generate(start, goal, duration=self.duration if duration is None else duration,
                                              dt=self.dt if dt is None else dt, **skill_params)


def check_hyperparameter(encoder: str, key: str, value: Any) -> None:
    """Raise UserError when ``key`` is not a hyperparameter of ``encoder`` or ``value`` has the wrong type.

    The accepted types are those of the parameter's annotation (``int | str``, ``float | None``, ...), or
    without one that of its default value. int accepts integers, float any number, tuple and list accept
    lists; booleans are never numbers. Unannotated parameters whose default is None accept anything.
    """
    cls = encoder_class(encoder)
    parameters = {p.name: p for p in inspect.signature(cls.__init__).parameters.values() if p.name != "self"}
    if key not in parameters:
        raise UserError(f"encoder {encoder!r} has no hyperparameter {key!r} (has: {', '.join(cls._param_names())})")
    kinds = _accepted_kinds(parameters[key])
    if kinds is not None and not any(_is_kind(value, kind) for kind in kinds):
        expected = " or ".join(_KIND_NAMES.get(kind, f"a {kind}") for kind in kinds)
        raise UserError(f"hyperparameter {key!r} of encoder {encoder!r} must be {expected}, got {value!r}")


_KIND_NAMES = {"bool": "true or false", "int": "an integer", "float": "a number", "str": "a string",
               "list": "a list", "tuple": "a list", "None": "null"}


def _accepted_kinds(parameter: inspect.Parameter) -> list[str] | None:
    """Type names a hyperparameter accepts, or None for anything."""
    annotation = parameter.annotation
    if isinstance(annotation, str) and annotation:
        kinds = [part.strip() for part in annotation.split("|")]
        return kinds if all(kind in _KIND_NAMES for kind in kinds) else None
    if isinstance(annotation, type) and annotation.__name__ in _KIND_NAMES:
        return [annotation.__name__]
    default = parameter.default
    if default is inspect.Parameter.empty or default is None:
        return None
    return [type(default).__name__] if type(default).__name__ in _KIND_NAMES else None


def _is_kind(value: Any, kind: str) -> bool:
    if kind == "None":
        return value is None
    if kind == "bool":
        return isinstance(value, bool)
    if isinstance(value, bool):
        return False
    checks = {"int": int, "float": (int, float), "str": str, "list": (list, tuple), "tuple": (list, tuple)}
    return isinstance(value, checks[kind])


class _SkillReader:
    """Parse and validate one skill.yaml, reporting errors at the offending YAML node."""

    def __init__(self, file: Path):
        self.file = file

    def error(self, message: str, node: yaml.Node | None = None) -> SkillError:
        if node is None:
            return SkillError(message, str(self.file))
        mark = node.start_mark
        return SkillError(message, str(self.file), mark.line + 1, mark.column + 1)

    def read(self) -> Skill:
        try:
            loader = SkillYamlLoader(read_regular_file(self.file, MAX_YAML_BYTES).decode("utf-8-sig"))
            try:
                root = loader.get_single_node()
                data = loader.construct_document(root) if root is not None else None
            finally:
                loader.dispose()
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark
            line, column = (mark.line + 1, mark.column + 1) if mark else (None, None)
            raise SkillError(f"invalid YAML: {exc.problem}", str(self.file), line, column) from None
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise SkillError(f"cannot read skill file: {exc}", str(self.file)) from None
        if not isinstance(data, dict) or not isinstance(root, yaml.MappingNode):
            raise self.error("skill.yaml must be a mapping of settings (name, encoder, demos, ...)", root)
        nodes = self.key_nodes(root)
        return self.build(data, nodes)

    def key_nodes(self, mapping: yaml.MappingNode) -> dict[Any, tuple[yaml.Node, yaml.Node]]:
        return {key.value: (key, value) for key, value in mapping.value}

    def build(self, data: dict, nodes: dict) -> Skill:
        for key in data:
            if key not in _KEYS:
                raise self.error(f"unknown key {key!r} (expected one of: {', '.join(_KEYS)})", nodes[str(key)][0])
        kwargs: dict[str, Any] = {"folder": self.file.parent, "name": self.file.parent.name}
        for key, target in (("name", "name"), ("description", "description"), ("demos", "demos_folder")):
            if key in data:
                kwargs[target] = self.string(data[key], nodes[key][1], key)
        if "gripper_scale" in data:
            value = data["gripper_scale"]
            if value not in GRIPPER_SCALES:
                raise self.error(f"gripper_scale must be one of {', '.join(GRIPPER_SCALES)}, got {value!r}",
                                 nodes["gripper_scale"][1])
            kwargs["gripper_scale"] = value
        for key in ("duration", "dt"):
            if key in data and data[key] is not None:
                kwargs[key] = self.positive(data[key], nodes[key][1], key)
        if "encoder" in data:
            kwargs["default_encoder"] = self.encoder_name(data["encoder"], nodes["encoder"][1])
        if "encoders" in data:
            kwargs["hyperparameters"] = self.overrides(data["encoders"], nodes["encoders"][1])
        return Skill(**kwargs)

    def string(self, value: Any, node: yaml.Node, key: str) -> str:
        if not isinstance(value, str) or (key != "description" and not value.strip()):
            raise self.error(f"{key} must be a non-empty string, got {value!r}", node)
        return value

    def positive(self, value: Any, node: yaml.Node, key: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise self.error(f"{key} must be a positive number of seconds, got {value!r}", node)
        return float(value)

    def encoder_name(self, value: Any, node: yaml.Node) -> str:
        try:
            encoder_class(value if isinstance(value, str) else repr(value))
        except UserError as error:
            raise self.error(error.message, node) from None
        return value

    def overrides(self, value: Any, node: yaml.Node) -> dict[str, dict[str, Any]]:
        if value is None:
            return {}
        if not isinstance(value, dict) or not isinstance(node, yaml.MappingNode):
            raise self.error("encoders must map encoder names to hyperparameter mappings", node)
        result = {}
        for name, (key_node, value_node) in self.key_nodes(node).items():
            self.encoder_name(name, key_node)
            params = value[name] or {}
            if not isinstance(params, dict) or not isinstance(value_node, (yaml.MappingNode, yaml.ScalarNode)):
                raise self.error(f"hyperparameters of {name!r} must be a mapping", value_node)
            param_nodes = self.key_nodes(value_node) if isinstance(value_node, yaml.MappingNode) else {}
            for key, param in params.items():
                key_node, param_node = param_nodes.get(str(key), (value_node, value_node))
                try:
                    check_hyperparameter(name, key, param)
                except UserError as exc:
                    known = key in encoder_class(name)._param_names()
                    raise self.error(exc.message, param_node if known else key_node) from None
            result[name] = params
        return result


def load_skill(path) -> Skill:
    """Shorthand for :meth:`Skill.load`."""
    return Skill.load(path)


__all__ = ["GRIPPER_SCALES", "Skill", "SkillYamlLoader", "check_hyperparameter", "load_skill", "yaml_value"]
