"""``python -m crosssections analyze SPEC ...``: the calculator (:mod:`crosssections.cli`)."""

import sys

from crosssections.cli import main

sys.exit(main())
