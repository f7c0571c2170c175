"""Pushes while wiping: detection of leaving the track, and recovery in a short episode (the disturbances'
parser is tests/launch/test_disturbances.py's)."""

import numpy as np
import pytest

from skilldsl.scenes.disturbances import Push
from skilldsl.wiping.track import ContactWatch, Track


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
                       disturbances=(Push(5.5, 1.5, (0.0, 40.0, 0.0)),))
    result = run_episode(spec)
    assert result.status == "SUCCESS", result.reason
    assert result.off_track >= 1          # the push took the tool off its track ...
    assert result.recoveries >= 1         # ... skill 1 brought it back ...
    assert result.skill_runs["wipe"] >= 2  # ... and wiping continued
    assert result.disturbances == [[5.5, 7.0]]
    assert result.parts_in_zone == 4


def test_a_push_as_a_row_begins_is_neither_tared_nor_taken_for_contact():
    """Test-split random 8: its second push starts before row 3's pad touches the table and lasts into the row.
    The row waits while the tool is pushed instead of taring the push away, so the force it then controls is
    the table's. Taring it made the push's release read as a 24.6 N error (measured); now about 8 N."""
    pytest.importorskip("pybullet")
    from skilldsl.evaluation.splits import set_seed
    from skilldsl.wiping.episode import run_episode
    from skilldsl.wiping.experiments import random_episodes

    spec = random_episodes(9, set_seed("test", "wiping", 0))[8]
    result = run_episode(spec)
    assert result.status == "SUCCESS", result.reason
    assert result.pushed_during == ["wipe", "wipe_reach"]
    assert result.force_max_error < 0.5 * spec.force + 10.0
    assert result.skill_runs["wipe_plan"] == 1        # recovered within the row: no second pass over the table
