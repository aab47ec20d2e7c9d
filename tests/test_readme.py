"""The README's figures are what scripts/readme_figures.py writes (the registry's bodies, the
criteria file, the recorded measurements: docs/figures.json), so they cannot drift."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from embodied_pet.bodies import registry

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures.json"


def _script(name):
    """scripts/NAME.py, imported with scripts/ on the path, as running it puts it (a script
    imports its neighbours: ``recorded``, ``bench_mujoco``), whichever test comes first."""
    if str(ROOT / "scripts") not in sys.path:
        sys.path.insert(0, str(ROOT / "scripts"))
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _env(figures):
    return {**os.environ, "EMBODIED_PET_FIGURES": str(figures)}


def test_the_readmes_figures_are_the_scripts():
    done = subprocess.run([sys.executable, "scripts/readme_figures.py", "--check"], cwd=ROOT,
                          capture_output=True, text=True, check=False,
                          env={k: v for k, v in os.environ.items() if k != "EMBODIED_PET_FIGURES"})
    assert done.returncode == 0, done.stderr
    readme = (ROOT / "README.md").read_text()
    for kind in registry.kinds():
        assert f"| `{kind.name}` | {kind.summary} |" in readme


@pytest.mark.slow
def test_a_recorded_benchmark_figure_that_changes_makes_the_readme_stale(tmp_path, monkeypatch):
    figures = json.loads(FIGURES.read_text())
    changed = figures["bench_grid"]["best_table"] = 98_700.0  # not what was measured
    copy = tmp_path / "figures.json"
    copy.write_text(json.dumps(figures, indent=2))

    done = subprocess.run([sys.executable, "scripts/readme_figures.py", "--check"], cwd=ROOT,
                          capture_output=True, text=True, check=False, env=_env(copy))
    assert done.returncode == 1, done.stdout + done.stderr
    assert "not what scripts/readme_figures.py writes" in done.stderr

    monkeypatch.setenv("EMBODIED_PET_FIGURES", str(copy))
    figures_module = _script("readme_figures")
    readme = (ROOT / "README.md").read_text()
    row = next(line for line in figures_module.rewritten(readme).splitlines()
               if line.startswith("| `scripts/bench_grid.py` |"))
    bench_grid = figures_module.bench("bench_grid")
    assert row == (f"| `scripts/bench_grid.py` | {bench_grid.WHAT} | "
                   f"{bench_grid.measured(figures['bench_grid'])} |")
    assert f"with the episode table: {changed:,.0f}" in row
    assert row not in readme  # the README's own row says what was measured


@pytest.mark.slow
def test_a_benchmark_records_its_figures_under_its_name_and_nothing_else(tmp_path):
    ours = FIGURES.read_text()
    copy = tmp_path / "figures.json"
    copy.write_text(ours)
    before = json.loads(ours)

    done = subprocess.run([sys.executable, "scripts/bench_grid.py", "--ticks", "300",
                           "--repeats", "1", "--record"], cwd=ROOT, capture_output=True,
                          text=True, check=False, env=_env(copy))
    assert done.returncode == 0, done.stderr
    after = json.loads(copy.read_text())
    entry = after.pop("bench_grid")
    before.pop("bench_grid", None)
    assert after == before
    assert FIGURES.read_text() == ours  # the file the variable names was written, not this one
    assert (entry["ticks"], entry["repeats"], entry["cpus"]) == (300, 1, os.cpu_count())
    assert len(entry["measured_on"]) == 10 and len(entry["off"]) == 1
    cell = _script("bench_grid").measured(entry)
    assert "over 1 repeat of 300 ticks" in cell
    assert f"with the episode table: {round(entry['best_table'], -2):,.0f}" in cell
    assert not list(tmp_path.glob(".figures.json.*"))  # the temporary name was renamed away
