"""The README's figures are what scripts/readme_figures.py writes (the registry's bodies, the
criteria file, the recorded measurements), so they cannot drift."""

import subprocess
import sys
from pathlib import Path

from embodied_pet.bodies import registry

ROOT = Path(__file__).resolve().parents[1]


def test_the_readmes_figures_are_the_scripts():
    done = subprocess.run([sys.executable, "scripts/readme_figures.py", "--check"], cwd=ROOT,
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    readme = (ROOT / "README.md").read_text()
    for kind in registry.kinds():
        assert f"| `{kind.name}` | {kind.summary} |" in readme
