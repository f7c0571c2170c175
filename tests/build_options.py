"""How the tests build a package with pip, offline when they can."""

from __future__ import annotations

import re
import tomllib
from importlib.metadata import version
from pathlib import Path


def isolation_options(project: Path) -> list[str]:
    """Build ``project`` with this environment's setuptools when it is recent enough (offline, fast), else let
    pip fetch the build requirements into an isolated environment."""
    requires = tomllib.loads((project / "pyproject.toml").read_text())["build-system"]["requires"]
    (minimum,) = [int(m.group(1)) for r in requires if (m := re.fullmatch(r"setuptools>=(\d+).*", r))]
    return ["--no-build-isolation"] if int(version("setuptools").split(".")[0]) >= minimum else []
