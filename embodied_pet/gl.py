"""Selects the headless OpenGL backend (EGL or OSMesa) for MuJoCo rendering, before mujoco is imported.

mujoco, dm_control and PyOpenGL fix their GL platform when they are first imported, from the
``MUJOCO_GL`` and ``PYOPENGL_PLATFORM`` environment variables. :func:`select` therefore probes each
candidate backend in a short subprocess (:func:`probe_backend`: create a ``mujoco.GLContext``,
make it current, read ``GL_RENDERER``), then sets both variables for this process. Call it before
anything imports mujoco; GLFW (which needs a display) is never chosen.
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
from dataclasses import dataclass

from embodied_pet.errors import ConfigError

BACKENDS = ("egl", "osmesa")
"""The headless backends, in the order automatic selection tries them."""

FIXES = {
    "egl": "install EGL with `apt-get install -y libegl1` (Mesa: libegl-mesa0), or use MUJOCO_GL=osmesa",
    "osmesa": "install OSMesa with `apt-get install -y libosmesa6`, or use MUJOCO_GL=egl",
}
"""How to repair each backend, for error messages."""

PROBE_TIMEOUT_S = 60.0
"""Longest a probe subprocess may take (llvmpipe start-up on a loaded machine is ~0.5 s)."""

_log = logging.getLogger("embodied_pet")
_PROBED: dict[str, GLInfo] = {}  # backends that passed their probe in this process

_PROBE = r"""
import json, mujoco
from OpenGL import GL
module = mujoco.GLContext.__module__
ctx = mujoco.GLContext(16, 16)
ctx.make_current()
names = (GL.GL_RENDERER, GL.GL_VENDOR, GL.GL_VERSION)
info = [(GL.glGetString(n) or b"").decode() for n in names]
ctx.free()
print(json.dumps({"module": module, "renderer": info[0], "vendor": info[1], "version": info[2]}))
"""


class GLBackendError(ConfigError):
    """No usable GL backend, or the requested one fails; the message says why and how to fix it."""


class GLProbeError(RuntimeError):
    """A backend failed its probe subprocess; the message is the subprocess's error."""


@dataclass(frozen=True)
class GLInfo:
    """The selected backend and what its OpenGL context reports.

    Attributes:
        backend: ``"egl"`` or ``"osmesa"``.
        renderer: ``GL_RENDERER``, e.g. ``"llvmpipe (LLVM 15.0.6, 256 bits)"``; None if not probed.
        vendor: ``GL_VENDOR``, e.g. ``"Mesa/X.org"``; None if not probed.
        version: ``GL_VERSION``; None if not probed.
    """

    backend: str
    renderer: str | None = None
    vendor: str | None = None
    version: str | None = None


def probe_backend(backend: str, timeout: float = PROBE_TIMEOUT_S) -> GLInfo:
    """Creates a GL context with ``backend`` in a fresh Python subprocess and reads its strings.

    Args:
        backend: one of :data:`BACKENDS`.
        timeout: seconds before the probe is abandoned.

    Returns:
        The backend's renderer, vendor and version strings.

    Raises:
        GLProbeError: the context could not be created; the message is the subprocess's error.
    """
    env = {**os.environ, "MUJOCO_GL": backend, "PYOPENGL_PLATFORM": backend}
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                              text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as err:
        raise GLProbeError(f"the probe did not finish within {timeout:.0f} s") from err
    if done.returncode != 0:
        lines = [ln.strip() for ln in done.stderr.splitlines() if ln.strip()]
        why = lines[-1] if lines else f"the probe exited with status {done.returncode}"
        if done.returncode < 0:
            why = f"the probe crashed with signal {-done.returncode}" + (f" ({why})" if lines else "")
        raise GLProbeError(why)
    out = json.loads(done.stdout.strip().splitlines()[-1])
    if not out["module"].endswith(backend):
        raise GLProbeError(f"mujoco loaded {out['module']} instead of the {backend} backend")
    return GLInfo(backend, out["renderer"], out["vendor"], out["version"])


def imported_backend() -> str | None:
    """The backend mujoco was imported with in this process, or None if mujoco is not imported.

    Returns ``"glfw"`` when mujoco chose its default (a display backend), and ``"<name> (failed)"``
    when mujoco was told to use a backend whose libraries did not load.
    """
    mujoco = sys.modules.get("mujoco")
    if mujoco is None:
        return None
    ctx = getattr(mujoco, "GLContext", None)
    if ctx is None:
        return "disabled"
    module = getattr(ctx, "__module__", "") or ""
    name = module.rsplit(".", 1)[-1]
    if name == "gl_context":  # mujoco's placeholder for a backend that failed to import
        requested = getattr(sys.modules.get(module), "_MUJOCO_GL", "") or "glfw"
        return f"{requested} (failed)"
    return name


