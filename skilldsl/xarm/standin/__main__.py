"""``python -m skilldsl.xarm.standin``: the same as ``skilldsl xarm-standin``."""

import argparse
import sys

from skilldsl.errors import UserError
from skilldsl.xarm.standin.command import add_arguments, serve

parser = argparse.ArgumentParser(prog="python -m skilldsl.xarm.standin",
                                 description="A local stand-in of the xArm controller (a test double).")
add_arguments(parser)
try:
    sys.exit(serve(parser.parse_args()))
except UserError as error:
    print(error, file=sys.stderr)
    sys.exit(2)
except KeyboardInterrupt:
    sys.exit(130)
