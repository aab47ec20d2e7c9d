"""Battery as hunger: state of charge falls with the wheel motors' work and an idle drain,
rises while the pet's nose is in a dock's charging zone; hunger = 1 - state of charge.

Calibration (see ``scripts/calibrate_battery.py``): driving straight at cruise speed does about
``joules_per_cell`` of mechanical work per grid-cell length (0.25 m), so a move of one cell costs
``soc_per_cell`` (0.01, the paper's rate per movement step) and a tick docked restores 0.1.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BatteryConfig:
    """Battery parameters.

    Attributes:
        soc_per_joule: state of charge used per joule of wheel work.
        idle_drain_per_s: state of charge used per second, whatever the pet does.
        charge_per_tick: state of charge gained per tick docked (the paper: hunger -0.1).
        initial_soc: state of charge at the start.
    """

    soc_per_joule: float = 0.11
    idle_drain_per_s: float = 0.0004
    charge_per_tick: float = 0.1
    initial_soc: float = 1.0

    def __post_init__(self) -> None:
        for name in ("soc_per_joule", "idle_drain_per_s", "charge_per_tick"):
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

    def tick(self, work_joules: float, seconds: float, docked: bool) -> None:
        """Apply one tick: drain by work and time, charge when docked; clip to [0, 1]."""
        c = self.config
        soc = self.soc - c.soc_per_joule * work_joules - c.idle_drain_per_s * seconds
        if docked:
            soc += c.charge_per_tick
        self.soc = 0.0 if soc < 0.0 else 1.0 if soc > 1.0 else soc
