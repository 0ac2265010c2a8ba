"""``python -m cosim``: the command line of :mod:`cosim.cli`."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
