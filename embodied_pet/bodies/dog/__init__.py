"""The dog: dm_control's suite quadruped, walked by a trot planned one tick at a time.

- :mod:`quadruped`: the attachable mjcf model, a standalone scene, the leg geometry, placing it.
- :mod:`gait`: the trot's plan and inverse kinematics (plain numpy).
- :mod:`walker`: the tick-level API (``Walker.move``, ``Walker.rest``) a body calls.

Importing this package makes the headless default explicit before mujoco is imported, as
``embodied_pet.bodies.mujoco`` does: mujoco otherwise picks GLFW, which needs a display.
"""

import os as _os
import sys as _sys

if "mujoco" not in _sys.modules and not _os.environ.get("MUJOCO_GL"):
    _os.environ["MUJOCO_GL"] = "egl"
    _os.environ["EMBODIED_PET_GL_DEFAULT"] = "egl"  # not the user's choice: gl.select may change it
