"""``python -m granwave_core`` runs the ``granwave`` command (:func:`granwave_core.cli.main`)."""

import sys

from granwave_core.cli import main

if __name__ == "__main__":
    sys.exit(main())
