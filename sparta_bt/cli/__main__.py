"""``python -m sparta_bt.cli``: the same as the ``sparta-bt`` command."""

import sys

from . import main

sys.exit(main())
