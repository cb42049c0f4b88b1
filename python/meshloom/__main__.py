"""``python -m meshloom``: the meshloom command (see meshloom.cli), its exit code passed through."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
