"""``python -m reachplan.cli``: the same as the ``reachplan`` command."""

import sys

from .entry import main

if __name__ == "__main__":
    sys.exit(main())
