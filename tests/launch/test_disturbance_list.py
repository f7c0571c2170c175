"""One declared list of disturbances: the same parser reads the command line's text, scene files' mappings and
campaign specs, checks every field against one table, and names the field in every error."""

from __future__ import annotations

import math

import pytest

from skilldsl.errors import UserError
from skilldsl.scenes.disturbances import (
    KINDS,
    DisturbanceError,
    Move,
    Occlusion,
    Push,
    Slip,
    disturbances_from_cli,
    parse_disturbance,
)


def test_a_push_by_size_and_direction_or_by_vector():
    push = parse_disturbance("at=4.0,duration=1.5,force=30")
    assert (push.at, push.duration, push.end) == (4.0, 1.5, 5.5)
    assert push.force == pytest.approx((0.0, 30.0, 0.0), abs=1e-12)        # default: along +y
    assert parse_disturbance("push:at=1, duration=2, force=10, direction=180").force == pytest.approx((-10, 0, 0))
    assert parse_disturbance("at=1,duration=2,force=1,2,3").force == (1.0, 2.0, 3.0)


def test_text_and_mapping_forms_give_the_same_records():
    pairs = [("move:at=2,object=container,offset=0.1,-0.05", {"kind": "move", "at": 2, "object": "container",
                                                              "offset": [0.1, -0.05]}),
             ("occlusion:at=0,duration=2", {"kind": "occlusion", "at": 0, "duration": 2}),
             ("slip:at=9,angle=25", {"kind": "slip", "at": 9, "angle": 25}),
             ("at=3,duration=1,force=0,40,0", {"at": 3, "duration": 1, "force": [0, 40, 0]})]
    for text, mapping in pairs:
        assert parse_disturbance(text) == parse_disturbance(mapping)
    assert [type(parse_disturbance(text)) for text, _ in pairs] == [Move, Occlusion, Slip, Push]


@pytest.mark.parametrize("record", [Push(1.0, 2.0, (0.0, 3.0, 0.0)), Move(2.0, "cup", (0.1, 0.0)),
                                    Occlusion(0.5, 1.0), Slip(3.0, 20.0)])
def test_every_record_round_trips_through_its_mapping(record):
    assert parse_disturbance(record.to_dict()) == record
    assert record.to_dict()["kind"] == record.kind and record.describe()


@pytest.mark.parametrize("text, field, reason", [
    ("at=1,duration=2", "force", "missing"),
    ("at=1,duration=-1,force=3", "duration", "a positive number"),
    ("at=x,duration=1,force=3", "at", "expected a number"),
    ("at=1,duration=1,force=3,speed=2", "speed", "not a field of a push"),
    ("at=1,at=2,duration=1,force=1", "at", "given twice"),
    ("at=1,duration=1,force=1,2", "force", "one number (with a direction) or three"),
    ("quake:at=1", "kind", "unknown disturbance 'quake'"),
    ("move:at=1,object=cup,offset=1,2,3", "offset", "two numbers"),
    ("slip:at=1", "angle", "missing"),
    ("1,2,3", None, "expected [KIND:]key=value"),
])
def test_every_problem_names_its_field(text, field, reason):
    with pytest.raises(DisturbanceError) as caught:
        parse_disturbance(text)
    assert caught.value.field == field and reason in caught.value.message


def test_the_command_line_error_quotes_the_text():
    with pytest.raises(UserError, match=r"--disturb 'at=-1,duration=1,force=3': at: expected a number >= 0, got -1"):
        disturbances_from_cli(["at=-1,duration=1,force=3"])


def test_a_scene_file_s_disturbance_is_checked_at_its_line(tmp_path):
    from skilldsl.scenes.file import load_scene_file

    scene = tmp_path / "scene.yaml"
    scene.write_text("disturbances:\n  - {kind: occlusion, at: 0, duration: 2}\n  - {kind: slip, at: -2, angle: 5}\n")
    with pytest.raises(UserError) as caught:
        load_scene_file(scene)
    assert str(caught.value).startswith(f"{scene}:3:22: error: disturbances[1].at: expected a number >= 0")
    scene.write_text("disturbances:\n  - {kind: occlusion, at: 0, duration: 2}\n")
    assert load_scene_file(scene).disturbances == (Occlusion(0.0, 2.0),)


def test_the_table_declares_every_kind_with_at():
    assert set(KINDS) == {"push", "move", "occlusion", "slip"}
    assert all(kind.fields[0].name == "at" and kind.record.kind == name for name, kind in KINDS.items())
    assert math.isclose(parse_disturbance({"at": 1, "duration": 1, "force": 2, "direction": 0}).force[0], 2.0)
