"""The abstract syntax tree of a task file, shared by the YAML and the grammar front ends.

Every node is an immutable dataclass, declared by its annotated fields only (:class:`Node` builds the
methods; see :mod:`skilldsl.lang.ast_node`). Each carries an optional :class:`Span` (keyword-only, excluded
from equality, hashing and repr), so two ASTs parsed from the YAML and the ``.task`` form of the same task
compare equal although their positions differ::

    >>> Number(3) == Number(3, span=Span("a.task", 1, 5))
    True

Sequences are tuples so that nodes stay immutable and hashable. Values are expressions (:class:`Expr`),
evaluated later against perception, the blackboard and the parameters (see :mod:`skilldsl.lang.evaluate`).

Layout:

- expressions: :class:`Number`, :class:`String`, :class:`Bool`, :class:`Name`, :class:`Blackboard`,
  :class:`Vector`, :class:`ListExpr`, :class:`Call`, :class:`Method`, :class:`Attribute`, :class:`Unary`,
  :class:`Binary`;
- tree nodes: composites (:class:`Sequence`, :class:`Fallback`, :class:`Parallel`), decorators
  (:class:`Retry`, :class:`Repeat`, :class:`Timeout`, :class:`Invert`, :class:`ForceSuccess`,
  :class:`ForceFailure`, :class:`Guard`, :class:`Learn`), leaves (:class:`Condition`, :class:`SkillCall`,
  :class:`Gripper`, :class:`MoveHome`, :class:`Wait`, :class:`Look`, :class:`SetBlackboard`,
  :class:`Predict`, :class:`ActionCall`, :class:`SubtreeCall`);
- declarations: :class:`Param`, :class:`Marker`, :class:`Skill`, :class:`Subtree`, :class:`Policy`,
  :class:`Include`, :class:`Import`, and the whole :class:`Task`.
"""

from __future__ import annotations

import math
from dataclasses import field

from skilldsl.lang.ast_node import Node, Span

# --------------------------------------------------------------------------------------- expressions

#: Value types of the expression language.
TYPES = ("number", "vector", "pose", "marker", "string", "bool")
#: Types a declared parameter may have (the same as the value types).
PARAM_TYPES = TYPES

#: Units accepted after a number literal, with their factor to SI (m, rad, s, N).
UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "s": 1.0,
    "ms": 0.001,
    "N": 1.0,
}


class Expr(Node):
    """Base of expressions."""


class Number(Expr):
    """A number literal, optionally with a unit (``-120 deg``); :attr:`si` is its value in SI units."""

    value: int | float
    unit: str | None = None

    @property
    def si(self) -> float:
        return float(self.value) * (UNITS[self.unit] if self.unit else 1.0)


class String(Expr):
    """A string literal."""

    value: str


class Bool(Expr):
    """``true`` or ``false``."""

    value: bool


class Name(Expr):
    """A bare identifier: a parameter, a marker, or an axis name (``x``, ``y``, ``z``) in ``rotate``."""

    name: str


class Blackboard(Expr):
    """A blackboard read, ``bb.name``."""

    name: str


class Vector(Expr):
    """A 3-vector literal ``(x, y, z)``; elements are number expressions."""

    items: tuple[Expr, ...]


class ListExpr(Expr):
    """A list ``[a, b, ...]``: hyperparameter values (``hidden: [64, 64]``) and policy inputs/outputs."""

    items: tuple[Expr, ...]


class Call(Expr):
    """A function call ``f(a, b)``: ``pose(m)``, ``tcp()``, predicates (``marker_visible(m)``) and more."""

    function: str
    args: tuple[Expr, ...] = ()


class Method(Expr):
    """A method call ``receiver.method(args)``: ``.offset``, ``.offset_world``, ``.rotate``, ``.rotate_world``."""

    receiver: Expr
    method: str
    args: tuple[Expr, ...] = ()


class Attribute(Expr):
    """An attribute ``receiver.name``: ``pose.position`` (vector), ``vector.x`` (number), ..."""

    receiver: Expr
    name: str


class Unary(Expr):
    """``-a`` or ``not a``."""

    op: str
    operand: Expr


class Binary(Expr):
    """``a op b`` with op one of ``+ - * / == != < <= > >= and or``."""

    op: str
    left: Expr
    right: Expr


class Conditional(Expr):
    """``then if condition else otherwise``: one of two values, chosen by a boolean when evaluated."""

    condition: Expr
    then: Expr
    otherwise: Expr


#: Binary operators from lowest to highest precedence group.
BINARY_PRECEDENCE: tuple[tuple[str, ...], ...] = (
    ("or",),
    ("and",),
    ("==", "!=", "<", "<=", ">", ">="),
    ("+", "-"),
    ("*", "/"),
)


