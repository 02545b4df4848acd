"""``python -m gollum.cli``: the ``gollum`` command."""

import sys

from gollum.cli import main

sys.exit(main())
