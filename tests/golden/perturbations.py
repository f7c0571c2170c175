"""Stand-ins for another machine: what the golden episodes are re-run under to measure their tolerances.

The same commit gives other last bits on another CPU: numpy, OpenBLAS, OpenCV and glibc's libm each pick
SIMD kernels by what the CPU offers, and the physics amplifies the difference over an episode. Each
:class:`Perturbation` below changes one of those choices on this machine (through the libraries' own
switches), or the initial state by 1e-9 rad, in a child process that also trains its own models (models are
trained on the machine that runs them). :data:`OTHER_CPU` combines the library switches into one emulated
CPU of another kind (an AVX machine without FMA, AVX2 or AVX-512); ``.ci/run`` runs the golden set under it.

    python tests/golden/perturbations.py --env other-cpu          # print the emulation's environment
    python tests/golden/perturbations.py --check other-cpu        # the golden tests in a fresh copy, under it

The switches are harmless where they do not apply (OpenBLAS reads no core type on aarch64, glibc ignores an
unknown hwcap): then the variant measures nothing new, and the tolerances rest on the others.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: numpy's dispatched AVX-512 kernels (float64 exp, log, tan ... from SVML among them)
NUMPY_AVX512 = "AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX512_SPR"
#: OpenCV's dispatched kernels above SSE4.2
OPENCV_AVX = "AVX,FP16,AVX2,AVX_VNNI,AVX512-SKX,AVX512-CLX"
#: glibc's ifunc choices of libm (sin, cos, exp, pow ... have FMA and AVX2 variants) and of the string functions
GLIBC_NO_FMA = "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX512DQ,-AVX512BW,-AVX512VL"


@dataclass(frozen=True)
class Perturbation:
    """One stand-in for another machine: environment variables of the child process and a shift [rad] of
    every arm joint's initial angle."""

    name: str
    why: str
    env: dict[str, str] = field(default_factory=dict)
    joint_shift: float = 0.0


OTHER_CPU = Perturbation("other-cpu", "an AVX CPU without FMA, AVX2 or AVX-512: every library switch at once",
                         {"OPENBLAS_CORETYPE": "Sandybridge", "NPY_DISABLE_CPU_FEATURES": NUMPY_AVX512,
                          "OPENCV_CPU_DISABLE": OPENCV_AVX, "GLIBC_TUNABLES": GLIBC_NO_FMA})

PERTURBATIONS = (
    Perturbation("openblas-sandybridge", "OpenBLAS's AVX kernels (no FMA)", {"OPENBLAS_CORETYPE": "Sandybridge"}),
    Perturbation("openblas-skylakex", "OpenBLAS's AVX-512 kernels", {"OPENBLAS_CORETYPE": "SkylakeX"}),
    Perturbation("numpy-no-avx512", "numpy's AVX2 kernels in place of its AVX-512 ones",
                 {"NPY_DISABLE_CPU_FEATURES": NUMPY_AVX512}),
    Perturbation("opencv-sse4", "OpenCV's SSE4.2 kernels", {"OPENCV_CPU_DISABLE": OPENCV_AVX}),
    Perturbation("libm-no-fma", "glibc's libm without FMA and AVX2", {"GLIBC_TUNABLES": GLIBC_NO_FMA}),
    Perturbation("joints+1e-9", "every arm joint's initial angle 1e-9 rad higher", joint_shift=1e-9),
    Perturbation("joints-1e-9", "every arm joint's initial angle 1e-9 rad lower", joint_shift=-1e-9),
    OTHER_CPU,
)
BY_NAME = {p.name: p for p in PERTURBATIONS}


def fresh_copy(destination: Path) -> Path:
    """The checkout's tracked files (no trained models, no venv) copied into ``destination``."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for name in filter(None, files.decode().split("\0")):
        source = ROOT / name
        if source.is_file():
            target = destination / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
    return destination


def child_env(perturbation: Perturbation | None) -> dict[str, str]:
    """This process's environment with ``perturbation``'s variables (one BLAS thread, as episodes run)."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    if perturbation is not None:
        env.update(perturbation.env)
        env["SKILLDSL_GOLDEN_JOINT_SHIFT"] = repr(perturbation.joint_shift)
    return env


