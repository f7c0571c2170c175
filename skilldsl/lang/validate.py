"""Semantic validation of a Task before the first tick: names, types, arities, files, cycles, reactivity.

Every problem is reported to a :class:`~skilldsl.lang.errors.Reporter`; nothing stops at the first one.
"""

from __future__ import annotations

from pathlib import Path

from skilldsl.encoders.params import check_hyperparameter, encoder_names, encoder_spec, known_encoder
from skilldsl.errors import UserError
from skilldsl.files.inputs import exists, is_dir, is_file
from skilldsl.hyperparameters import check
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.expansion import check_expanded_size
from skilldsl.lang.expressions import Scope, TypeChecker
from skilldsl.lang.registry import actions, conditions, plugins_of
from skilldsl.lang.units import parameter_dimensions
from skilldsl.lang.validate_blackboard import BlackboardChecker
from skilldsl.lang.validate_tree import TreeValidator, check_call_range, check_call_value
from skilldsl.learning.params import BLS_PARAMS, bls_param_names
from skilldsl.skills.settings import SkillSettings


def validate(task: ast.Task, reporter: Reporter, base_dir: Path | None = None,
             registry_complete: bool = True) -> None:
    """Check ``task`` (includes already merged); ``base_dir`` resolves relative file paths (skills, data).

    A file with neither a task name nor a tree is a library: it only declares things for others to include.
    ``registry_complete=False`` (an ``import`` failed, and was reported) leaves unknown actions and
    conditions unreported: the module would have registered them.
    """
    had_errors = reporter.has_errors
    base_dir = base_dir or (Path(task.path).parent if task.path else Path("."))
    if not task.name and task.tree is not None:
        reporter.error("missing 'task' (the task's name)", task.span)
    _duplicates(task, reporter)
    predicates = {name: spec.params for name, spec in conditions(plugins_of(task)).items()}
    scope = Scope({}, frozenset(m.name for m in task.markers), predicates, registry_complete=registry_complete)
    checker = TypeChecker(scope, reporter)
    params: dict[str, str] = {}
    for param in task.params:
        if param.default is not None and param.type:
            checker.scope = Scope(dict(params), scope.markers, scope.predicates)
            checker.check(param.default, param.type, f"the default of parameter '{param.name}'")
        if param.type:
            params[param.name] = param.type
    scope = Scope(params, scope.markers, scope.predicates, {p.name: p.default for p in task.params},
                  registry_complete, parameter_dimensions(task.params),
                  {e.name: e.type for e in task.blackboard if e.type})
    checker.scope = scope
    _entries(task, checker, reporter)
    encoders = {skill.name: _skill(skill, checker, reporter, base_dir) for skill in task.skills}
    for policy in task.policies:
        _policy(policy, checker, reporter, base_dir)
    tree = TreeValidator(task, scope, reporter, actions(plugins_of(task)))
    tree.encoders = {name: encoder for name, encoder in encoders.items() if encoder}
    for subtree in task.subtrees:
        tree.subtree(subtree)
    if task.tree is None and task.name and not had_errors:  # no name and no tree: a library file
        reporter.error("missing 'tree' (the behaviour tree to run)", task.span)
    if task.tree is not None:
        tree.check(task.tree, scope)
    cycles = tree.subtree_cycles()
    if check_expanded_size(task, reporter) and not cycles:
        BlackboardChecker(task, scope, reporter, tree.actions).check()


def _entries(task: ast.Task, checker: TypeChecker, reporter: Reporter) -> None:
    """The blackboard block: each entry once, its default of its type and known before the run (it is
    written when the run starts)."""
    seen: dict[str, ast.Param] = {}
    for entry in task.blackboard:
        if entry.name in seen:
            reporter.error(f"duplicate blackboard entry '{entry.name}' (first declared at {seen[entry.name].span})",
                           entry.span)
        seen.setdefault(entry.name, entry)
        if entry.default is None or not entry.type:
            continue
        if checker.check(entry.default, entry.type, f"the default of bb.{entry.name}") != entry.type:
            continue
        from skilldsl.lang.constants import NotConstant, constant_value  # numpy: only for a task with defaults

        try:
            constant_value(entry.default, checker.scope.defaults)
        except NotConstant:
            reporter.error(f"the default of bb.{entry.name} must be known before the run", entry.default.span,
                           "write it from the tree instead (set bb.NAME = ...)")
        except UserError as error:
            reporter.error(f"the default of bb.{entry.name}: {error.message}", entry.default.span)


def _duplicates(task: ast.Task, reporter: Reporter) -> None:
    for what, items in (("parameter", task.params), ("marker", task.markers), ("skill", task.skills),
                        ("subtree", task.subtrees), ("policy", task.policies)):
        seen: dict[str, ast.Node] = {}
        for item in items:
            if item.name in seen:
                reporter.error(f"duplicate {what} '{item.name}' (first declared at {seen[item.name].span})",
                               item.span)
            else:
                seen[item.name] = item
    ids: dict[int, ast.Marker] = {}
    for marker in task.markers:
        if marker.marker_id in ids and ids[marker.marker_id].name != marker.name:
            reporter.error(f"markers '{ids[marker.marker_id].name}' and '{marker.name}' have the same id "
                           f"{marker.marker_id}", marker.span)
        ids.setdefault(marker.marker_id, marker)
    markers = {m.name for m in task.markers}
    for param in task.params:
        if param.name in markers:
            reporter.error(f"parameter '{param.name}' has the name of a marker", param.span)
    for name in ("bb", "true", "false", "and", "or", "not", "x", "y", "z", "forever"):
        for item in (*task.params, *task.markers):
            if item.name == name:
                reporter.error(f"'{name}' is reserved and cannot name a parameter or marker", item.span)


