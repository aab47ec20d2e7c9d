"""The README's table of bodies is the registry's (scripts/readme_tables.py writes it)."""

import subprocess
import sys
from pathlib import Path

from embodied_pet.bodies import registry

ROOT = Path(__file__).resolve().parents[1]


def test_the_readmes_table_of_bodies_is_the_registrys():
    done = subprocess.run([sys.executable, "scripts/readme_tables.py", "--check"], cwd=ROOT,
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    readme = (ROOT / "README.md").read_text()
    for kind in registry.kinds():
        assert f"| `{kind.name}` | {kind.summary} |" in readme
