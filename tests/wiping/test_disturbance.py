"""Disturbances: the --disturb parser, detection of leaving the track, and recovery in a short episode."""

import numpy as np
import pytest

from skilldsl.errors import UserError
from skilldsl.wiping.disturbance import Disturbance, parse_disturbance
from skilldsl.wiping.track import ContactWatch, Track


def test_parse_scalar_force_with_default_direction():
    d = parse_disturbance("at=4.0,duration=1.5,force=30")
    assert (d.at, d.duration) == (4.0, 1.5)
    assert np.allclose(d.force, (0.0, 30.0, 0.0), atol=1e-12)


def test_parse_vector_and_direction():
    assert np.allclose(parse_disturbance("at=1,duration=2,force=1,2,3").force, (1, 2, 3))
    assert np.allclose(parse_disturbance("at=1, duration=2, force=10, direction=180").force, (-10, 0, 0), atol=1e-9)


@pytest.mark.parametrize("text", ["at=1,duration=2", "at=1,duration=-1,force=3", "at=x,duration=1,force=3",
                                  "at=1,duration=1,force=3,speed=2", "1,2,3", "at=1,at=2,duration=1,force=1",
                                  "at=1,duration=1,force=1,2"])
def test_parse_rejects_bad_input(text):
    with pytest.raises(UserError):
        parse_disturbance(text)


def test_disturbance_window():
    d = Disturbance(2.0, 0.5, (1.0, 0.0, 0.0))
    assert not d.active(1.99) and d.active(2.0) and d.active(2.49) and not d.active(2.5)


def test_track_distance_is_the_distance_to_the_polyline():
    track = Track(np.array([0.0, 1.0]), np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    assert track.deviation(np.array([0.5, 0.03, 0.2])) == pytest.approx(0.03)
    assert track.deviation(np.array([1.5, 0.0, 0.0])) == pytest.approx(0.5)


def test_contact_is_lost_only_after_the_timeout():
    watch = ContactWatch(10.0, timeout=0.2)
    assert not watch.update(9.0, 0.0) and watch.made
    assert not watch.update(1.0, 0.1)
    assert not watch.update(1.0, 0.25)
    assert watch.update(1.0, 0.31)


def test_a_push_during_wiping_is_detected_and_recovered():
    pytest.importorskip("pybullet")
    from skilldsl.wiping.episode import EpisodeSpec, run_episode

    spec = EpisodeSpec("short", rows=1, parts=4, seed=3, max_time=60.0,
                       disturbances=(Disturbance(5.5, 1.5, (0.0, 40.0, 0.0)),))
    result = run_episode(spec)
    assert result.status == "SUCCESS", result.reason
    assert result.off_track >= 1          # the push took the tool off its track ...
    assert result.recoveries >= 1         # ... skill 1 brought it back ...
    assert result.skill_runs["wipe"] >= 2  # ... and wiping continued
    assert result.disturbances == [[5.5, 7.0]]
    assert result.parts_in_zone == 4
