"""Reading and checking one scene file (YAML or JSON) against the scene schema, with located errors."""

from __future__ import annotations

from pathlib import Path

from skilldsl.errors import UserError
from skilldsl.files.datafile import Locator, load_checked
from skilldsl.scenes.components import OptionError, bind_options, scorer_declaration
from skilldsl.scenes.disturbances import DisturbanceError, parse_disturbance
from skilldsl.scenes.fixtures import ComponentSpec
from skilldsl.scenes.spec import FILE_KINDS, KINEMATIC_KEYS, SceneSpec


def load_scene_file(path, robot: str | None = None, checked: bool = True) -> SceneSpec:
    """The scene in the YAML (or JSON) file ``path``; a located :class:`UserError` if it is not valid (for
    ``robot`` ``"pybullet"``: also if it uses what only the kinematic robot can do).

    ``file`` entries of urdf/mesh objects are resolved against the scene file's folder (then pybullet_data).
    ``checked=False`` trusts the file's shape (the shipped scenes, which the tests check).
    """
    data, locator = load_checked(path, "scene", "scene", checked)
    _check_names_and_tags(data, locator)
    if checked:
        _check_shapes(data, locator)
        _check_disturbances(data, locator)
        _check_scorer(data, locator)
    if robot == "pybullet":
        _check_for_the_cell(data, locator)
    folder = Path(path).resolve().parent
    for index, item in enumerate(data.get("objects") or ()):
        if item["kind"] in FILE_KINDS:
            item["file"] = str(_resolve_file(item["file"], folder, locator, ("objects", index, "file")))
            if item.get("marker_id") is not None and "tag" not in item:
                raise locator.error(("objects", index, "marker_id"),
                                    f"a {item['kind']} object needs 'tag' (where its tag lies) to carry one")
    data.setdefault("name", Path(path).stem)
    try:
        return SceneSpec.from_dict(data)
    except (TypeError, ValueError) as error:     # the schema admits nothing from_dict refuses; kept as a net
        raise UserError(f"invalid scene: {error}", str(path)) from None


def scene_yaml(spec: SceneSpec, header: str = "") -> str:
    """``spec`` as the text of a scene file (YAML; ``header``: comment lines to put first)."""
    import yaml

    def plain(value):
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        return value

    body = yaml.safe_dump(plain(spec.to_dict()), sort_keys=False, default_flow_style=None, width=110)
    return header + body


def _check_for_the_cell(data: dict, locator: Locator) -> None:
    for key in KINEMATIC_KEYS:
        if key in data:
            raise locator.error((key,), "applies only to --robot kinematic (the simulated cell's arm, workspace "
                                        "and F/T sensor are its own)", key=True)
    for key, marker in (data.get("markers") or {}).items():
        if marker.get("graspable"):
            raise locator.error(("markers", key, "graspable"), "the simulated cell grasps objects, not bare tags: "
                                                                "put the tag on an object (objects: ... marker_id)")


def _check_shapes(data: dict, locator: Locator) -> None:
    """What the schema cannot say: a ring's hole inside its outer edge, a peg's chamfer within its radius."""
    for index, item in enumerate(data.get("objects") or ()):
        if item["kind"] == "ring" and item["outer_radius"] <= item["radius"]:
            raise locator.error(("objects", index, "outer_radius"), f"must exceed the hole's radius {item['radius']}")
    tool = data.get("tool")
    if tool and tool["kind"] == "peg" and tool.get("chamfer", 0.0) >= min(tool["radius"], tool["length"]):
        raise locator.error(("tool", "chamfer"), "must be smaller than the peg's radius and length")


def _check_disturbances(data: dict, locator: Locator) -> None:
    for index, entry in enumerate(data.get("disturbances") or ()):
        try:
            parse_disturbance(entry)
        except DisturbanceError as error:
            written = error.field is not None and error.field in entry
            where = ("disturbances", index) + ((error.field,) if written else ())
            raise locator.error(where, error.reason if written else error.message) from None


def _check_scorer(data: dict, locator: Locator) -> None:
    """The scorer the scene names is one a plugin registers, with the options it declares."""
    if data.get("scorer") is None:
        return
    entry = data["scorer"]
    component = ComponentSpec.from_data(entry)
    try:
        bind_options(scorer_declaration(component.kind), component.options)
    except OptionError as error:
        if error.field in component.options:
            raise locator.error(("scorer", error.field), error.reason, key=error.unknown) from None
        raise locator.error(("scorer",), error.message) from None
    except UserError as error:
        raise locator.error(("scorer",) if isinstance(entry, str) else ("scorer", "kind"), error.message) from None


def _check_names_and_tags(data: dict, locator: Locator) -> None:
    names: dict[str, tuple] = {}
    tags: dict[int, tuple] = {}
    for group in ("objects", "spots"):
        for index, item in enumerate(data.get(group) or ()):
            where = (group, index)
            if item["name"] in names:
                raise locator.error((*where, "name"), f"name {item['name']!r} is already used at "
                                                      f"{_at(locator, names[item['name']])}")
            names[item["name"]] = (*where, "name")
            if item.get("marker_id") is not None:
                _claim_tag(tags, int(item["marker_id"]), (*where, "marker_id"), locator)
    for key in data.get("markers") or {}:
        _claim_tag(tags, int(key), ("markers", key), locator, on_key=True)


def _claim_tag(tags: dict, marker_id: int, where: tuple, locator: Locator, on_key: bool = False) -> None:
    if marker_id in tags:
        raise locator.error(where, f"tag {marker_id} is already used at {_at(locator, tags[marker_id])}",
                            key=on_key)
    tags[marker_id] = where


def _at(locator: Locator, where: tuple) -> str:
    line, column = locator.at(where)
    return f"line {line}, column {column}"


def _resolve_file(name: str, folder: Path, locator: Locator, where: tuple) -> Path:
    import pybullet_data

    for base in (folder, Path(pybullet_data.getDataPath())):
        candidate = (base / name).resolve()
        if candidate.is_file():
            return candidate
    raise locator.error(where, f"file {name!r} not found beside the scene file or in pybullet_data")
