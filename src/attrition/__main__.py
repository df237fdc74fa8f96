"""``python -m attrition <verb> ...``: the ``attrition`` command."""

import sys

from attrition.cli import main

sys.exit(main())
