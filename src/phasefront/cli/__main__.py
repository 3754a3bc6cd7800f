"""``python -m phasefront.cli``: the same as the ``phasefront`` console script."""

import sys

from . import main

sys.exit(main())
