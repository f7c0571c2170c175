import sys

from skilldsl.cli import main

sys.exit(main())
