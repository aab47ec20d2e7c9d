"""A kind of body, as it registers: its maker, settings type, rooms and view, in one record.

A body written outside the package is a :class:`BodyKind` too, found with
``--body module:attr``, ``--body path/to/file.py:attr`` or ``--body path/to/package:attr``
(``attr`` defaults to ``BODY``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Protocol, Self, TypeVar

from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.errors import ConfigError, check_one_of

DEFAULT_ROOM = "default"
"""Names every body's default room (the grid's ``open`` layout, the MuJoCo ``default`` room)."""

CONFIG_FIELDS = ("body", "ticks", "seed", "library", "arbiter", "heading_tolerance_deg", "trace",
                 "record")
"""The run configuration's own top-level fields: no body may take one of them as its name (a
body's name is its configuration section's)."""


class Settings(Protocol):
    """A body's settings: plain data with the defaults as field defaults, validated when built
    (a frozen dataclass; see :func:`check_fields` for ``from_dict``)."""

    @property
    def tick_seconds(self) -> float:
        """Simulated seconds per tick."""
        ...

    def to_dict(self) -> dict[str, Any]:
        """JSON-able fields, as ``from_dict`` reads them (a run's ``config.json``)."""
        ...

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Self:
        """Settings from a config section.

        Raises:
            ConfigError: an unknown field or a bad value, naming it.
        """
        ...


S = TypeVar("S", bound=Settings)


def check_fields(cls: type, data: Mapping[str, Any], section: str) -> None:
    """Refuse the fields of ``data`` that the dataclass ``cls`` lacks, naming them and the
    valid ones (``section``: the config section's name, for the message)."""
    known = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ConfigError(f"unknown {section} fields {unknown}; valid fields: {sorted(known)}")


def check_bounds(settings: object, section: str,
                 bounds: Mapping[str, tuple[float, float, bool]]) -> None:
    """Each number field of ``settings`` named in ``bounds`` (name -> (low, high, low
    excluded)) lies in its range; a value outside is refused, never clipped."""
    for name, (lo, hi, open_lo) in bounds.items():
        v = getattr(settings, name)
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        if not ok or not (lo < v if open_lo else lo <= v) or v > hi:
            raise ConfigError(f"{section}.{name} must be a number in {'(' if open_lo else '['}"
                              f"{lo:g}, {hi:g}], got {v!r}")


def check_faults(faults: object, section: str, names: Sequence[str]) -> None:
    """``faults`` is a list of [name, tick] pairs with each name one of ``names``."""
    if not isinstance(faults, (list, tuple)):
        raise ConfigError(f"{section}.faults must be a list of [name, tick] pairs, e.g. "
                          f"[[\"push\", 100]]; got {faults!r}")
    for fault in faults:
        ok = (isinstance(fault, (list, tuple)) and len(fault) == 2 and fault[0] in names
              and isinstance(fault[1], int) and not isinstance(fault[1], bool) and fault[1] >= 0)
        if not ok:
            raise ConfigError(f"{section}.faults holds [name, tick] pairs with name one of "
                              f"{list(names)} and tick >= 0; got {fault!r}")


@dataclass(frozen=True)
class BodyKind(Generic[S]):
    """One kind of body.

    Attributes:
        name: the body's name (``--body``) and the name of its section of the run
            configuration (its settings' fields); not one of :data:`CONFIG_FIELDS`.
        make: ``make(settings, seed)`` builds a body.
        settings: the settings type: ``settings()`` gives the defaults and
            ``settings.from_dict(section)`` the validated settings of a config section.
        rooms: the rooms it can run in; ``default_room`` is used when none is named.
        room_field: the settings field that names the room.
        view: ``view(body)`` draws a body (video, env frames, rerun); None: no video or
            recording of its own.
        cameras: camera names ``--camera`` may choose (empty: it draws itself, no cameras).
        gl: its view renders with OpenGL (an off-screen GL backend is chosen first).
        check: ``check(settings, ticks)`` refuses a run the settings cannot have (a fault
            after the last tick), raising ConfigError.
        faults: the faults ``--fault NAME@TICK`` may inject; the settings then have a
            ``faults`` field of [name, tick] pairs.
        watchdog_field: the settings field (``stop`` or ``report``) that says whether a failed
            watchdog stops the run; an environment sets it to ``report`` and ends or fails the
            episode itself (see ``Violation.ends_episode``). None: the body has no such switch.
        summary: one line on what it is (``--help``, the README's table of bodies).

    Raises:
        ValueError: a name that is not an identifier or is a run field, a default room that
            is not one of its rooms, or a room field its settings lack.
    """

    name: str
    make: Callable[[S, int], Body]
    settings: type[S]
    rooms: tuple[str, ...]
    default_room: str
    room_field: str = "room"
    view: Callable[[Body], BodyView] | None = None
    cameras: tuple[str, ...] = ()
    gl: bool = False
    check: Callable[[S, int], None] | None = None
    faults: tuple[str, ...] = ()
    watchdog_field: str | None = None
    summary: str = ""

    def __post_init__(self) -> None:
        if not self.name.isidentifier() or self.name in CONFIG_FIELDS:
            raise ValueError(f"a body's name must be an identifier that names no run field "
                             f"({', '.join(CONFIG_FIELDS)}): it names its config section; got "
                             f"{self.name!r}")
        if self.default_room not in self.rooms:
            raise ValueError(f"body {self.name!r}: default_room {self.default_room!r} is not one "
                             f"of its rooms {list(self.rooms)}")
        fields = self.defaults()
        for field, what in ((self.room_field, "room_field"),
                            (self.watchdog_field, "watchdog_field")):
            if field is not None and field not in fields:
                raise ValueError(f"body {self.name!r}: its {what} {field!r} is not a field of "
                                 f"its settings {sorted(fields)}")

    def defaults(self) -> dict[str, Any]:
        """The default fields of its config section."""
        return dict(self.settings().to_dict())

    def parse(self, section: Mapping[str, Any]) -> S:
        """The validated settings of a config section.

        Raises:
            ConfigError: an unknown field or a bad value, naming it.
        """
        if not isinstance(section, Mapping):
            raise ConfigError(f"config field {self.name!r} must be an object, got {section!r}")
        try:
            return self.settings.from_dict(dict(section))
        except ConfigError:
            raise
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{self.name}: {exc}") from None

    def room_choices(self) -> tuple[str, ...]:
        """The names its room may be given by: ``default`` and its rooms, each once."""
        return self.rooms if DEFAULT_ROOM in self.rooms else (DEFAULT_ROOM, *self.rooms)

    def resolve_room(self, room: str) -> str | None:
        """Its name for ``room`` (``default``: its default room), or None if it has none."""
        if room == DEFAULT_ROOM:
            return self.default_room
        return room if room in self.rooms else None

    def place(self, cfg: dict[str, Any], room: str, option: str = "room") -> None:
        """Set the room of this body's section of ``cfg`` (``room``: one of its rooms, or
        ``default``).

        Raises:
            ConfigError: it has no such room, naming ``option`` and the choices.
        """
        check_one_of(f"{option} (of the {self.name} body)", room, self.room_choices())
        cfg[self.name][self.room_field] = self.resolve_room(room)
