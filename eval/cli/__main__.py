"""``python -m eval.cli``: the ``nao-pointing`` command line."""

import sys

from eval.cli import main

sys.exit(main())
