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
hyperparameters, the gripper scale and, for an encoder that declares one, its ``fit_revision``) no longer
matches the one recorded when it was trained.
"""

from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from skilldsl.demos import Trajectory, load_demos
from skilldsl.demos.io import read_demo_bytes
from skilldsl.encoders import Encoder, encoder_class, load_encoder, make_encoder
from skilldsl.encoders.params import check_hyperparameter
from skilldsl.errors import ModelError, SkillError
from skilldsl.files.inputs import MAX_YAML_BYTES, exists, read_text_file
from skilldsl.files.outputs import check_output, write_atomic
from skilldsl.geometry import Pose
from skilldsl.skills.settings import SKILL_FILE, SkillSettings

log = logging.getLogger(__name__)
MODELS_FOLDER = "models"
#: hyperparameters that change how training looks, not what it learns (left out of fingerprints)
NON_LEARNING_PARAMS = frozenset({"verbose"})


@dataclass
class Skill(SkillSettings):
    """A skill folder: where it is, its settings and (after loading) its cached encoders."""

    #: encoder name -> (fingerprint, fitted encoder)
    _cache: dict[str, tuple[str, Encoder]] = field(default_factory=dict, init=False, repr=False, compare=False)

    # --- loading ------------------------------------------------------------------------------------------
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
        revision = getattr(encoder_class(name), "fit_revision", None)
        if revision is not None:  # an encoder whose fitting changed: models of the older fitting are stale
            header["fit_revision"] = revision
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

        A model whose record says it is up to date but that cannot be read (truncated, not a zip file, a
        member missing, an array of objects) is *damaged*: it is retrained with a warning naming the file and
        the reason, or (not ``train_if_missing``) refused with a :class:`ModelError` saying so.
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
        if self.recorded(name).get("fingerprint") == fingerprint and exists(path):
            try:
                encoder = load_encoder(path, expected=name)
            except ModelError as error:
                if not train_if_missing:
                    raise ModelError(f"model is damaged ({error.reason}); retrain it: `skilldsl train "
                                     f"{self.folder} --encoder {name}`", str(path), error.reason) from None
                log.warning(f"{path} is damaged ({error.reason}); retraining")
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
            record = json.loads(read_text_file(sidecar, MAX_YAML_BYTES))
        except (OSError, ValueError):
            return {}
        return record if isinstance(record, dict) else {}

    def generate(self, start: Pose, goal: Pose, encoder: str | None = None, duration: float | None = None,
                 dt: float | None = None, **skill_params) -> Trajectory:
        """A motion from ``start`` to ``goal`` with the skill's (or the given) encoder and default timing."""
        return self.encoder(encoder).generate(start, goal, duration=self.duration if duration is None else duration,
                                              dt=self.dt if dt is None else dt, **skill_params)


def load_skill(path) -> Skill:
    """Shorthand for :meth:`Skill.load`."""
    return Skill.load(path)


__all__ = ["Skill", "load_skill"]
