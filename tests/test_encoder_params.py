"""The numpy-free table of what each encoder and the BLS accept: equal to their constructors, used by check,
compile and the skill action alike (the temporal_scale case of issue 11). That check needs no numpy is
tested in tests/cli/test_startup.py."""

from __future__ import annotations

import inspect

import pytest
from analytic_demos import make_demos, write_skill

import skilldsl
from skilldsl.encoders import encoder_class
from skilldsl.encoders.params import check_hyperparameter, encoder_spec
from skilldsl.errors import UserError
from skilldsl.hyperparameters import Param, check, is_kind
from skilldsl.lang.loader import check_file
from skilldsl.learning import BroadLearningSystem
from skilldsl.learning._bls_layers import ACTIVATIONS
from skilldsl.learning.params import ACTIVATION_NAMES, BLS_PARAMS
from skilldsl.robot.kinematic import KinematicRobot


def constructor(cls) -> list[tuple[str, object, str]]:
    """(name, default, annotation) of each constructor parameter."""
    return [(p.name, p.default, p.annotation) for p in inspect.signature(cls.__init__).parameters.values()
            if p.name != "self"]


def annotated(kinds: tuple[str, ...]) -> set[str]:
    return {"tuple" if kind == "list" else kind for kind in kinds}


@pytest.mark.parametrize("name", ["dmp", "rdmp", "gmr", "tpgmm", "gcbc"])
def test_the_table_is_each_encoders_constructor(name):
    spec, cls = encoder_spec(name), encoder_class(name)
    assert cls.spec is spec
    params = constructor(cls)
    assert [(p.name, p.default) for p in spec.hyperparameters] == [(n, d) for n, d, _ in params]
    for param, (_, default, annotation) in zip(spec.hyperparameters, params, strict=True):
        assert is_kind(param.default, param.kinds[0]) or param.default is None
        check(name, param, default)  # every default is valid
        if annotation is not inspect.Parameter.empty:
            assert {part.strip() for part in annotation.split("|")} <= annotated(param.kinds) | {"list"}, param


def test_the_bls_table_is_its_constructor():
    assert [(p.name, p.default) for p in BLS_PARAMS] == [(n, d) for n, d, _ in constructor(BroadLearningSystem)]
    assert ACTIVATION_NAMES == tuple(ACTIVATIONS)


def test_per_call_parameters_are_what_generate_takes():
    builtin = ["dmp", "rdmp", "gmr", "tpgmm", "gcbc"]
    assert {name: set(encoder_class(name).generate_params) for name in builtin} == {
        "dmp": set(), "rdmp": {"shape_scale"}, "gmr": {"temporal_scale"}, "tpgmm": {"temporal_scale"}, "gcbc": set()}
    for name in builtin:
        assert {"duration", "dt", "temporal_scale"} <= set(encoder_spec(name).skill_call_params())


def test_values_are_checked_by_type_and_range():
    check_hyperparameter("gmr", "n_components", "auto")
    check_hyperparameter("dmp", "beta_z", None)
    check_hyperparameter("gcbc", "hidden", [8, 8])
    for encoder, key, value, message in [
        ("dmp", "n_basis", 0, "encoder 'dmp': n_basis must be an integer between 1 and 10000, got 0"),
        ("dmp", "basis_overlap", 1.0, "basis_overlap must be a number in (0, 1), got 1.0"),
        ("gmr", "init", "random", "init must be one of 'phase', 'kmeans', got 'random'"),
        ("gmr", "reg_covar", float("nan"), "reg_covar must be a number >= 0"),
        ("gcbc", "hidden", [8, 0], "hidden must be a list of numbers between 1 and 4096, got [8, 0]"),
        ("tpgmm", "exact_endpoints", 1, "hyperparameter 'exact_endpoints' of encoder 'tpgmm' must be true or false"),
        ("gcbc", "layers", 3, "encoder 'gcbc' has no hyperparameter 'layers'"),
        ("dmp", "alpha_z", 0, "encoder 'dmp': alpha_z must be a positive number, got 0"),
    ]:
        with pytest.raises(UserError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")
                           .replace("]", r"\]")):
            check_hyperparameter(encoder, key, value)
    with pytest.raises(UserError, match="BLS 'p': ridge must be a positive number"):
        check("p", BLS_PARAMS[3], 0.0, what="BLS")
    assert Param("x", ("int",), low=1, high=5).describe() == "an integer between 1 and 5"


TASK = """\
task reach
marker cup = 3
skill pick {{ path: "skills/pick", encoder: {encoder} }}
tree {{
  sequence memory {{
    look(cup)
    skill pick(goal = pose(cup).rotate(x, 180 deg), duration = 2 s{scale})
  }}
}}
"""
SCENE = """\
home: {position: [0.3, -0.1, 0.2], rpy_deg: [180, 0, 0]}
markers:
  3: {position: [0.45, 0.10, 0.05], rpy_deg: [0, 0, 0], graspable: true}
"""


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    root = tmp_path_factory.mktemp("calls")
    write_skill(root / "skills" / "pick", make_demos(3), "name: pick\nencoders:\n  dmp: {n_basis: 10}\n"
                                                           "  gmr: {n_components: 2}\n")
    (root / "scene.yaml").write_text(SCENE)
    return root


def skill_time(workspace, encoder: str, scale: str) -> tuple[list, float | None]:
    """check's diagnostics for the task, and the skill's robot time when run (None when check refused)."""
    task = workspace / f"{encoder}{len(scale)}.task"
    task.write_text(TASK.format(encoder=encoder, scale=scale))
    diagnostics = [d.message for d in check_file(task)]
    if diagnostics:
        return diagnostics, None
    result = skilldsl.run_task(task, robot=KinematicRobot(workspace / "scene.yaml"))
    assert result.succeeded, result.outcomes
    (skill,) = result.skills()
    return diagnostics, skill.end - skill.start


@pytest.mark.parametrize("encoder", ["dmp", "gmr"])
def test_temporal_scale_means_the_same_to_check_compile_and_the_skill(workspace, encoder):
    """A dmp skill takes temporal_scale as a gmr skill does: check accepts it, the compiled skill stretches
    the motion by it; a value out of range is refused by check for both, at the value."""
    checked, plain = skill_time(workspace, encoder, "")
    checked_scaled, slow = skill_time(workspace, encoder, ", temporal_scale = 1.5")
    assert checked == checked_scaled == []
    assert slow == pytest.approx(1.5 * plain, abs=0.05)
    refused, _ = skill_time(workspace, encoder, ", temporal_scale = 3")
    assert refused == ["skill parameter temporal_scale must be a number between 0.5 and 2, got 3"]
