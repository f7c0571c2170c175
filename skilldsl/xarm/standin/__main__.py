"""``python -m skilldsl.xarm.standin``: the same as ``skilldsl xarm-standin``."""

import sys

from skilldsl.cli import main

sys.exit(main(["xarm-standin", *sys.argv[1:]]))
