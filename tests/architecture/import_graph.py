"""The package's import graph, read from the source with :mod:`ast` (nothing is imported).

Every ``import`` statement counts, at module level or inside a function: a function-level import closes a
cycle as surely as a module-level one, only later. Importing ``a.b.c`` also runs ``a/__init__`` and
``a/b/__init__``, so an edge goes to each package on the way, except the importer's own packages (a module
is always imported through them).
"""
from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "skilldsl"


@dataclass(frozen=True)
class Import:
    importer: str       # dotted module name
    target: str         # dotted module name imported
    names: tuple        # names taken with ``from target import ...`` (empty for ``import target``)
    line: int


def module_files(root: Path = PACKAGE) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    modules = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def imports(modules: dict[str, Path]) -> list[Import]:
    """Every import statement of the package's modules that names one of its modules."""
    found = []
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                found += [Import(name, alias.name, (), node.lineno) for alias in node.names
                          if _known(alias.name, modules)]
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(node, name, is_package)
                for alias in node.names:
                    submodule = f"{base}.{alias.name}"
                    if submodule in modules:
                        found.append(Import(name, submodule, (), node.lineno))
                    elif base in modules:
                        found.append(Import(name, base, (alias.name,), node.lineno))
    return found


def _absolute(node: ast.ImportFrom, importer: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    parts = importer.split(".")
    keep = len(parts) - node.level + (1 if is_package else 0)
    return ".".join(parts[:keep] + ([node.module] if node.module else []))


def _known(name: str, modules) -> bool:
    return name in modules or name.split(".")[0] == "skilldsl" and _nearest(name, modules) is not None


def _nearest(name: str, modules):
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> modules its import statements run (the target and its packages)."""
    edges = {name: set() for name in modules}
    for item in imports(modules):
        target = _nearest(item.target, modules)
        own = _ancestors(item.importer) | {item.importer}
        for module in _ancestors(target) | {target}:
            if module not in own and module in modules:
                edges[item.importer].add(module)
    return edges


def _ancestors(name: str) -> set[str]:
    parts = name.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts))}


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(node):
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for succ in sorted(edges[node]):
            if succ not in index:
                visit(succ)
                low[node] = min(low[node], low[succ])
            elif succ in on_stack:
                low[node] = min(low[node], index[succ])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(edges):
        if node not in index:
            visit(node)
    return found


def private_imports(modules: dict[str, Path]) -> list[Import]:
    """Imports of another module's underscore names (``from a import _helper``)."""
    return [item for item in imports(modules)
            if any(name.startswith("_") and not name.startswith("__") for name in item.names)
            and item.target != item.importer]


def importers_of(library: str, modules: dict[str, Path]) -> list[str]:
    """Modules with an ``import`` of a third-party library (at any level of the module)."""
    users = []
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            named = ([alias.name for alias in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            if any(item == library or item.startswith(library + ".") for item in named):
                users.append(name)
                break
    return users


#: the module through which ground truth (true poses, contacts, particles) is read, for scoring only
TRUTH = "skilldsl.sim.scoring"
#: the control side: what decides what the robot does, from its own sensors (perception, the F/T sensor)
CONTROL = ("skilldsl.nodes", "skilldsl.compiler", "skilldsl.runtime", "skilldsl.lang", "skilldsl.skills",
           "skilldsl.encoders", "skilldsl.perception", "skilldsl.robot", "skilldsl.learning", "skilldsl.demos",
           "skilldsl.wiping.actions", "skilldsl.wiping.force", "skilldsl.wiping.perception", "skilldsl.wiping.plan",
           "skilldsl.wiping.state", "skilldsl.wiping.track", "skilldsl.wiping.wipe_row", "skilldsl.assembly.motions",
           "skilldsl.cameras", "skilldsl.calibration.collect", "skilldsl.calibration.hand_eye",
           "skilldsl.calibration.intrinsics", "skilldsl.xarm.driver", "skilldsl.xarm.limits", "skilldsl.xarm.clock")
#: attributes of the simulated robot that lead into the simulator's state: (attribute, the one before it)
_SIM_STATE = {("client", "world"), ("objects", "scene"), ("particles", "scene"), ("held_body", "grasp"),
              ("constraint", "grasp")}


def reachable(edges: dict[str, set[str]], start: str) -> set[str]:
    """Every module that importing ``start`` can run, directly or through others."""
    seen, stack = set(), [start]
    while stack:
        for succ in edges[stack.pop()] - seen:
            seen.add(succ)
            stack.append(succ)
    return seen


def is_control(module: str) -> bool:
    return any(module == c or module.startswith(c + ".") for c in CONTROL)


def truth_importers(modules: dict[str, Path]) -> list[str]:
    """Control modules from which the ground-truth module can be imported, at any depth."""
    edges = graph(modules)
    return [m for m in modules if is_control(m) and TRUTH in reachable(edges, m)]


def truth_readers(modules: dict[str, Path]) -> list[str]:
    """Modules outside the simulator package that read the simulator's state themselves (pybullet, true tag
    poses, or the simulated robot's world, scene and grasp internals) instead of through :data:`TRUTH`."""
    direct = set(importers_of("pybullet", modules))
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Attribute)
                    and (node.attr, node.value.attr) in _SIM_STATE) or (
                    isinstance(node, ast.Name | ast.alias | ast.Attribute)
                    and "marker_pose_ground_truth" in (getattr(node, "id", None), getattr(node, "name", None),
                                                       getattr(node, "attr", None))):
                direct.add(name)
                break
    return sorted(m for m in direct if not m.startswith("skilldsl.sim"))


if __name__ == "__main__":
    modules = module_files()
    print("modules:", len(modules))
    found = cycles(graph(modules))
    print("module cycles:", len(found))
    for component in found:
        print("  ", " <-> ".join(component))
    private = private_imports(modules)
    print("private imports:", len(private))
    for item in private:
        print(f"   {item.importer}:{item.line} takes {item.target}.{','.join(item.names)}")
    outside = [m for m in importers_of("pybullet", modules) if not m.startswith("skilldsl.sim")]
    print("pybullet outside skilldsl.sim:", len(outside), outside)
    print("ground-truth readers outside skilldsl.sim:", len(truth_readers(modules)), truth_readers(modules))
    print(f"control modules that can import {TRUTH}:", len(truth_importers(modules)), truth_importers(modules))
