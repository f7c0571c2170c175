"""The wiping scorer (``scorer: parts_in_zone`` in a scene): parts swept into the zone, from GROUND TRUTH.

:class:`PartsInZone` counts the parts of a scatter group whose centres lie in the target zone (the half-plane
beyond the end line: ``(p - end) . direction >= margin``) once the tree has ended, read through
:mod:`skilldsl.sim.scoring` (scoring only; the wiping leaves use perception). Beside the count it reports
what the wiping leaves logged (contact-force errors while wiping, times off the track), the recoveries (skill
1 started right after the tool left its track, and the arm got back onto it), the pushes that happened and
which skill was running when each began, and it records the pad's path (every control step) for the figure.
A run succeeds when the tree succeeded and every part is in the zone.
"""

from __future__ import annotations

import numpy as np

from skilldsl.launch.scoring import Score
from skilldsl.scenes.disturbances import Push
from skilldsl.wiping.state import SERVICE, WipeState
from skilldsl.wiping.tool import tcp_to_pad


class PathRecorder:
    """Robot time [s] and pad position (3,) [m] at every control step."""

    def __init__(self, time_origin: float = 0.0) -> None:
        self.samples: list[tuple[float, float, float, float]] = []
        self.time_origin = time_origin

    def __call__(self, robot) -> None:
        self.samples.append((robot.time - self.time_origin, *tcp_to_pad(robot.tcp_pose()).position))

    def array(self) -> np.ndarray:
        return np.array(self.samples) if self.samples else np.zeros((0, 4))


class PartsInZone:
    """Scores a wiping run (see the module docstring): ``parts`` names the scatter group, ``end`` a point of
    the end line and ``direction`` the wiping direction (x, y), ``margin`` [m] how far beyond it the zone starts."""

    def __init__(self, robot, run, parts: str, end, direction, margin: float = 0.0) -> None:
        if parts not in robot.scene.groups:
            raise ValueError(f"scorer parts_in_zone: the scene scatters no parts called {parts!r}")
        self.robot, self.run = robot, run
        self.bodies = robot.scene.groups[parts]
        self.end, self.direction, self.margin = np.asarray(end, dtype=float), np.asarray(direction), margin
        self.path = PathRecorder(robot.time)       # run-relative times, like the run's outcomes
        robot.add_step_callback(self.path)
        self.segments: list = []

    def positions(self) -> np.ndarray:
        """True part positions (N, 3) [m]."""
        from skilldsl.sim import scoring

        return scoring.body_positions(self.robot, self.bodies)

    def count(self) -> int:
        if not self.bodies:
            return 0
        along = (self.positions()[:, :2] - self.end) @ self.direction
        return int(np.count_nonzero(along >= self.margin))

    def score(self, result) -> Score:
        parts, in_zone = len(self.bodies), self.count()
        state = self.run.context.services.get(SERVICE) or WipeState()
        setpoint = float(self.run.task.params.get("force", 10.0))
        errors = np.array([s.force - s.setpoint for s in state.forces])
        self.segments = [(o.node.rsplit("/", 1)[-1], o.start, o.end, o.status) for o in result.outcomes
                         if o.kind in ("skill", "action")]
        runs: dict[str, int] = {}
        for node, *_ in self.segments:
            runs[node] = runs.get(node, 0) + 1
        t0 = self.path.time_origin
        recoveries = sum(1 for node, start, end, status in self.segments if node == "wipe_reach"
                         and status == "SUCCESS" and any(-0.05 <= start - (t - t0) < 0.5 for t, _ in
                                                         state.off_track_events))
        pushes = sorted(entry for applied in self.run.disturbances if isinstance(applied.disturbance, Push)
                        for entry in applied.log)
        details = {
            "parts": parts, "parts_in_zone": in_zone, "setpoint": setpoint,
            "force_rms_error": float(np.sqrt(np.mean(errors**2))) if errors.size else float("nan"),
            "force_max_error": float(np.max(np.abs(errors))) if errors.size else float("nan"),
            "force_samples": int(errors.size), "recoveries": recoveries, "off_track": len(state.off_track_events),
            "disturbances": [list(entry) for entry in pushes],
            "pushed_during": [_running_at(self.segments, start) for start, _ in pushes], "skill_runs": runs}
        success = result.status == "SUCCESS" and in_zone == parts
        return Score(success, f"{in_zone} of {parts} parts in the zone", details)


def _running_at(segments, time: float) -> str:
    """The skill or action (last path component) that was running at ``time`` [s], or "" between them."""
    for node, start, end, _ in segments:
        if start <= time < end and node != "wipe_plan":
            return node
    return ""
