"""Battery as hunger: the state of charge falls with the energy the drive draws and a small idle
drain, and rises while the pet's nose is in a dock's charging zone; hunger = 1 - state of charge.

Energy drawn by the drive, per tick (``controller.Drive`` measures both terms inside the tick):

- the wheel motors' mechanical work: the positive part of force x velocity of each drive
  actuator, integrated at the control rate (braking is not charged, nor regenerated);
- the drivetrain's losses, which the physics model does not simulate (motor, gear and bearing
  friction, motor electronics): ``drive_loss_per_metre`` joules per metre the wheel rims roll
  while the drive is commanded to move (turning on the spot rolls them too).

Calibration (``scripts/calibrate_battery.py`` prints the figures): driving straight at cruise
speed (0.5 m/s, 0.246 m per tick) the motors do about 0.19 J of work per metre; with the losses
the drive draws 3.2 J per metre, 0.80 J per grid-cell length (0.25 m), so ``soc_per_joule`` =
0.0125 makes one cell of straight driving cost 0.01, the paper's hunger per movement step (0.0099
at the 0.01 s timestep as at 0.002 s: the timestep change of issue #7 needed no recalibration).
Starting from rest costs about a quarter of a cell more (the pet's kinetic energy), a quarter
turn on the spot about two thirds of a cell (the wheel rims roll 0.17 m). Over default episodes
(seeds 0-2) the drive draws about 3.5 J per metre of the pet's displacement over all ticks
(0.011 per cell; most of it nudging the ball straight along) and 4.0 J/m on the ticks of plain
movement (0.0125): turning on the spot, starting and backing off cost energy without moving the
pet far. A tick docked restores ``charge_per_tick`` = 0.1, the paper's hunger decrease per eating
tick.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BatteryConfig:
    """Battery parameters.

    Attributes:
        soc_per_joule: state of charge used per joule the drive draws.
        drive_loss_per_metre: joules the drivetrain loses per metre of wheel-rim travel.
        idle_drain_per_s: state of charge used per second, whatever the pet does.
        charge_per_tick: state of charge gained per tick docked (the paper: hunger -0.1).
        initial_soc: state of charge at the start.
    """

    soc_per_joule: float = 0.0125
    drive_loss_per_metre: float = 3.0
    idle_drain_per_s: float = 0.0004
    charge_per_tick: float = 0.1
    initial_soc: float = 1.0

    def __post_init__(self) -> None:
        for name in ("soc_per_joule", "drive_loss_per_metre", "idle_drain_per_s",
                     "charge_per_tick"):
            if getattr(self, name) < 0:
                raise ValueError(f"mujoco.battery.{name} must be >= 0, got {getattr(self, name)!r}")
        if not 0.0 <= self.initial_soc <= 1.0:
            raise ValueError(f"mujoco.battery.initial_soc must be in [0, 1], got {self.initial_soc!r}")


class Battery:
    """A battery's state of charge in [0, 1]."""

    def __init__(self, config: BatteryConfig) -> None:
        self.config = config
        self.soc = config.initial_soc

    @property
    def hunger(self) -> float:
        return 1.0 - self.soc

    def drive_energy(self, work_joules: float, travel_metres: float) -> float:
        """Joules the drive draws for ``work_joules`` of motor work over ``travel_metres``."""
        return work_joules + self.config.drive_loss_per_metre * travel_metres

    def tick(self, work_joules: float, travel_metres: float, seconds: float, docked: bool) -> None:
        """Apply one tick: drain by drive energy and time, charge when docked; clip to [0, 1]."""
        c = self.config
        soc = (self.soc - c.soc_per_joule * self.drive_energy(work_joules, travel_metres)
               - c.idle_drain_per_s * seconds)
        if docked:
            soc += c.charge_per_tick
        self.soc = 0.0 if soc < 0.0 else min(soc, 1.0)
