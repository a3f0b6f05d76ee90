"""``python -m ladar_core``: the ``ladar`` command."""

import sys

from .cli import main

sys.exit(main())
