"""``python -m reachplan``: the same as the ``reachplan`` command."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
