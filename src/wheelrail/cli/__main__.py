"""``python -m wheelrail.cli``."""

import sys

from wheelrail.cli import main

sys.exit(main())
