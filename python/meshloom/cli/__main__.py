"""``python -m meshloom.cli``: the meshloom command, as ``python -m meshloom``."""
import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
