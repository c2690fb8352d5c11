"""``python -m robotsp.cli``: the command line, as the ``robotsp`` script runs it."""

import sys

from . import main

sys.exit(main())
