"""`python -m rodchain_cosseratbench run [EXPERIMENT ...]` (see ``runner``)."""

import sys

from rodchain_cosseratbench.runner import main

sys.exit(main())
