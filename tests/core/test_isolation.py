"""The core and the skills are body-agnostic: importing them loads no engine or recorder."""

import subprocess
import sys

FORBIDDEN = ("mujoco", "dm_control", "rerun", "imageio", "matplotlib")


def test_core_and_skills_import_no_engine_renderer_or_recorder():
    code = (
        "import importlib, pkgutil, sys, embodied_pet.core, embodied_pet.skills\n"
        "for pkg in (embodied_pet.core, embodied_pet.skills):\n"
        "    for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + '.'):\n"
        "        importlib.import_module(info.name)\n"
        f"bad = [m for m in sys.modules if m.split('.')[0] in {FORBIDDEN!r}]\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