class Option(Node):
    """A named value ``name: value`` (hyperparameters, per-call skill parameters, call arguments)."""

    name: str
    value: Expr


# ------------------------------------------------------------------------------------------ tree nodes


#: Pre-conditions any node may carry, in the order they are checked when the node starts (BehaviorTree.CPP's
#: ``_failureIf``, ``_successIf``, ``_skipIf``, ``_while``); ``while`` is also checked while it runs.
PRE_CONDITIONS = ("failure_if", "success_if", "skip_if", "while")
#: Post-actions any node may carry (BehaviorTree.CPP's ``_onSuccess``, ``_onFailure``, ``_onHalted``, ``_post``).
POST_ACTIONS = ("on_success", "on_failure", "on_halted", "post")
#: Annotations any node may carry that change nothing it does: ``@break`` / ``@break(after)`` marks a breakpoint
#: that a live run stops at (``skilldsl run --live``, or ``--break-all-marked``; docs/live.md).
ANNOTATIONS = ("break",)
#: where ``@break`` stops: before the node starts, or after it ends
BREAK_WHEN = ("before", "after")
HOOK_KINDS = (*PRE_CONDITIONS, *POST_ACTIONS, *ANNOTATIONS)
#: What each pre-condition and post-action does (editors show it).
HOOK_DOCS = {
    "failure_if": "When the node starts: FAILURE without running it if the condition is true.",
    "success_if": "When the node starts: SUCCESS without running it if the condition is true.",
    "skip_if": "When the node starts: skipped (SKIPPED in the trace) if the condition is true.",
    "while": "Skipped if the condition is false when the node starts; halted and skipped when it turns false "
             "while the node runs.",
    "on_success": "Blackboard assignments made when the node ends with SUCCESS.",
    "on_failure": "Blackboard assignments made when the node ends with FAILURE.",
    "on_halted": "Blackboard assignments made when the node is halted while RUNNING.",
    "post": "Blackboard assignments made when the node ends (SUCCESS or FAILURE), after on_success/on_failure.",
    "break": "A breakpoint: a live run (skilldsl run --live, or --break-all-marked) stops before the node starts "
             "(@break) or after it ends (@break(after)); otherwise ignored.",
}


class Hook(Node):
    """A pre-condition (``kind`` in :data:`PRE_CONDITIONS`, with a boolean ``condition``), a post-action
    (``kind`` in :data:`POST_ACTIONS`, with blackboard ``assignments`` made in order) or an annotation (``kind``
    in :data:`ANNOTATIONS`: ``break`` with ``when`` in :data:`BREAK_WHEN`) of a tree node."""

    kind: str
    condition: Expr | None = None
    assignments: tuple[Option, ...] = ()
    when: str | None = None


class TreeNode(Node):
    """Base of behaviour-tree nodes. ``hooks`` are its pre-conditions and post-actions, in the order of
    :data:`HOOK_KINDS` (keyword-only: every node kind has them)."""

    hooks: tuple[Hook, ...] = field(default=(), kw_only=True)


class Composite(TreeNode):
    """A node with an ordered list of children and an optional display ``name``."""

    children: tuple[TreeNode, ...] = ()
    name: str | None = None


class Sequence(Composite):
    """Ticks children in order until one fails. ``memory=True`` resumes at the running child;
    ``memory=False`` (reactive) re-ticks from the first child every tick."""

    memory: bool = True


class Fallback(Composite):
    """Ticks children in order until one succeeds (selector); ``memory`` as for :class:`Sequence`."""

    memory: bool = True


#: Parallel policies: all children must succeed, one suffices, or explicit thresholds.
PARALLEL_POLICIES = ("all", "one", "threshold")


class Parallel(Composite):
    """Ticks all children every tick. ``policy``: ``all`` (SUCCESS when all succeed, FAILURE on the first
    failure), ``one`` (SUCCESS on the first success, FAILURE when all failed) or ``threshold`` (SUCCESS when
    at least ``success`` children succeeded, FAILURE when at least ``failure`` failed)."""

    policy: str = "all"
    success: Expr | None = None
    failure: Expr | None = None


class Switch(Composite):
    """BehaviorTree.CPP's Switch: at every tick ticks the child of the first of ``cases`` equal to the value
    of ``variable`` (children[i] for cases[i]), else the default child (the one after the cases, if any;
    without one: FAILURE). A child running when the value turns to another case is halted."""

    variable: Expr | None = None
    cases: tuple[Expr, ...] = ()

    @property
    def default(self) -> TreeNode | None:
        return self.children[len(self.cases)] if len(self.children) > len(self.cases) else None


class Decorator(TreeNode):
    """A node with exactly one child. ``child`` is ``None`` only in an invalid (reported) tree."""

    child: TreeNode | None = None


