"""How many of skilldsl's modules a run passes through before its first tick (a measurement, not a test).

Runs ``skilldsl run TASK`` (the simulated cell, as by default) in this process with the runtime's tick
(``skilldsl.runtime.loop._tick``) replaced by a stop at its first call, and a profile hook noting every module
whose functions run on the way outside imports (module bodies run by an import are not counted there). Prints,
per task, the skilldsl modules imported and the modules whose functions ran::

    python tests/architecture/run_path_modules.py tasks/pour_drink.task tasks/wipe_table.task
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


class FirstTick(Exception):
    """Raised by the patched tick: the run got there."""


def measure(task: Path) -> dict:
    import skilldsl
    from skilldsl.cli import main
    from skilldsl.runtime import loop

    root = Path(skilldsl.__file__).resolve().parents[1]      # the checkout whose skilldsl is imported
    package = str(root / "skilldsl")
    ran: list[str] = []
    importing = [0]

    def module(filename: str) -> str:
        parts = list(Path(filename).relative_to(root).with_suffix("").parts)
        return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)

    def profile(frame, event, arg) -> None:
        code = frame.f_code
        if code.co_name == "<module>":
            importing[0] += {"call": 1, "return": -1}.get(event, 0)
        elif event == "call" and not importing[0] and code.co_filename.startswith(package):
            name = module(code.co_filename)
            if name not in ran:
                ran.append(name)

    def first_tick(*args, **kwargs):
        sys.setprofile(None)
        raise FirstTick

    loop._tick = first_tick
    sys.setprofile(profile)
    try:
        main(["run", str(task)])
    except FirstTick:
        pass
    finally:
        sys.setprofile(None)
    imported = sorted(m for m in sys.modules if m == "skilldsl" or m.startswith("skilldsl."))
    return {"task": str(task), "imported": len(imported), "ran": len(ran), "modules": ran}


if __name__ == "__main__":
    if len(sys.argv) != 2:      # one task per process: the modules a run imports stay imported
        import subprocess

        for task in sys.argv[1:]:
            subprocess.run([sys.executable, __file__, task], check=True)
        sys.exit(0)
    result = measure(Path(sys.argv[1]).resolve())
    print(json.dumps({k: v for k, v in result.items() if k != "modules"}), flush=True)
