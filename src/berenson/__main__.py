"""``python -m berenson``: the same as the ``berenson`` command."""

import sys

from berenson.cli import main

sys.exit(main())
