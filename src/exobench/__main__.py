"""``python -m exobench`` runs the command line."""

import sys

from exobench.cli import main

sys.exit(main())
