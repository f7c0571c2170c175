"""Makes tests/evaluation importable by name (fake_episodes) in this process and in spawned workers."""

import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)
