"""Compiled scenes kept per process: a body built again for the same room and start copies its
physics instead of shaping and compiling its MJCF again.

Gymnasium's checker resets an env 13 times with one seed, an evaluation loop resets to the same
seeds, a test builds the same body twice: each of those built the scene from the MJCF (the dog's
some 0.2 s, the wheeled pet's 0.1 s on a busy machine) to the same compiled model. A
:class:`CompiledScenes` keys a body kind's scenes by the room as the body builds it (its
``repr``: the start pose and the ball included, ``-0.0`` apart from ``0.0``), the models folder
and a digest of its XML files (the models have no other files), so an edited model is built
again; what the build takes from the code (the dog's timestep, dm_control's quadruped) is fixed
for the process. Each body gets a copy of the physics (``Physics.copy()``: its own model and
data), so a fault that changes a body's model or a step of its physics leaves the next body
untouched; the MJCF root is shared, as what the physics was compiled from (read it, do not edit
it).
"""

from __future__ import annotations

import collections
import hashlib
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any, Generic, Protocol, Self, TypeVar

from embodied_pet.bodies.arena.rooms import RoomSpec


class Copyable(Protocol):
    """A physics that copies itself (dm_control's ``Physics.copy``)."""

    def copy(self, share_model: bool = False) -> Self: ...


P = TypeVar("P", bound=Copyable)

SCENES_KEPT = 8
"""Scenes a body kind keeps (the least recently used go first); a wheeled pet's scene takes some
3 MB (model, data and MJCF tree)."""


def models_digest(folder: Path) -> str:
    """A digest of the XML files in ``folder`` (a model and every file it may include)."""
    content = hashlib.sha256()
    for model in sorted(folder.glob("*.xml")):
        content.update(model.name.encode() + b"\0" + model.read_bytes() + b"\0")
    return content.hexdigest()


class CompiledScenes(Generic[P]):
    """The compiled scenes of one body kind.

    Args:
        build: the room's MJCF root (and whatever else the body keeps of it) and its compiled
            physics, fresh.
        models: the folder of the models ``build`` reads (the key names it and its content).
        size: the scenes kept.
    """

    def __init__(self, build: Callable[[RoomSpec], tuple[Any, P]],
                 models: Callable[[], Path], size: int = SCENES_KEPT) -> None:
        self._build, self._models, self._size = build, models, size
        self._kept: collections.OrderedDict[tuple[str, str, str], tuple[Any, P]] = \
            collections.OrderedDict()
        self._lock = threading.Lock()

    def get(self, spec: RoomSpec) -> tuple[Any, P]:
        """``build(spec)``'s root (shared) and a copy of its physics (the body's own)."""
        folder = self._models()
        key = (repr(spec), str(folder), models_digest(folder))
        with self._lock:
            kept = self._kept.get(key)
            if kept is not None:
                self._kept.move_to_end(key)
        if kept is None:
            kept = self._build(spec)
            with self._lock:
                self._kept[key] = kept
                while len(self._kept) > self._size:
                    self._kept.popitem(last=False)
        root, physics = kept
        return root, physics.copy()

    def clear(self) -> None:
        """Forget every scene."""
        with self._lock:
            self._kept.clear()