def _requested(requested: str | None) -> str | None:
    """The explicit request (argument, else MUJOCO_GL), lower-cased and validated; None if none."""
    source = "the --gl option" if requested is not None else "MUJOCO_GL"
    value = requested if requested is not None else os.environ.get("MUJOCO_GL")
    if requested is None and value and value == os.environ.get("EMBODIED_PET_GL_DEFAULT"):
        return None  # the package's headless default, not a request: probe EGL, then OSMesa
    if value is None or not value.strip():
        return None
    name = value.strip().lower()
    if name not in BACKENDS:
        raise GLBackendError(
            f"GL backend {value!r} (from {source}) is not supported; valid backends: "
            f"{', '.join(BACKENDS)} (e.g. MUJOCO_GL=egl), or unset MUJOCO_GL to pick one "
            "automatically")
    return name


SERVED_BY = {"linux": ("egl",)}
"""PyOpenGL platforms that serve another backend's contexts: PyOpenGL 4's ``linux`` platform
finds GLX or EGL at run time, so an EGL context works under it (OSMesa does not)."""


def _opengl_platform() -> str | None:
    """The platform PyOpenGL fixed in this process (``egl``, ``osmesa``, ``glx``...), or None.

    Read from the platform plugin PyOpenGL loaded: PyOpenGL 4 implements EGL with its
    ``LinuxPlatform`` class, so the class's module does not name the platform.
    """
    platform = sys.modules.get("OpenGL.platform")
    if platform is None or getattr(platform, "PLATFORM", None) is None:
        return None
    plugins = sys.modules.get("OpenGL.plugins")
    if plugins is not None and hasattr(plugins, "PlatformPlugin"):
        loaded = [p.name for p in plugins.PlatformPlugin.all() if getattr(p, "loaded", False)]
        if loaded:
            return loaded[-1]
    return type(platform.PLATFORM).__module__.rsplit(".", 1)[-1]


def _check_not_imported(backend: str | None) -> None:
    """Raises if mujoco or PyOpenGL already fixed a platform other than ``backend``."""
    fix = ("the GL backend must be selected before importing mujoco, dm_control or OpenGL: call "
           "embodied_pet.gl.select() first, or set MUJOCO_GL=egl (or osmesa) in the environment")
    loaded = imported_backend()
    if loaded is not None and loaded.endswith("(failed)"):
        raise GLBackendError(
            f"mujoco was imported with MUJOCO_GL={loaded.split()[0]} but that backend failed to "
            f"load (PYOPENGL_PLATFORM={os.environ.get('PYOPENGL_PLATFORM')!r} must be unset or "
            f"match it, and its library must be installed); {fix}")
    want = f"MUJOCO_GL={backend}" if backend else "a headless backend"
    if loaded is not None and loaded != backend:
        raise GLBackendError(
            f"mujoco is already imported with the {loaded!r} GL backend, so {want} cannot take "
            f"effect; {fix}")
    platform = _opengl_platform()
    if platform is not None and backend is not None and platform != backend \
            and backend not in SERVED_BY.get(platform, ()):
        raise GLBackendError(
            f"PyOpenGL is already imported with the {platform!r} platform, so {want} cannot take "
            f"effect; {fix}")


def _apply(backend: str) -> None:
    os.environ["MUJOCO_GL"] = backend
    os.environ["PYOPENGL_PLATFORM"] = backend


def select(requested: str | None = None, probe: bool = True) -> GLInfo:
    """Chooses the GL backend for this process and sets MUJOCO_GL and PYOPENGL_PLATFORM.

    An explicit request (``requested``, else the MUJOCO_GL variable) is honoured strictly; without
    one, EGL is tried, then OSMesa.

    Args:
        requested: ``"egl"`` or ``"osmesa"``; None to use MUJOCO_GL or choose automatically.
        probe: create a context in a subprocess to check the backend works (and read its renderer
            string); False only validates and sets the variables (runs without video).

    Returns:
        The chosen backend, with its renderer and vendor strings when probed.

    Raises:
        GLBackendError: an unknown backend; a requested backend that fails (its probe error is
            the ``__cause__``); no backend works; or mujoco was already imported with another one.
    """
    want = _requested(requested)
    loaded = imported_backend()
    if want is None:  # keep a usable backend that mujoco or PyOpenGL already fixed
        fixed = loaded if loaded is not None else _opengl_platform()
        want = fixed if fixed in BACKENDS else None
    _check_not_imported(want)
    if not probe:
        backend = want or BACKENDS[0]
        _apply(backend)
        return GLInfo(backend)
    candidates = (want,) if want else BACKENDS
    failures: list[tuple[str, GLProbeError]] = []
    for backend in candidates:
        try:
            cached = _PROBED.get(backend) if loaded == backend else None  # mujoco runs on it
            info = cached or probe_backend(backend)
        except GLProbeError as err:
            failures.append((backend, err))
            continue
        _apply(backend)
        _PROBED[backend] = info
        _log.info("GL backend %s: %s (%s)", backend, info.renderer, info.vendor)
        return info
    if want:
        failed, cause = failures[0]
        raise GLBackendError(
            f"GL backend {failed!r} was requested but does not work: {cause}; fix: "
            f"{FIXES[failed]}") from cause
    tried = "; ".join(f"{b}: {why} (fix: {FIXES[b]})" for b, why in failures)
    raise GLBackendError(f"no headless GL backend works (tried {', '.join(BACKENDS)}): {tried}")

