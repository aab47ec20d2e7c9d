"""A step library whose import kills the process (as a segfaulting extension would)."""

import os

os._exit(3)
