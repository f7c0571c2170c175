"""Do the shipped teaching files make the committed demonstrations? Regenerate each shipped skill's set from its
teaching file, train the skill's encoder on the regenerated and on the committed set, and reproduce every
committed demonstration (its start, goal and duration) with both models.

    python benchmarks/teaching_reproduction.py [OUT_DIR]      # about 2 minutes of CPU

Prints per skill: the durations of both sets (a demonstration the teacher had to make again in a new scene here
but not where the committed one was made, or the other way round, shows as a different duration) and the RMS
distance [mm] between the two models' rollouts.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from skilldsl.skills.folder import Skill

ROOT = Path(__file__).resolve().parents[1]
#: the encoder each shipped task runs the skill with
ENCODERS = {"pick": "dmp", "place": "gmr", "place_release": "gmr", "pour": "gmr"}


def main(out: Path) -> None:
    for skill, encoder in ENCODERS.items():
        folder = out / skill
        if not (folder / "demos").is_dir():
            folder.mkdir(parents=True, exist_ok=True)
            shutil.copy(ROOT / "skills" / skill / "skill.yaml", folder / "skill.yaml")
            subprocess.run([sys.executable, "-m", "skilldsl.cli", "demos", "generate", skill, "--out",
                            str(folder / "demos"), "--quiet"], check=True, cwd=tempfile.gettempdir(),
                           stdout=subprocess.DEVNULL)
        with threadpool_limits(1):
            committed, regenerated = Skill.load(ROOT / "skills" / skill), Skill.load(folder)
            models = committed.encoder(encoder), regenerated.encoder(encoder)
            distances = []
            for demo in committed.demos():
                a, b = (m.generate(demo.start, demo.goal, duration=demo.duration, dt=0.02) for m in models)
                distances.append(np.sqrt(np.mean(np.sum((a.position - b.position) ** 2, axis=1))))
        same = [round(c.duration, 2) == round(r.duration, 2) or abs(c.duration - r.duration) < 0.05
                for c, r in zip(committed.demos(), regenerated.demos(), strict=True)]
        print(f"{skill:14s} {encoder}: {sum(same)}/{len(same)} demonstrations of the same duration (committed "
              f"{[round(d.duration, 2) for d in committed.demos()]}, regenerated "
              f"{[round(d.duration, 2) for d in regenerated.demos()]}); rollouts of the two models "
              f"{np.mean(distances) * 1000:.2f} mm RMS apart (largest {np.max(distances) * 1000:.2f})")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="teaching_")))
