"""``python -m embodied_pet``: the ``embodied-pet`` command."""

import sys

from embodied_pet.console import main

sys.exit(main())
