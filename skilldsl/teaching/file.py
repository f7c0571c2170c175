"""Teaching files: a skill's demonstration as keyframes, without Python (docs/teaching.md).

:func:`load_teaching` reads a YAML file against ``skilldsl/schema/teaching.schema.json`` and checks every
expression with the task language's own parser and type checker (:mod:`skilldsl.lang.expressions`), so that
every problem is reported at its line and column before anything is demonstrated. The result is a
:class:`Teaching`: plain data whose expressions are ASTs, evaluated per demonstration by
:mod:`skilldsl.teaching.demonstrator` with :func:`skilldsl.lang.evaluate.evaluate`.

Names an expression may use: the declared ``markers`` (``pose(name)``: the tag, where it truly is), the
objects of the scene (``pose(container)``: the object's bottom-centre frame, where it truly is), ``home``
(the arm's home pose), ``start`` (the TCP when the recording starts), the ``vary`` numbers and the ``params``
declared above the expression; ``tcp()`` is the TCP when the expression is evaluated.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from skilldsl.errors import UserError
from skilldsl.files.datafile import Locator, load_checked
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.evaluate import EvaluationError, evaluate
from skilldsl.lang.expressions import Scope, TypeChecker, parse_expression
from skilldsl.lang.units import a, dimension

DEFAULT_ATTEMPTS = 5
#: names every teaching expression knows besides the file's own
RESERVED = {"home": "pose", "start": "pose"}
GRIPPER_OPENING = {"open": 1.0, "close": 0.0}


@dataclass(frozen=True)
class Distribution:
    """A number drawn for every attempt: ``uniform`` in [a, b], ``normal`` (mean a, deviation b), or ``around``
    a within +-b."""

    kind: str
    a: float
    b: float

    def draw(self, rng) -> float:
        if self.kind == "uniform":
            return float(rng.uniform(self.a, self.b))
        if self.kind == "normal":
            return float(rng.normal(self.a, self.b))
        return float(self.a + rng.uniform(-self.b, self.b))


@dataclass(frozen=True)
class Between:
    """A keyframe between poses ``first`` and ``second``: ``at`` of the way, turned ``turn`` of the rotation,
    pushed sideways (horizontally, across first -> second) by ``bow`` and up by ``lift`` [m]."""

    first: ast.Expr
    second: ast.Expr
    at: ast.Expr | None = None
    turn: ast.Expr | None = None
    bow: ast.Expr | None = None
    lift: ast.Expr | None = None


@dataclass(frozen=True)
class Stage:
    """A stage of the recorded motion, through ``keyframes`` (expressions or :class:`Between`), ending at rest;
    ``share`` of the moving time (None: an equal share of what the stages with a share leave)."""

    keyframes: tuple
    share: ast.Expr | None


@dataclass(frozen=True)
class PauseStage:
    """Recorded: holding still for ``seconds`` between stages, switching the gripper (``gripper``: open, close,
    hold) meanwhile."""

    seconds: ast.Expr
    gripper: str = "hold"


@dataclass(frozen=True)
class Move:
    """Unrecorded: move through ``poses`` (the last is the target) in ``duration``; ``spread`` moves the target
    by up to +-``spread_m`` along the base axes and turns it by up to +-``spread_yaw`` [rad] about the
    vertical, drawn at random."""

    poses: tuple[ast.Expr, ...]
    duration: ast.Expr
    spread_m: tuple[float, float, float] | None = None
    spread_yaw: float | None = None


@dataclass(frozen=True)
class GripperStep:
    opening: float


@dataclass(frozen=True)
class Wait:
    seconds: ast.Expr


@dataclass(frozen=True)
class Check:
    """A ground-truth check: ``kind`` lifted, upright, reached, placed, poured or stacked; ``subject`` the object
    (or, for reached, None), ``pose`` the pose expression (reached, placed), ``other`` the receiving object
    (poured, stacked), ``within`` the tolerance in SI units."""

    kind: str
    subject: str | None = None
    pose: ast.Expr | None = None
    other: str | None = None
    within: float | None = None
    span: ast.Span | None = None


@dataclass(frozen=True)
class Teaching:
    """A checked teaching file (see the module docstring and docs/teaching.md)."""

    path: str
    skill: str
    description: str
    scene: str
    count: int | None
    attempts: int
    stream: int
    markers: dict
    objects: tuple[str, ...]
    params: dict
    vary: dict
    wobble_m: float
    wobble_rad: float
    setup: tuple
    duration: ast.Expr
    stages: tuple[Stage | PauseStage, ...]
    dwell: ast.Expr | None
    dwell_gripper: str
    after: tuple
    success: tuple[Check, ...]

    def scene_path(self) -> str:
        """The scene as :func:`skilldsl.scenes.load.load_scene` takes it: names as they are, files resolved
        against the teaching file's folder."""
        return scene_reference(self.scene, self.path)