class Retry(Decorator):
    """Re-runs the child after a FAILURE, up to ``times`` attempts in total (``forever``: until it succeeds)."""

    times: Expr | None = None
    forever: bool = False


class Repeat(Decorator):
    """Runs the child ``times`` times in a row while it succeeds (``forever``: until it fails)."""

    times: Expr | None = None
    forever: bool = False


class Delay(Decorator):
    """RUNNING for ``seconds`` of robot-clock time, then ticks the child and answers its status."""

    seconds: Expr | None = None


class Cooldown(Decorator):
    """Ticks the child; once the child has ended (SUCCESS or FAILURE, answered as usual), FAILURE without
    ticking it for ``seconds`` of robot-clock time: a branch that must not fire again at once (a recovery in
    a reactive fallback, a re-grasp). Halting a running child starts no cooldown."""

    seconds: Expr | None = None


class RunOnce(Decorator):
    """Runs the child until it ends once; afterwards answers that result without ticking it again."""


class KeepRunningUntilFailure(Decorator):
    """Re-runs the child while it succeeds (RUNNING); FAILURE when it fails."""


class Timeout(Decorator):
    """FAILURE (and the child halted) when the child runs longer than ``seconds`` of robot-clock time."""

    seconds: Expr | None = None


class Invert(Decorator):
    """SUCCESS <-> FAILURE."""


class ForceSuccess(Decorator):
    """FAILURE becomes SUCCESS."""


class ForceFailure(Decorator):
    """SUCCESS becomes FAILURE."""


class Guard(Decorator):
    """Precondition: ticks ``condition`` first; runs ``child`` only while it succeeds, else FAILURE."""

    condition: TreeNode | None = None


#: Relabelling modes of :class:`Learn`.
RELABEL_MODES = ("none", "success_offset")


class Learn(Decorator):
    """Learn on success (BLS, issue 5). Every :class:`Predict` of ``policy`` inside ``child`` records a
    sample (inputs, outputs and the value of ``point`` at that time). When ``child`` succeeds the samples
    are labelled and the policy is updated incrementally: ``relabel="success_offset"`` labels sample i
    with ``point_at_success - point_i`` (first n_outputs components); ``"none"`` keeps the outputs read
    from the blackboard at success."""

    policy: str = ""
    relabel: str = "none"
    point: Expr | None = None


class Leaf(TreeNode):
    """Base of leaves."""


class Condition(Leaf):
    """SUCCESS when the boolean expression holds, else FAILURE; never RUNNING."""

    expr: Expr


class SkillCall(Leaf):
    """Runs a declared skill towards ``goal`` (a pose); ``start`` defaults to the current TCP pose;
    ``params`` are per-call parameters (``duration``, ``temporal_scale``, ``shape_scale``, ...)."""

    skill: str
    goal: Expr | None = None
    start: Expr | None = None
    params: tuple[Option, ...] = ()


#: Gripper commands.
GRIPPER_COMMANDS = ("open", "close")


class Gripper(Leaf):
    """Opens or closes the gripper (``command`` ``open``/``close``)."""

    command: str


class MoveHome(Leaf):
    """Moves the TCP to the robot's home pose, in ``duration`` seconds if given."""

    duration: Expr | None = None


class Wait(Leaf):
    """RUNNING for ``seconds`` of robot-clock time, then SUCCESS."""

    seconds: Expr


class Look(Leaf):
    """Refreshes perception; SUCCESS when every marker of ``markers`` (all declared when empty) is seen."""

    markers: tuple[Expr, ...] = ()


class LookFrom(Leaf):
    """Moves the TCP to ``pose`` (a straight line, the gripper as it is), then refreshes perception there:
    a second observation pose for tags out of view from the first; SUCCESS once there, FAILURE when the
    motion fails or is refused."""

    pose: Expr | None = None


class SetBlackboard(Leaf):
    """Writes the value of ``value`` to blackboard variable ``key``, then each of ``more`` in order (each
    sees the writes before it, as the statements of a BehaviorTree.CPP script); SUCCESS."""

    key: str
    value: Expr
    more: tuple[Option, ...] = ()


class Predict(Leaf):
    """Evaluates the inputs of BLS ``policy``, predicts and writes each output to the blackboard."""

    policy: str


class ActionCall(Leaf):
    """A user-registered action (see :mod:`skilldsl.lang.registry`) with keyword arguments."""

    action: str
    args: tuple[Option, ...] = ()


class SubtreeCall(Leaf):
    """An instance of a declared subtree with keyword arguments for its parameters."""

    subtree: str
    args: tuple[Option, ...] = ()


# --------------------------------------------------------------------------------------- declarations


