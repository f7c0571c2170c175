"""Package attributes imported on first use (PEP 562), so that importing a package stays cheap.

    __getattr__ = lazy_attributes(__name__, {"run": "skilldsl.runtime.loop"})

The first ``package.run`` imports ``skilldsl.runtime.loop`` and keeps its ``run`` in the package, so later
look-ups are plain attribute reads.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_attributes(package: str, homes: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package`` that imports each name of ``homes`` (name -> module) on first use."""

    def __getattr__(name: str) -> Any:
        if name not in homes:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(homes[name]), name)
        setattr(sys.modules[package], name, value)
        return value

    return __getattr__
