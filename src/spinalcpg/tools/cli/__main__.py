"""``python -m spinalcpg.tools.cli``: the same as the ``spinalcpg`` command."""

import sys

from spinalcpg.tools.cli import main

sys.exit(main())