def apply_joint_shift() -> None:
    """In a child: shift every arm joint's initial angle by ``SKILLDSL_GOLDEN_JOINT_SHIFT`` [rad] (a test
    double of the arm's reset; nothing in skilldsl reads the variable)."""
    shift = float(os.environ.get("SKILLDSL_GOLDEN_JOINT_SHIFT", "0"))
    if not shift:
        return
    import numpy as np

    from skilldsl.sim.arm import Arm

    reset = Arm.reset

    def shifted(self, q, grip_q=None):
        return reset(self, np.asarray(q, dtype=float) + shift, grip_q)

    Arm.reset = shifted


def run_in_child(perturbation: Perturbation | None, episodes: list[dict], root: Path) -> list[dict]:
    """The facts of ``episodes`` (each ``{"campaign", "spec"}``) run in a child process under
    ``perturbation`` on the project copy ``root`` (which trains its own models there)."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as handle:
        json.dump(episodes, handle)
    try:
        done = subprocess.run([sys.executable, str(Path(__file__).with_name("golden_episodes.py")), "--child",
                               handle.name, "--root", str(root)], env=child_env(perturbation),
                              capture_output=True, text=True)
    finally:
        os.unlink(handle.name)
    if done.returncode != 0:
        raise RuntimeError(f"golden child under {perturbation.name if perturbation else 'no perturbation'} "
                           f"failed:\n{done.stderr[-4000:]}")
    return json.loads(done.stdout)


def check(perturbation: Perturbation, pytest_args: list[str]) -> int:
    """Run the golden tests in a fresh copy of the checkout (models trained anew) under ``perturbation``."""
    with tempfile.TemporaryDirectory(prefix="skilldsl-golden-") as folder:
        copy = fresh_copy(Path(folder))
        env = child_env(perturbation)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(copy / "tests" / "golden"),
                                                          env.get("PYTHONPATH", "")]))
        print(f"golden tests under {perturbation.name} ({perturbation.why}) in {copy}", file=sys.stderr)
        for key, value in perturbation.env.items():
            print(f"  {key}={value}", file=sys.stderr)
        return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "tests/golden",
                               *pytest_args], cwd=copy, env=env).returncode


def demo_spread(skill: str) -> dict[str, float]:
    """Per condition, the largest distance [m] of the virtual teacher's first demonstration of ``skill``
    (seed 0) from the committed ``skills/SKILL/demos/demo_01.csv``."""
    found = {}
    for perturbation in (None, *PERTURBATIONS):
        done = subprocess.run([sys.executable, __file__, "--demo-child", skill], env=child_env(perturbation),
                              capture_output=True, text=True)
        if done.returncode:
            raise RuntimeError(done.stderr[-4000:])
        found[perturbation.name if perturbation else "this machine"] = float(done.stdout.split()[-1])
    return found


def _demo_child(skill: str) -> None:
    import numpy as np
    from threadpoolctl import threadpool_limits

    from skilldsl.demos import load_demo
    from skilldsl.teaching.scenarios import demonstrate

    apply_joint_shift()
    with threadpool_limits(1):
        made = demonstrate(skill, seed=0, index=0).trajectory
    committed = load_demo(ROOT / "skills" / skill / "demos" / "demo_01.csv")
    print(np.abs(made.position - committed.position).max() if made.position.shape == committed.position.shape
          else float("inf"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", choices=sorted(BY_NAME), help="print a perturbation's environment variables")
    parser.add_argument("--check", choices=sorted(BY_NAME), help="run the golden tests in a fresh copy under it")
    parser.add_argument("--demo", metavar="SKILL", help="how far the teacher's first demonstration of SKILL is "
                                                        "from the committed one under each perturbation [m]")
    parser.add_argument("--demo-child", help=argparse.SUPPRESS)
    args, rest = parser.parse_known_args(argv)
    if args.demo_child:
        _demo_child(args.demo_child)
        return 0
    if args.demo:
        for name, distance in demo_spread(args.demo).items():
            print(f"{name:22} {distance:.3g} m")
        return 0
    if args.env:
        for key, value in BY_NAME[args.env].env.items():
            print(f"{key}={value}")
        return 0
    if args.check:
        return check(BY_NAME[args.check], rest)
    parser.print_help()
    return 2


if __name__ == "__main__":
    sys.exit(main())
