"""Loading task files: dispatch on the extension, merge includes, validate, raise every diagnostic at once.

    task = load_task("tasks/pour_drink.task")          # .task, .yaml or .yml
    task = apply_overrides(task, ["container=drink"])  # command-line --param values
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

from skilldsl.errors import UserError
from skilldsl.files.inputs import exists, problem, read_regular_file
from skilldsl.files.limits import MAX_TASK_BYTES
from skilldsl.lang import ast
from skilldsl.lang.build import build_task
from skilldsl.lang.errors import Reporter, TaskError
from skilldsl.lang.grammar_front import parse_task_text
from skilldsl.lang.validate import validate
from skilldsl.lang.yaml_front import parse_yaml_text

SUFFIXES = {".task": "task", ".yaml": "yaml", ".yml": "yaml"}
#: Largest task file read [bytes] (:data:`skilldsl.files.limits.MAX_TASK_BYTES`)
MAX_BYTES = MAX_TASK_BYTES
#: Deepest chain of includes.
MAX_INCLUDE_DEPTH = 16


def syntax_of(path: str | Path) -> str | None:
    """``task`` or ``yaml`` from the file name, None when the extension is not a task file's."""
    return SUFFIXES.get(Path(path).suffix.lower())


def _read(path: Path, reporter: Reporter, span: ast.Span | None = None) -> str | None:
    try:
        data = read_regular_file(path, MAX_BYTES)
    except FileNotFoundError:
        reporter.error(f"file not found: {path}", span)
        return None
    except OSError as error:
        reporter.error(problem(error, "task file" if span is None else f"included file {path}"),
                       span or ast.Span(str(path), 1, 1))
        return None
    if b"\0" in data:
        reporter.error("not a text file (contains NUL bytes)", ast.Span(str(path), 1, 1))
        return None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        reporter.error("not UTF-8 text", ast.Span(str(path), line, 1))
        return None
    reporter.sources[str(path)] = text
    return text


def parse_text(text: str, path: str, reporter: Reporter, syntax: str | None = None) -> ast.Task | None:
    """The Task of source ``text`` (no includes, no validation); None when it could not be parsed."""
    syntax = syntax or syntax_of(path) or "task"
    reporter.sources.setdefault(path, text)
    raw = parse_yaml_text(text, path, reporter) if syntax == "yaml" else parse_task_text(text, path, reporter)
    if raw is None:
        return None
    task = build_task(raw, reporter, path)
    deep = _too_deep(task) if task is not None else None
    if deep is not None:
        reporter.error(f"nested deeper than {MAX_AST_DEPTH} levels", deep.span or ast.Span(path, 1, 1),
                       "split the expression or the tree into parameters or subtrees")
        return None
    return task


#: Deepest AST accepted (expressions and tree together); deeper ones are refused before validation.
MAX_AST_DEPTH = 200


