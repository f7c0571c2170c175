"""Make the shared test helpers in tests/ (robot_contract.py) importable from this folder."""

import sys
from pathlib import Path

_TESTS = str(Path(__file__).resolve().parents[1])
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)
