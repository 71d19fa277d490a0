"""``python -m hypersnake``: the same as the ``hypersnake`` command."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
