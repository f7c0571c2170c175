"""The ``reproduction`` campaign (the study's Tables II-IV): its numbers, its report, and that it runs only
when named."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from test_episode import PROBE, REACH

from skilldsl.cli import main
from skilldsl.evaluation import campaigns, load_builtin_campaigns
from skilldsl.evaluation.campaign import Target, campaigns_for
from skilldsl.evaluation.skill_reproduction import reproduce
from skilldsl.skills.folder import Skill


@pytest.fixture
def probe(tmp_path):
    reach = tmp_path / "reach"
    shutil.copytree(REACH, reach, ignore=shutil.ignore_patterns("models"))
    path = tmp_path / "probe.task"
    path.write_text(PROBE.format(reach=reach))
    return path


def _rmse_by_time(demo, generated) -> float:
    """RMSE of position with the generated samples interpolated at the demonstration's times since its start
    (held at the last sample past the end), computed here without skilldsl.evaluation.metrics."""
    t_demo, t_generated = demo.t - demo.t[0], generated.t - generated.t[0]
    at = np.column_stack([np.interp(t_demo, t_generated, generated.position[:, k]) for k in range(3)])
    return float(np.sqrt(np.mean(np.sum((demo.position - at) ** 2, axis=1))))


def test_the_tables_match_the_reproductions_computed_directly(probe, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["eval", str(probe), "--campaign", "reproduction", "--encoders", "dmp,gmr", "--out", str(out),
                 "--json", "--no-progress"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    cells = json.loads(captured.out)["reproduction"]["skills"]["reach"]["encoders"]
    assert list(cells) == ["dmp", "gmr"]
    direct = reproduce(Skill.load(tmp_path / "reach"), ["dmp", "gmr"])   # the models the campaign trained
    for reproduction in direct.encoders:
        mean = reproduction.mean()
        for key in ("rmse_pos", "rmse_ori", "d_h", "jerk"):
            assert cells[reproduction.encoder][key] == pytest.approx(mean[key], rel=1e-9)
        by_time = np.mean([_rmse_by_time(d, g) for d, g in zip(direct.demos, reproduction.trajectories, strict=True)])
        assert cells[reproduction.encoder]["rmse_pos_time"] == pytest.approx(by_time, rel=1e-6)
    report = (out / "reproduction.md").read_text()
    assert "--campaign reproduction --encoders dmp,gmr" in report and "Scenes:" not in report
    assert "| RMSE_pos [m], by time |" in report


def test_the_study_numbers_stand_beside_ours_for_the_study_skills():
    load_builtin_campaigns()
    campaign = campaigns()["reproduction"]
    means = {"rmse_pos": 0.01, "rmse_pos_time": 0.02, "rmse_ori": 1.0, "rmse_ori_time": 2.0, "d_h": 0.03,
             "jerk": 4.0}
    text = campaign.render({"skills": {"pick": {"encoders": {"dmp": means}, "errors": {}, "demos": 9,
                                                "demo_jerk": [1.0, 2.0]}}})
    assert "### PICK (cf. Table II)" in text
    assert "| RMSE_pos [m], by phase | 0.0100 | 0.5374 | 0.0546 | 0.0865 |" in text
    assert "| J [m^2/s^5] | 4.0000 | 4443.2 | 115.7 | 1.9200 |" in text


def test_all_campaigns_leave_it_out_but_it_fits_when_named(probe):
    load_builtin_campaigns()
    target = Target(str(probe))
    assert "reproduction" not in [c.name for c in campaigns_for(target)]
    assert campaigns()["reproduction"].applies(target)