def scene_reference(scene: str, teaching_path: str) -> str:
    if scene in ("random", "empty") or (scene.startswith("scenario") and scene[8:].isdigit()):
        return scene
    return str(Path(teaching_path).resolve().parent / scene)


def load_teaching(path) -> Teaching:
    """The teaching file ``path``, checked; a located :class:`UserError` (a :class:`TaskError` listing every
    expression error) when it is not valid."""
    data, locator = load_checked(path, "teaching", "teaching")
    return _Reader(str(path), data, locator).read()


class _Reader:
    def __init__(self, path: str, data: dict, locator: Locator):
        self.path, self.data, self.locator = path, data, locator
        self.reporter = Reporter()
        self.types: dict[str, str] = dict(RESERVED)
        self.dims: dict[str, str] = {}
        self.markers: frozenset[str] = frozenset()
        self.objects: tuple[str, ...] = ()

    # -- the whole file --------------------------------------------------------------------------------------
    def read(self) -> Teaching:
        data = self.data
        scene = str(data.get("scene", "random"))
        self.objects = objects = self._scene_objects(scene)
        markers = dict(data.get("markers") or {})
        for name in markers:
            if name in objects or name in RESERVED:
                raise self.locator.error(("markers", name), f"'{name}' is already the name of "
                                         f"{'an object of the scene' if name in objects else 'a built-in pose'}",
                                         key=True)
        self.markers = frozenset(markers) | frozenset(objects)
        vary = {}
        for name in data.get("vary") or {}:
            vary[name], found = self._distribution(name)
            self._declare(("vary", name), name, "number", found)
        params = {}
        for name in data.get("params") or {}:
            expr = self.expression(("params", name), None, f"parameter '{name}'")
            self._declare(("params", name), name, self._type_of(expr), dimension(expr, self.dims) if expr else None)
            params[name] = expr
        wobble = data.get("wobble") or {}
        demo = data["demonstration"]
        dwell = demo.get("dwell") or {}
        teaching = Teaching(
            path=self.path, skill=str(data.get("skill") or Path(self.path).resolve().parent.name),
            description=str(data.get("description", "")), scene=scene,
            count=data.get("count"), attempts=int(data.get("attempts", DEFAULT_ATTEMPTS)),
            stream=int(data.get("stream", 0)), markers=markers, objects=objects, params=params, vary=vary,
            wobble_m=self.quantity(("wobble", "position"), "length") if "position" in wobble else 0.0,
            wobble_rad=self.quantity(("wobble", "angle"), "angle") if "angle" in wobble else 0.0,
            setup=self._steps("setup"),
            duration=self.expression(("demonstration", "duration"), "number", "the duration", "time"),
            stages=tuple(self._stage(i) for i in range(len(demo["path"]))),
            dwell=self.expression(("demonstration", "dwell", "time"), "number", "the dwell", "time") if dwell else None,
            dwell_gripper=dwell.get("gripper", "hold"),
            after=self._steps("after"), success=tuple(self._check(i) for i in range(len(data.get("success") or ()))),
        )
        self.reporter.raise_if_errors()
        self._check_shares(teaching.stages)
        return teaching

    def _check_shares(self, stages) -> None:
        """Constant shares must be positive and leave the stages without one something (the run checks the rest)."""
        given = []
        if isinstance(stages[0], PauseStage):
            raise self.locator.error(("demonstration", "path", 0), "the path starts with a stage, not a pause")
        moving = [(i, s) for i, s in enumerate(stages) if isinstance(s, Stage)]
        for index, stage in moving:
            if stage.share is None:
                continue
            try:
                value = evaluate(stage.share, _Constants())
            except (EvaluationError, KeyError):
                return                                  # a share that depends on a drawn number: checked per run
            if not isinstance(value, float) or value <= 0:
                raise self.locator.error(("demonstration", "path", index, "share"), "a share is a positive number")
            given.append(value)
        unset = len(moving) - len(given)
        total = sum(given)
        if total > 1 + 1e-9 or (unset and total >= 1) or (not unset and abs(total - 1) > 1e-6):
            raise self.locator.error(("demonstration", "path"), f"the stages' shares add up to {total:g}; with "
                                     f"{unset} stage{'s' * (unset != 1)} without a share they must add up to "
                                     f"{'less than 1' if unset else '1'}")

    def _scene_objects(self, scene: str) -> tuple[str, ...]:
        from skilldsl.scenes.load import load_scene
        from skilldsl.scenes.study import random_scene

        if scene == "random":
            return tuple(o.name for o in random_scene(0).objects)
        try:
            spec = load_scene(scene_reference(scene, self.path), "pybullet")
        except UserError as error:
            if error.path and error.line:      # an error inside the scene file: where it is
                raise
            raise self.locator.error(("scene",), error.message) from None
        return tuple(o.name for o in spec.objects)

    def _declare(self, where, name: str, type_name: str | None, found_dimension: str | None) -> None:
        if name in self.types or name in self.markers:
            raise self.locator.error(where, f"'{name}' is declared twice (or is a marker, an object or a built-in "
                                            "pose)", key=True)
        self.types[name] = type_name or "any"
        if found_dimension:
            self.dims[name] = found_dimension

    def _type_of(self, expr) -> str | None:
        if expr is None:
            return None
        return TypeChecker(self._scope(), self.reporter).infer(expr)

    def _scope(self) -> Scope:
        return Scope(params=dict(self.types), markers=self.markers, dimensions=dict(self.dims))

    # -- values ---------------------------------------------------------------------------------------------
    def expression(self, where, expected: str | None, what: str, dimension_name: str | None = None):
        """The checked expression at ``where`` (None after reporting it)."""
        value = self._value(where)
        line, column = self.locator.text_start(where)
        span = ast.Span(self.path, line or 1, column or 1)
        expr = parse_expression(str(value), self.reporter, span)
        if expr is None:
            return None
        found = TypeChecker(self._scope(), self.reporter).check(expr, expected, what)
        if found == "number" and dimension_name:
            got = dimension(expr, self.dims)
            if got is not None and got != dimension_name:
                self.reporter.error(f"{what} must be {a(dimension_name)}, not {a(got)}", expr.span)
        return expr

    def quantity(self, where, dimension_name: str | None) -> float:
        """The constant number at ``where`` in SI units (a unit of another dimension than ``dimension_name``, if
        given, is an error)."""
        return self.constant(where, dimension_name)[0]

    def constant(self, where, dimension_name: str | None = None) -> tuple[float, str | None]:
        """The constant number at ``where`` in SI units and its dimension (None: a bare number)."""
        what = f"a {dimension_name.replace('length', 'distance')}" if dimension_name else "a number"
        expr = self.expression(where, "number", what, dimension_name)
        if expr is None:
            return 0.0, None
        try:
            value = evaluate(expr, _Constants())
        except (EvaluationError, KeyError):
            value = None
        if not isinstance(value, float):
            unit = f" (a {dimension_name})" if dimension_name else ""
            raise self.locator.error(where, f"expected a number with its unit{unit}, not {self._value(where)!r}")
        return value, dimension(expr, {})

    def _value(self, where):
        node = self.data
        for step in where:
            node = node[step]
        return node

    def _distribution(self, name: str) -> tuple[Distribution, str | None]:
        where = ("vary", name)
        spec = self._value(where)
        kind = next(k for k in ("uniform", "normal", "around") if k in spec)
        places = [(*where, key) for key in ("around", "spread")] if kind == "around" else \
            [(*where, kind, i) for i in range(2)]
        (a_value, a_dim), (b_value, b_dim) = (self.constant(place) for place in places)
        if a_dim and b_dim and a_dim != b_dim:
            raise self.locator.error(places[1], f"{a(b_dim)} where the other end is {a(a_dim)}")
        if kind == "uniform" and a_value > b_value:
            raise self.locator.error((*where, kind), f"the low end {a_value:g} is above the high end {b_value:g}")
        if kind != "uniform" and b_value < 0:
            raise self.locator.error(places[1], "a spread or standard deviation cannot be negative")
        return Distribution(kind, a_value, b_value), a_dim or b_dim

    # -- motion ---------------------------------------------------------------------------------------------
    def _stage(self, index: int) -> Stage | PauseStage:
        where = ("demonstration", "path", index)
        stage = self._value(where)
        if "pause" in stage:
            return PauseStage(self.expression((*where, "pause"), "number", "a pause", "time"),
                              stage.get("gripper", "hold"))
        keyframes = tuple(self._keyframe((*where, "through", k)) for k in range(len(stage["through"])))
        share = self.expression((*where, "share"), "number", "a share") if "share" in stage else None
        return Stage(keyframes, share)

    def _keyframe(self, where):
        value = self._value(where)
        if not isinstance(value, dict):
            return self.expression(where, "pose", "a keyframe")
        first, second = (self.expression((*where, "between", i), "pose", "a keyframe") for i in range(2))
        extra = {key: self.expression((*where, key), "number", key) for key in ("at", "turn", "bow", "lift")
                 if key in value}
        return Between(first, second, **extra)

    def _steps(self, section: str) -> tuple:
        return tuple(self._step((section, i)) for i in range(len(self.data.get(section) or ())))

    def _step(self, where):
        step = self._value(where)
        if "gripper" in step:
            return GripperStep(GRIPPER_OPENING[step["gripper"]])
        if "wait" in step:
            return Wait(self.expression((*where, "wait"), "number", "a wait", "time"))
        targets = step["move"] if isinstance(step["move"], list) else [step["move"]]
        poses = tuple(self.expression((*where, "move", i) if isinstance(step["move"], list) else (*where, "move"),
                                      "pose", "a move's pose") for i in range(len(targets)))
        spread = step.get("spread") or {}
        spread_m = tuple(self.quantity((*where, "spread", "position", i), "length") for i in range(3)) \
            if "position" in spread else None
        yaw = self.quantity((*where, "spread", "yaw"), "angle") if "yaw" in spread else None
        return Move(poses, self.expression((*where, "duration"), "number", "a move's duration", "time"), spread_m, yaw)

    def _check(self, index: int) -> Check:
        where = ("success", index)
        spec = self._value(where)
        line, column = self.locator.at(where)
        span = ast.Span(self.path, line or 1, column or 1)
        kind = next(iter(spec))
        other = {"poured": "into", "stacked": "onto"}.get(kind)
        if kind in ("lifted", "upright", "placed", "poured", "stacked"):
            for key in (kind, other) if other else (kind,):
                if key in spec and spec[key] not in self.objects:
                    raise self.locator.error((*where, key), f"the scene has no object '{spec[key]}' (it has: "
                                             f"{', '.join(self.objects) or 'none'})")
        if other and other not in spec:
            raise self.locator.error(where, f"{kind} needs '{other}': the object it goes "
                                            f"{'into' if kind == 'poured' else 'on'}")
        within = None
        if "within" in spec:
            within = self.quantity((*where, "within"), "angle" if kind == "upright" else "length")
        pose = None
        if kind in ("reached", "placed"):
            key = "reached" if kind == "reached" else "at"
            if key not in spec:
                raise self.locator.error(where, "placed needs 'at': the TCP pose it is placed from")
            pose = self.expression((*where, key), "pose", f"the pose {kind} checks")
        subject = spec.get(kind) if kind != "reached" else None
        return Check(kind, subject, pose, spec.get(other) if other else None, within, span)



class _Constants:
    """An environment without names: a constant expression evaluates, anything else fails."""

    def param(self, name: str):
        raise KeyError(name)
