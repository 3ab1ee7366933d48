"""``python -m spinalcpg``: the same as the ``spinalcpg`` command."""

import sys

from spinalcpg.cli import main

sys.exit(main())