#: Directions of a subtree's blackboard ports (BehaviorTree.CPP's InputPort, OutputPort, BidirectionalPort).
PORT_DIRECTIONS = ("in", "out", "inout")
#: How a subtree's blackboard relates to its caller's: its own (``scoped``; implied by ports), or its own with
#: every entry that is not a port remapped to the caller's entry of that name (BehaviorTree.CPP's _autoremap).
SUBTREE_SCOPES = ("scoped", "autoremap")


class Param(Node):
    """A typed parameter (task or subtree) with an optional default expression; the same shape declares a
    blackboard entry (:attr:`Task.blackboard`) and, with a ``port`` direction, a subtree's blackboard port."""

    name: str
    type: str
    default: Expr | None = None
    port: str | None = None


class Marker(Node):
    """A named ArUco marker."""

    name: str
    marker_id: int


class Skill(Node):
    """A skill: its folder (relative to the task file), encoder, hyperparameter overrides, and default
    per-call parameters (``params``: duration, temporal_scale, shape_scale, ...)."""

    name: str
    path: str
    encoder: str | None = None
    hyperparameters: tuple[Option, ...] = ()
    params: tuple[Option, ...] = ()
    #: where the encoder's name is written (diagnostics point at it)
    encoder_span: Span | None = field(default=None, compare=False, repr=False, kw_only=True)


class Subtree(Node):
    """A reusable tree with typed parameters and blackboard ports (params whose ``port`` is set),
    instantiated by :class:`SubtreeCall`. ``scope`` (one of :data:`SUBTREE_SCOPES`, or None: scoped when it
    declares ports, else the caller's blackboard) says where its ``bb.`` names live."""

    name: str
    params: tuple[Param, ...] = ()
    body: TreeNode | None = None
    scope: str | None = None

    @property
    def ports(self) -> tuple[Param, ...]:
        return tuple(p for p in self.params if p.port is not None)

    @property
    def scoped(self) -> bool:
        """Whether an instance has a blackboard of its own (else its names are its caller's)."""
        return self.scope is not None or bool(self.ports)


#: which model a learning policy predicts with (:class:`skilldsl.nodes.bls.PolicyStore`)
PREDICT_WITH = ("learnt", "better")


class Policy(Node):
    """A Broad Learning System policy: ``inputs`` are expressions (numbers or vectors, concatenated),
    ``outputs`` the blackboard variables a :class:`Predict` writes, ``hyperparameters`` those of
    :class:`skilldsl.learning.bls.BroadLearningSystem`, ``data`` an initial data set file (relative),
    ``predict_with`` one of :data:`PREDICT_WITH`: the learnt model, or the better of it and the model of the
    initial data alone."""

    name: str
    inputs: tuple[Expr, ...] = ()
    outputs: tuple[str, ...] = ()
    hyperparameters: tuple[Option, ...] = ()
    data: str | None = None
    predict_with: str = "learnt"


class Include(Node):
    """Declarations of another task file (path relative to this one) made available here."""

    path: str


class Import(Node):
    """A Python module (dotted name) imported before validation, for the conditions and actions it registers
    (see :mod:`skilldsl.lang.registry`), e.g. ``import skilldsl.wiping``."""

    module: str


class Task(Node):
    """A whole task file. ``path`` (not compared) is the file it came from. After
    :func:`skilldsl.lang.loader.load_task` the declarations of included files are merged in."""

    name: str
    params: tuple[Param, ...] = ()
    markers: tuple[Marker, ...] = ()
    skills: tuple[Skill, ...] = ()
    subtrees: tuple[Subtree, ...] = ()
    policies: tuple[Policy, ...] = ()
    includes: tuple[Include, ...] = ()
    tree: TreeNode | None = None
    path: str | None = field(default=None, compare=False, repr=False)
    imports: tuple[Import, ...] = ()
    #: typed blackboard entries (``blackboard { picks: number = 0 }``); declaring any makes every entry
    #: the task's tree uses one that must be declared
    blackboard: tuple[Param, ...] = ()

    def param(self, name: str) -> Param | None:
        return _by_name(self.params, name)

    def marker(self, name: str) -> Marker | None:
        return _by_name(self.markers, name)

    def skill(self, name: str) -> Skill | None:
        return _by_name(self.skills, name)

    def subtree(self, name: str) -> Subtree | None:
        return _by_name(self.subtrees, name)

    def policy(self, name: str) -> Policy | None:
        return _by_name(self.policies, name)

    def entry(self, name: str) -> Param | None:
        return _by_name(self.blackboard, name)

    @property
    def marker_ids(self) -> dict[str, int]:
        """Marker name -> ArUco id."""
        return {m.name: m.marker_id for m in self.markers}


def _by_name(items, name):
    return next((item for item in items if item.name == name), None)

