"""An example body defined outside the package: a holonomic disc robot in MuJoCo (disc.xml).

It runs the paper's step library (``embodied_pet.skills.pet:LIBRARY``) unchanged, through every
command, as a user would plug in a robot of their own::

    embodied-pet run --body examples/disc --ticks 1500
    embodied-pet validate --bodies grid,mujoco,examples/disc --seeds 0-3
    embodied-pet compare --bodies grid,examples/disc --out runs/compare

What the disc is (Table I's primitives bound to it):

- p1: the food smell, the mean of the docks' odor readings at the four nose sites (each reading
  saturates at 0.5 inside a dock's charging zone); p2: the change of p1 over the last tick.
- p3..p6 initiate a world-axis component of the next tick's movement (p3 +x, p4 -x, p5 +y,
  p6 -y; two together: a diagonal, one straight movement at cruise speed). An axis's Result is 0
  when the disc made less than ``block_fraction`` of the progress it was commanded along that
  axis (a wall, the ball pinned against one), else 1.
- p7 and p9: the food and the toy direction, up the odor gradient sampled at the nose sites
  (a least-squares plane through the concentrations); p8: the heading, the direction of the
  disc's last movement (it never turns: a disc has no front).
- hunger = 1 - state of charge: driving uses ``soc_per_metre`` per metre (0.01 per grid cell of
  0.25 m) plus a small idle drain; a tick docked (every nose reading saturated by a dock's odor)
  charges ``charge_per_tick``. play rises 0.05 a tick and falls 0.1 a tick playing: a tick the
  disc drives with the ball's odor saturated at every nose site (it touches the ball).

The package: :mod:`.settings` (the rooms and the ``disc`` config section), :mod:`.model` (disc.xml
placed in a room), :mod:`.body` (the primitives on the physics), :mod:`.view` (video frames and
the rerun scene) and :mod:`.kind` (the registration, ``BODY``). Importing it imports no engine:
MuJoCo loads when a body is made, after the command has chosen its GL backend.
"""

from .kind import BODY

__all__ = ["BODY"]