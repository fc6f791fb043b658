"""``python -m mrfault.cli``: the same as the ``mrfault`` command."""

import sys

from . import main

sys.exit(main())
