"""``python -m ttcbench``: the command line."""

import sys

from ttcbench._cli import main

sys.exit(main())
