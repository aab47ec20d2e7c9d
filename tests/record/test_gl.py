"""GL backend selection: strict explicit requests, EGL-then-OSMesa fallback, one clear error."""

from __future__ import annotations

import ctypes.util
import json
import logging
import os
import subprocess
import sys

import pytest

from embodied_pet import gl
from embodied_pet.errors import ConfigError

HAS_OSMESA = ctypes.util.find_library("OSMesa") is not None

SELECT = r"""
import json, os, sys
from embodied_pet import gl
info = gl.select(sys.argv[1] if len(sys.argv) > 1 else None)
import mujoco
print(json.dumps({"backend": info.backend, "renderer": info.renderer, "vendor": info.vendor,
                  "env": os.environ["MUJOCO_GL"], "pyopengl": os.environ["PYOPENGL_PLATFORM"],
                  "imported": gl.imported_backend()}))
"""


def select_in_subprocess(env_gl: str | None, *args: str) -> dict:
    """Runs gl.select() then imports mujoco in a fresh interpreter; returns what it reports."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    if env_gl is not None:
        env["MUJOCO_GL"] = env_gl
    done = subprocess.run([sys.executable, "-c", SELECT, *args], env=env, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.fixture
def isolated(monkeypatch: pytest.MonkeyPatch) -> pytest.MonkeyPatch:
    """This process's env restored afterwards, and no GL platform fixed by earlier imports."""
    monkeypatch.setenv("MUJOCO_GL", "")
    monkeypatch.setenv("PYOPENGL_PLATFORM", "")
    monkeypatch.setattr(gl, "imported_backend", lambda: None)
    monkeypatch.setattr(gl, "_opengl_platform", lambda: None)
    return monkeypatch


def test_unknown_mujoco_gl_value_lists_the_valid_backends(isolated: pytest.MonkeyPatch) -> None:
    isolated.setenv("MUJOCO_GL", "vulkan")
    with pytest.raises(gl.GLBackendError) as err:
        gl.select()
    msg = str(err.value)
    assert "'vulkan'" in msg and "egl" in msg and "osmesa" in msg and "MUJOCO_GL" in msg
    assert isinstance(err.value, ConfigError)


def test_glfw_is_never_accepted(isolated: pytest.MonkeyPatch) -> None:
    with pytest.raises(gl.GLBackendError, match="'glfw'.*egl, osmesa"):
        gl.select("glfw")


def test_explicit_egl_selects_egl_and_reports_its_renderer() -> None:
    out = select_in_subprocess("egl")
    assert out["backend"] == out["env"] == out["pyopengl"] == out["imported"] == "egl"
    assert out["renderer"] and out["vendor"]


@pytest.mark.skipif(not HAS_OSMESA, reason="libOSMesa is not installed (apt-get install -y "
                                           "libosmesa6); the OSMesa backend cannot be tested")
def test_explicit_osmesa_selects_osmesa_and_reports_its_renderer() -> None:
    out = select_in_subprocess(None, "osmesa")
    assert out["backend"] == out["env"] == out["pyopengl"] == out["imported"] == "osmesa"
    assert out["renderer"] and out["vendor"]


def test_automatic_selection_picks_a_headless_backend() -> None:
    out = select_in_subprocess(None)
    assert out["backend"] in gl.BACKENDS and out["imported"] == out["backend"]
    assert out["renderer"]


def test_all_backends_failing_gives_one_message_with_every_backend_and_fix(
        isolated: pytest.MonkeyPatch) -> None:
    def broken(backend: str, timeout: float = 0.0) -> gl.GLInfo:
        raise gl.GLProbeError(f"no {backend} library here")

    isolated.setattr(gl, "probe_backend", broken)
    with pytest.raises(gl.GLBackendError) as err:
        gl.select()
    msg = str(err.value)
    for text in ("no egl library here", "no osmesa library here", "apt-get install -y libegl1",
                 "apt-get install -y libosmesa6", "MUJOCO_GL=osmesa", "MUJOCO_GL=egl"):
        assert text in msg
    assert "\n" not in msg


def test_the_packages_own_headless_default_still_falls_back_to_osmesa(
        isolated: pytest.MonkeyPatch) -> None:
    """Importing embodied_pet.bodies.mujoco sets MUJOCO_GL=egl; that is no user request."""
    isolated.setenv("MUJOCO_GL", "egl")
    isolated.setenv("EMBODIED_PET_GL_DEFAULT", "egl")

    def only_osmesa(backend: str, timeout: float = 0.0) -> gl.GLInfo:
        if backend == "egl":
            raise gl.GLProbeError("no egl library here")
        return gl.GLInfo(backend, "llvmpipe")

    isolated.setattr(gl, "probe_backend", only_osmesa)
    assert gl.select().backend == "osmesa"


def test_a_requested_backend_that_fails_is_not_replaced_and_keeps_the_cause(
        isolated: pytest.MonkeyPatch) -> None:
    tried: list[str] = []

    def broken(backend: str, timeout: float = 0.0) -> gl.GLInfo:
        tried.append(backend)
        raise gl.GLProbeError("AttributeError: 'NoneType' object has no attribute 'glGetError'")

    isolated.setattr(gl, "probe_backend", broken)
    with pytest.raises(gl.GLBackendError, match="libosmesa6") as err:
        gl.select("osmesa")
    assert tried == ["osmesa"]
    assert isinstance(err.value.__cause__, gl.GLProbeError)


def test_selecting_after_mujoco_chose_another_backend_explains_the_order(
        isolated: pytest.MonkeyPatch) -> None:
    isolated.setattr(gl, "imported_backend", lambda: "glfw")
    with pytest.raises(gl.GLBackendError, match="before importing mujoco"):
        gl.select("egl")


def test_without_probing_only_the_variables_are_set(isolated: pytest.MonkeyPatch) -> None:
    def never(backend: str, timeout: float = 0.0) -> gl.GLInfo:
        raise AssertionError("probed")

    isolated.setattr(gl, "probe_backend", never)
    isolated.setenv("MUJOCO_GL", "OSMesa")
    assert gl.select(probe=False) == gl.GLInfo("osmesa")
    assert os.environ["MUJOCO_GL"] == os.environ["PYOPENGL_PLATFORM"] == "osmesa"


def test_the_renderer_string_is_logged_once(isolated: pytest.MonkeyPatch,
                                            caplog: pytest.LogCaptureFixture) -> None:
    isolated.setattr(gl, "probe_backend",
                     lambda b, timeout=0.0: gl.GLInfo(b, "llvmpipe (test)", "Mesa"))
    with caplog.at_level(logging.INFO, logger="embodied_pet"):
        info = gl.select()
    assert info.backend == "egl"
    assert [r.getMessage() for r in caplog.records] == ["GL backend egl: llvmpipe (test) (Mesa)"]


def test_pyopengl_4s_linux_platform_serves_egl_but_not_osmesa(isolated: pytest.MonkeyPatch) -> None:
    """PyOpenGL 4 imports one ``linux`` platform that finds GLX or EGL at run time."""
    isolated.setattr(gl, "imported_backend", lambda: "egl")
    isolated.setattr(gl, "_opengl_platform", lambda: "linux")
    assert gl.select(probe=False).backend == "egl"
    with pytest.raises(gl.GLBackendError, match="mujoco is already imported"):
        gl.select("osmesa", probe=False)
    isolated.setattr(gl, "imported_backend", lambda: None)
    with pytest.raises(gl.GLBackendError, match="PyOpenGL is already imported with the 'linux'"):
        gl.select("osmesa", probe=False)