def _too_deep(task: ast.Task) -> ast.Node | None:
    """The first node deeper than MAX_AST_DEPTH, found iteratively, or None."""
    stack = [(task, 0)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_AST_DEPTH:
            return node
        stack.extend((child, depth + 1) for child in node.children_nodes())
    return None


def parse_file(path: str | Path, reporter: Reporter | None = None) -> ast.Task:
    """One file's Task as written (includes not merged, not validated); raises TaskError on parse errors."""
    reporter = reporter or Reporter()
    task = _parse_path(Path(path), reporter)
    reporter.raise_if_errors()
    return task


def _parse_path(path: Path, reporter: Reporter, span: ast.Span | None = None) -> ast.Task | None:
    syntax = syntax_of(path)
    if syntax is None:
        reporter.error(f"unknown task file type '{path.suffix}' (expected .task, .yaml or .yml)",
                       span or ast.Span(str(path), 1, 1))
        return None
    text = _read(path, reporter, span)
    return None if text is None else parse_text(text, str(path), reporter, syntax)


def _parse_source(text: str, path: Path, reporter: Reporter) -> ast.Task | None:
    """Like :func:`_parse_path` for source text in hand (the same size limit as for a file)."""
    if len(text) > MAX_BYTES:
        reporter.error(f"file larger than {MAX_BYTES} bytes", ast.Span(str(path), 1, 1))
        return None
    return parse_text(text, str(path), reporter, syntax_of(path) or "task")


@dataclass(frozen=True)
class ImportPolicy:
    """Which of a task's ``import MODULE`` lines a load runs, and what it says about the others.

    ``import MODULE`` runs the module's code. A trusted file's imports all run (an installed plugin, else a
    module on the Python path or beside the file). An untrusted file's run only when the module is an
    installed plugin (:func:`skilldsl.plugins.is_plugin`) or part of skilldsl: code its user installed; any
    other is not imported, and reported (``severity``) with ``why`` and ``hint``. Its actions and conditions
    are then unknown, and not checked.
    """

    trusted: bool = True
    severity: str = "error"
    why: str = "--no-import"
    hint: str = "without it the conditions and actions it registers cannot be checked"


#: ``check``, ``run`` and ``eval`` with ``--no-import``: a module not imported is an error
NO_IMPORT = ImportPolicy(trusted=False)


def load_task(path: str | Path, text: str | None = None, trusted: bool | ImportPolicy = True,
              reporter: Reporter | None = None) -> ast.Task:
    """Parse, merge includes, validate; the Task, or TaskError carrying every diagnostic of the files.

    ``text`` is the source of ``path`` when it is not read from disk (an editor's unsaved buffer).
    ``trusted``: which ``import MODULE`` lines run (:class:`ImportPolicy`; False is :data:`NO_IMPORT`, ``check
    --no-import``: only installed plugins and skilldsl's own modules are imported, any other import is an
    error). ``reporter`` collects the diagnostics, warnings included (those of a task that loads are
    otherwise not seen).
    """
    policy = trusted if isinstance(trusted, ImportPolicy) else ImportPolicy() if trusted else NO_IMPORT
    reporter = reporter if reporter is not None else Reporter()
    path = Path(path)
    task = _parse_path(path, reporter) if text is None else _parse_source(text, path, reporter)
    if task is not None:
        task = _merge_includes(task, path, reporter, [path.resolve()])
        imported = import_modules(task, reporter, policy)
        validate(task, reporter, path.parent, registry_complete=imported)
    reporter.raise_if_errors()
    if task is None:
        raise TaskError(reporter.diagnostics, reporter.sources)
    return task


_DECLARATIONS = ("params", "markers", "blackboard", "skills", "subtrees", "policies", "imports")


def _merge_includes(task: ast.Task, path: Path, reporter: Reporter, stack: list[Path]) -> ast.Task:
    """``task`` with the declarations of its includes (recursively) prepended, their paths made relative
    to ``path``'s folder (each level rebases onto its includer, so a path is always relative to the file
    that declares it); reports missing files and include cycles at the include."""
    merged = {name: [] for name in _DECLARATIONS}
    for include in task.includes:
        target = (path.parent / include.path)
        resolved = target.resolve()
        if resolved in stack:
            chain = " -> ".join(p.name for p in [*stack[stack.index(resolved):], resolved])
            reporter.error(f"include cycle: {chain}", include.span)
            continue
        if len(stack) >= MAX_INCLUDE_DEPTH:
            reporter.error(f"includes nested deeper than {MAX_INCLUDE_DEPTH}", include.span)
            continue
        outside = _outside_project(include.path, resolved, stack[0].parent)
        if outside:
            reporter.error(outside, include.span)
            continue
        if not exists(target):
            reporter.error(f"included file not found: {include.path}", include.span)
            continue
        included = _parse_path(target, reporter, include.span)
        if included is None:
            continue
        included = _merge_includes(included, target, reporter, [*stack, resolved])
        included = _rebase(included, target.parent, path.parent)
        for name in _DECLARATIONS:
            merged[name].extend(getattr(included, name))
    if not task.includes:
        return task
    return dataclasses.replace(task, **{n: (*merged[n], *getattr(task, n)) for n in _DECLARATIONS})


def _outside_project(written: str, resolved: Path, project: Path) -> str | None:
    """Why an include may not be read, or None. Includes stay inside the main task file's folder (links
    followed): a task from elsewhere must not make skilldsl read, and quote in diagnostics, system files."""
    if os.path.isabs(written):
        return f"include by absolute path: {written} (write a path relative to the including file)"
    if not resolved.is_relative_to(project):
        return f"included file {written} is outside the task's folder {project} (it resolves to {resolved})"
    return None


def import_modules(task: ast.Task, reporter: Reporter, policy: ImportPolicy = ImportPolicy()) -> bool:
    """Activate the task's ``import`` plugins (:func:`skilldsl.plugins.import_plugin`: an installed plugin, else
    a module on ``sys.path`` or beside the file that declares the import); failures are diagnostics. Unless
    the ``policy`` trusts the file, only installed plugins and skilldsl's own modules are imported; any other
    import is reported (:class:`ImportPolicy`). Whether every import ran and succeeded."""
    from skilldsl.lang.registry import adopt
    from skilldsl.plugins import PluginError, import_plugin, is_plugin

    failures, skipped = len(reporter.diagnostics), False
    for item in task.imports:
        if not policy.trusted and not (is_plugin(item.module) or item.module.split(".")[0] == "skilldsl"):
            report = reporter.error if policy.severity == "error" else reporter.warning
            report(f"module '{item.module}' not imported ({policy.why}): it is not an installed plugin, and "
                   "importing it would run its code", item.span, policy.hint)
            skipped = True
            continue
        declared_in = item.span.path if item.span is not None and item.span.path else task.path
        folder = Path(declared_in).parent if policy.trusted and declared_in else None
        try:
            import_plugin(item.module, folder)
            adopt(item.module)
        except PluginError as error:
            reporter.error(error.message, item.span)
        except ModuleNotFoundError as error:
            if error.name and item.module.startswith(error.name):
                reporter.error(f"module '{item.module}' not found", item.span,
                               "neither an installed plugin nor a module on the Python path or beside the task file")
            else:
                reporter.error(f"importing module '{item.module}' failed: {error}", item.span)
        except Exception as error:  # noqa: BLE001 - user code: report, never a traceback
            reporter.error(f"importing module '{item.module}' failed: {type(error).__name__}: {error}", item.span)
    if len(reporter.diagnostics) == failures:
        _report_shared_names(task, reporter)
    return len(reporter.diagnostics) == failures and not skipped


def _report_shared_names(task: ast.Task, reporter: Reporter) -> None:
    """An error at the later import when two imported plugins register the same action or condition name: a
    call of that name would be ambiguous (BT.CPP refuses a second registration of a node ID the same way)."""
    from skilldsl.lang.registry import names_of_plugin

    owner: dict[tuple[str, str], ast.Import] = {}
    for item in task.imports:
        for kind, name in sorted(names_of_plugin(item.module)):
            first = owner.setdefault((kind, name), item)
            if first is not item and first.module != item.module:
                where = f" (line {first.span.line})" if first.span is not None else ""
                reporter.error(f"{kind} '{name}' is registered by plugin '{first.module}'{where} and by "
                               f"'{item.module}': a call of it would be ambiguous", item.span,
                               "rename it in one of the plugins, or import only one of them")


def _rebase(task: ast.Task, folder: Path, base: Path) -> ast.Task:
    """Skill folders and data files of an included task, relative to ``base`` instead of ``folder``."""
    def rel(p: str) -> str:
        return os.path.relpath(folder / p, base) if not os.path.isabs(p) else p

    skills = tuple(dataclasses.replace(s, path=rel(s.path)) for s in task.skills)
    policies = tuple(dataclasses.replace(p, data=rel(p.data)) if p.data else p for p in task.policies)
    return dataclasses.replace(task, skills=skills, policies=policies)


def source_files(task: ast.Task) -> list[str]:
    """The files a loaded ``task`` was read from: its own and those of its includes."""
    files = [task.path] if task.path else []
    for name in _DECLARATIONS:
        for declaration in getattr(task, name):
            path = declaration.span.path if declaration.span is not None else None
            if path and path not in files:
                files.append(path)
    return files


def check_file(path: str | Path) -> list:
    """Every diagnostic of ``path`` (empty when the task is valid); never raises for bad input."""
    try:
        load_task(path)
    except TaskError as error:
        return error.diagnostics
    return []


def parse_param_override(text: str, task: ast.Task) -> tuple[str, ast.Expr]:
    """``name=value`` from the command line -> (name, typed expression) for parameter ``name``.

    Numbers accept units (``0.5``, ``10 s``); bools ``true/false/yes/no/1/0``; strings are taken as
    written; markers are a declared marker's name or ArUco id; vectors ``x,y,z`` or ``(x, y, z)``; poses
    any pose expression (``pose(box).offset(0, 0, 0.1)``) or ``x,y,z`` for a position.
    Raises UserError with a precise message.
    """
    from skilldsl.lang.overrides import convert_override

    if "=" not in text:
        raise UserError(f"--param expects name=value, not {text!r}")
    name, value = (part.strip() for part in text.split("=", 1))
    param = task.param(name)
    if param is None:
        from skilldsl.lang.errors import did_you_mean

        hint = did_you_mean(name, [p.name for p in task.params])
        known = ", ".join(p.name for p in task.params) or "none"
        raise UserError(f"--param: task '{task.name}' has no parameter '{name}'"
                        + (f"; {hint}" if hint else f" (parameters: {known})"))
    return name, convert_override(param, value, task)


def apply_overrides(task: ast.Task, overrides) -> ast.Task:
    """``task`` with parameter defaults replaced by ``overrides`` (``["name=value", ...]`` or a dict).

    The task is validated again with the new values (TaskError otherwise): ``--param settle=2 m`` is
    refused where ``settle`` is used as a duration."""
    if isinstance(overrides, dict):
        overrides = [f"{k}={v}" for k, v in overrides.items()]
    values = dict(parse_param_override(item, task) for item in overrides)
    if not values:
        return task
    params = tuple(dataclasses.replace(p, default=values[p.name]) if p.name in values else p for p in task.params)
    task = dataclasses.replace(task, params=params)
    reporter = Reporter()
    validate(task, reporter)
    reporter.raise_if_errors()
    return task