def _skill_folder(skill: ast.Skill, reporter: Reporter, base_dir: Path) -> SkillSettings | None:
    """The skill folder's settings (its skill.yaml), or None with a diagnostic."""
    if not skill.path:
        if not reporter.reported_within(skill.span):  # "needs a path" comes from the builder
            reporter.error(f"skill '{skill.name}' needs a path (its skill folder)", skill.span)
        return None
    folder = base_dir / skill.path
    if not is_dir(folder):
        reporter.error(f"skill folder '{skill.path}' of skill '{skill.name}' not found "
                       f"(relative to {base_dir})", skill.span)
        return None
    try:
        return SkillSettings.load(folder)
    except UserError as error:
        if error.path and error.line:
            span = ast.Span(error.path, error.line, error.column or 1)
            reporter.error(f"skill '{skill.name}': {error.message}", span)
        else:   # at the declaration, naming the file when it is one in the folder
            named = f"{error.path}: " if error.path and Path(error.path) != folder else ""
            reporter.error(f"skill '{skill.name}': {named}{error.message}", skill.span)
    return None


def _skill(skill: ast.Skill, checker: TypeChecker, reporter: Reporter, base_dir: Path) -> str | None:
    """Check a skill declaration; the encoder it will use (declared, else the skill folder's default)."""
    settings = _skill_folder(skill, reporter, base_dir)
    encoder = skill.encoder or getattr(settings, "default_encoder", None)
    spec = None
    if encoder is not None and not known_encoder(encoder):
        reporter.unknown("encoder", encoder, skill.encoder_span or skill.span, encoder_names())
    elif encoder is not None:
        spec = encoder_spec(encoder)
    for option in skill.hyperparameters:
        if spec is not None and option.name not in spec.hyperparameter_names():
            reporter.unknown(f"hyperparameter of encoder '{encoder}'", option.name, option.span,
                             spec.hyperparameter_names())
        elif checker.infer(option.value) is not None and spec is not None:
            _hyperparameter_value(encoder, option, checker, reporter)
    accepted = spec.skill_call_params() if spec is not None else None
    for option in skill.params:
        if accepted is not None and option.name not in accepted:
            reporter.unknown(f"parameter of skill '{skill.name}'", option.name, option.span, accepted)
        elif accepted is not None:
            check_call_range(accepted[option.name], option, reporter)
        check_call_value(option, checker, reporter)
    return encoder


def _hyperparameter_value(encoder: str, option: ast.Option, checker: TypeChecker, reporter: Reporter) -> None:
    """Report a hyperparameter value the encoder would refuse when training (type, then range)."""
    from skilldsl.lang.constants import NotConstant, constant_value  # numpy, for vector constants

    try:
        check_hyperparameter(encoder, option.name, constant_value(option.value, checker.scope.defaults))
    except NotConstant:
        return
    except UserError as error:
        reporter.error(error.message, option.value.span)


def _bls_hyperparameter_value(policy: str, option: ast.Option, checker: TypeChecker, reporter: Reporter) -> None:
    """Report a hyperparameter value the policy's BLS would refuse when fitting (type, then range)."""
    from skilldsl.lang.constants import NotConstant, constant_value  # numpy, for vector constants

    try:
        check(policy, BLS_PARAMS[bls_param_names().index(option.name)], constant_value(option.value,
                                                                                      checker.scope.defaults),
              what="BLS policy")
    except NotConstant:
        return
    except UserError as error:
        reporter.error(error.message, option.value.span)


def _policy(policy: ast.Policy, checker: TypeChecker, reporter: Reporter, base_dir: Path) -> None:
    if not policy.inputs:
        reporter.error(f"policy '{policy.name}' has no inputs", policy.span)
    if not policy.outputs:
        reporter.error(f"policy '{policy.name}' has no outputs", policy.span)
    for expr in policy.inputs:
        checker.check(expr, "number|vector", "a policy input")
    if len(set(policy.outputs)) != len(policy.outputs):
        reporter.error(f"policy '{policy.name}' lists an output twice", policy.span)
    names = bls_param_names()
    for option in policy.hyperparameters:
        if option.name not in names:
            reporter.unknown("BLS hyperparameter", option.name, option.span, names)
            checker.infer(option.value)
        elif checker.infer(option.value) is not None:
            _bls_hyperparameter_value(policy.name, option, checker, reporter)
    if policy.data is not None and not is_file(base_dir / policy.data):
        state = "is not a regular file" if exists(base_dir / policy.data) else "not found"
        reporter.error(f"data file '{policy.data}' of policy '{policy.name}' {state} (relative to {base_dir})",
                       policy.span)
