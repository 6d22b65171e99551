"""``python -m apbi_lite`` is the ``apbi-lite`` command."""

import sys

from .cli import main

sys.exit(main())
