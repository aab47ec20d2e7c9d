"""The README's stated figures, made by one script so that they cannot drift.

Each block of the README between ``<!-- figure:NAME -->`` and ``<!-- /figure -->`` is written
here: from the code itself (``bodies``: the registry; ``paper_pet_criteria``: the criteria
file), or from measurements recorded in ``docs/figures.json`` (``scripts/recorded.py``):
``policies``, the policy table; ``paper_pet``, the paper's pet over rooms and seeds;
``benchmarks``, the table of every benchmark script's figures, each row the script's ``WHAT``
and its ``measured(results)`` of what it recorded with ``--record``. A figure in prose is an
inline ``<!-- value:NAME -->...<!-- /value -->`` on one line, written by ``VALUES[NAME]``
from the recorded figures (``commands``: how long the README's two commands take).

Usage: python scripts/readme_figures.py [--measure NAME ...] [--check]

``--measure`` measures again (minutes) and records: ``policies``, ``paper_pet`` and
``commands`` here, a benchmark's name by running that script with ``--record`` and its
default arguments; then the README is written. ``--check`` changes nothing and exits 1 when a
README figure is not what this script writes (``tests/test_readme.py`` runs it).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

SCRIPTS = Path(__file__).resolve().parent
if str(SCRIPTS) not in sys.path:  # imported from elsewhere (the tests): the scripts' folder
    sys.path.insert(0, str(SCRIPTS))

import recorded

ROOT = SCRIPTS.parent
README = ROOT / "README.md"
CRITERIA = ROOT / "criteria" / "paper_pet.toml"
BLOCK = re.compile(r"(<!-- figure:(\w+) -->\n).*?(<!-- /figure -->)", re.DOTALL)
VALUE = re.compile(r"(<!-- value:(\w+) -->).*?(<!-- /value -->)")
# the benchmark scripts, in the README table's order; each records under its file's stem
BENCHMARKS = ("bench_grid", "bench_mujoco", "bench_dog", "bench_render", "bench_rerun",
              "bench_memory", "bench_startup", "bench_validate", "bench_envs", "calibrate_battery")

POLICY_SWEEP: dict[str, Any] = {"seeds": [0, 1, 2], "ticks": 2000}
PAPER_SWEEP: dict[str, Any] = {"rooms": ["default", "small", "three_docks", "blocked"],
                               "seeds": list(range(16)), "ticks": 2000}


# -- from the code ---------------------------------------------------------------------------
def bodies() -> str:
    """The registered bodies: name, what it is, rooms, cameras, faults."""
    from embodied_pet.bodies import registry

    def code(items: tuple[str, ...]) -> str:
        return ", ".join(f"`{i}`" for i in items) if items else "none"

    header = ("| `--body` | what it is | rooms (`--room`; the first is `default`) | cameras "
              "(`--camera`) | faults (`--fault`) |")
    rows = [header, "|---|---|---|---|---|"]
    for kind in registry.kinds():
        rooms = (kind.default_room, *(r for r in kind.rooms if r != kind.default_room))
        rows.append(f"| `{kind.name}` | {kind.summary} | {code(rooms)} | {code(kind.cameras)} | "
                    f"{code(kind.faults)} |")
    return "\n".join(rows)


def paper_pet_criteria() -> str:
    """What criteria/paper_pet.toml requires, scope by scope (over the default criteria)."""
    data = tomllib.loads(CRITERIA.read_text())
    lines = ["| scope | requires |", "|---|---|"]

    def scope(name: str, rules: dict[str, Any]) -> None:
        said = [f"`{m} {r}`" for m, r in rules.items() if isinstance(r, str)]
        if said:
            lines.append(f"| {name} | {', '.join(said)} |")
        for room, sub in rules.get("rooms", {}).items():
            scope(f"{name}, room {room}", sub)

    for table, rules in data.items():
        if isinstance(rules, dict):
            scope("every episode" if table == "all" else table, rules)
    return "\n".join(lines)


# -- measured --------------------------------------------------------------------------------
def measure_policies() -> dict[str, Any]:
    """The structural and a random policy on both bodies (scripts/compare_policies.py)."""
    from embodied_pet.envs.policy_table import on_thresholds, play_policies, table
    from embodied_pet.envs.task import task_config

    out = {}
    for body in ("mujoco", "grid"):
        cfg = task_config(body=body, ticks=POLICY_SWEEP["ticks"])
        episodes = play_policies(["structural", "random"], body, POLICY_SWEEP["seeds"],
                                 POLICY_SWEEP["ticks"])
        rows = table(episodes, on_thresholds(cfg)).splitlines()
        out[body] = [rows[0]] + [r for r in rows[1:] if " mean " in r]
    return {"sweep": POLICY_SWEEP, "tables": out}


def measure_paper_pet() -> dict[str, Any]:
    """The paper's pet under criteria/paper_pet.toml: per body and room, over the seeds."""
    from embodied_pet.validate import validate

    report = validate(bodies=("grid", "mujoco"), rooms=PAPER_SWEEP["rooms"],
                      seeds=PAPER_SWEEP["seeds"], ticks=PAPER_SWEEP["ticks"],
                      criteria=CRITERIA)
    groups: dict[str, list[dict[str, Any]]] = {}
    for row in report.episodes:
        groups.setdefault(f"{row['body']} {row['room']}", []).append(row)

    def stats(rows: list[dict[str, Any]], metric: str) -> list[float]:
        values = sorted(r[metric] for r in rows if isinstance(r.get(metric), (int, float)))
        return [round(values[0], 3), round(values[len(values) // 2], 3), round(values[-1], 3)]

    metrics = ("play.efficiency", "hunger.efficiency", "hunger.max", "longest_idle",
               "hunger.activations", "play.activations")
    return {"sweep": PAPER_SWEEP, "passed": report.passed, "failures": len(report.failures),
            "groups": {g: {m: stats(rows, m) for m in metrics} for g, rows in groups.items()}}


def policies() -> str:
    """The policy table as measured (mean over the seeds)."""
    m = recorded.load("policies")
    sweep = m["sweep"]
    lines = []
    for body, rows in m["tables"].items():
        lines.append(f"{body} pet, seeds {sweep['seeds'][0]}-{sweep['seeds'][-1]}, up to "
                     f"{sweep['ticks']} ticks (the mean over the seeds)")
        lines += rows
    return "```\n" + "\n".join(lines) + "\n```"


def paper_pet() -> str:
    """The paper's pet over rooms and seeds: min / median / max per metric."""
    m = recorded.load("paper_pet")
    sweep = m["sweep"]
    metrics = list(next(iter(m["groups"].values())))
    verdict = ("every criterion holds on every episode" if m["passed"]
               else f"{m['failures']} criteria broken")
    intro = (f"Measured on seeds {sweep['seeds'][0]}-{sweep['seeds'][-1]}, {sweep['ticks']} "
             f"ticks (min / median / max over the seeds; {verdict}):")
    lines = [intro, "", "| body, room | " + " | ".join(metrics) + " |",
             "|---|" + "---|" * len(metrics)]
    for group, values in m["groups"].items():
        lines.append(f"| {group} | " + " | ".join(
            " / ".join(f"{v:g}" for v in values[k]) for k in metrics) + " |")
    return "\n".join(lines)


def bench(name: str) -> ModuleType:
    """The benchmark script ``scripts/NAME.py``, imported (its ``WHAT`` and ``measured``)."""
    return importlib.import_module(name)


def benchmarks() -> str:
    """The Benchmarks table: per script, what it measures and what it recorded."""
    entries = {name: recorded.load(name) for name in BENCHMARKS}
    cpus = sorted({e["cpus"] for e in entries.values()})
    dates = sorted({e["measured_on"] for e in entries.values()})
    loads = sorted(e["load_average"][0] for e in entries.values())
    intro = (f"Recorded on {' and '.join(map(str, cpus))} CPUs, "
             f"{dates[0] if len(dates) == 1 else f'{dates[0]} to {dates[-1]}'} (1-minute load "
             f"average {loads[0]:.1f}–{loads[-1]:.1f} as each script finished):")
    rows = [intro, "", "| script | what | measured |", "|---|---|---|"]
    for name, entry in entries.items():
        module = bench(name)
        cell = module.measured(entry)
        if "|" in cell or "\n" in cell:
            raise SystemExit(f"readme_figures: {name}.measured() wrote a cell that breaks the "
                             f"table: {cell!r}")
        rows.append(f"| `scripts/{name}.py` | {module.WHAT} | {cell} |")
    return "\n".join(rows)


# -- the README's two commands ---------------------------------------------------------------
def _timed(cmd: list[str], cwd: Path, ok: tuple[int, ...] = (0,),
           **kwargs: Any) -> tuple[float, str]:
    """Wall seconds of ``cmd`` and the last line it printed; exits if its exit status is not
    one of ``ok``."""
    print("measuring:", " ".join(cmd), flush=True)
    start = time.perf_counter()
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False, **kwargs)
    took = time.perf_counter() - start
    lines = (done.stdout.strip() or done.stderr.strip() or "-").splitlines()
    print(f"  {took:.1f} s, exit {done.returncode}: {lines[-1]}", flush=True)
    if done.returncode not in ok:
        raise SystemExit(f"readme_figures: {' '.join(cmd)} failed (exit {done.returncode}):\n"
                         + "\n".join((done.stdout + done.stderr).splitlines()[-20:]))
    return took, lines[-1]


def measure_commands() -> dict[str, Any]:
    """The README's two commands: each install in a new virtual environment (from a copy of the
    working tree, pip's cache off: a new machine's first install), the main job (best of two)
    and the tests (in this environment, from the repository's root), the tests also on one
    worker."""
    bin_dir = Path(sys.executable).parent
    main_job = shutil.which("embodied-pet", path=str(bin_dir)) or "embodied-pet"
    out: dict[str, Any] = {"python": sys.version.split()[0]}
    with tempfile.TemporaryDirectory(prefix="readme_commands.") as tmp:
        # the main job twice, the quicker counts: one run is at the mercy of the machine's other
        # work (this machine is shared; the tests and installs take too long to repeat)
        out["main_job_runs"] = [_timed([main_job, "run", "--out", str(Path(tmp) / f"run{i}")],
                                       ROOT)[0] for i in range(2)]
        out["main_job_s"] = min(out["main_job_runs"])
        # a failing test (exit 1) still times the suite, and its summary line says so; an
        # interrupted run or a collection error (exit 2 and up) does not
        out["tests_s"], out["tests_summary"] = _timed(
            [sys.executable, "-m", "pytest", "-q", "-n", "2"], ROOT, ok=(0, 1))
        out["tests_one_worker_s"], out["tests_one_worker_summary"] = _timed(
            [sys.executable, "-m", "pytest", "-q"], ROOT, ok=(0, 1))
        out["rl_extra"] = importlib.util.find_spec("stable_baselines3") is not None
        files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT,
                               capture_output=True, check=True).stdout.decode().split("\0")
        src = Path(tmp) / "src"
        for name in filter(None, files):
            if (ROOT / name).is_file():
                (src / name).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(ROOT / name, src / name)
        env = {**os.environ, "PIP_NO_CACHE_DIR": "1", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
        env.pop("VIRTUAL_ENV", None)
        for key, target in (("install_s", "."), ("install_test_s", ".[test]")):
            venv = Path(tmp) / f"venv_{key}"
            made, _ = _timed([sys.executable, "-m", "venv", str(venv)], src, env=env)
            installed, _ = _timed([str(venv / "bin" / "pip"), "install", "-e", target], src,
                                  env=env)
            out[key] = made + installed
    return out


def _duration(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 90 else f"{seconds / 60:.1f} minutes"


def _commands(key: str) -> Callable[[], str]:
    return lambda: _duration(recorded.load("commands")[key])


def _render(fn: Callable[[dict[str, Any]], float], fmt: str) -> Callable[[], str]:
    return lambda: format(fn(recorded.load("bench_render")), fmt)


def _showcase() -> str:
    seconds = recorded.load("bench_render")["showcase_s"]
    if seconds is None:
        raise SystemExit(f"readme_figures: {recorded.path()}'s bench_render was recorded with "
                         f"--no-showcase: run {recorded.how('bench_render')}")
    return f"{seconds:.0f} s"


VALUES: dict[str, Callable[[], str]] = {
    "commands_cpus": lambda: str(recorded.load("commands")["cpus"]),
    "commands_date": lambda: str(recorded.load("commands")["measured_on"]),
    "install": _commands("install_s"),
    "main_job": _commands("main_job_s"),
    "first_command": lambda: _duration(recorded.load("commands")["install_s"]
                                       + recorded.load("commands")["main_job_s"]),
    "install_test": _commands("install_test_s"),
    "tests": _commands("tests_s"),
    "tests_one_worker": _commands("tests_one_worker_s"),
    "second_command": lambda: _duration(recorded.load("commands")["install_test_s"]
                                        + recorded.load("commands")["tests_s"]),
    "showcase_s": _showcase,
    "pipeline_ratio": _render(lambda r: bench("bench_render").pipeline_ratio(r), ".2f"),
    "balanced_slowdown": _render(lambda r: bench("bench_render").balanced_slowdown(r), ".1f"),
    "dog_speed": lambda: format(recorded.load("bench_dog")["simulated_s"]
                                / recorded.load("bench_dog")["best"]["episode"], ".0f"),
    "dog_overhead": lambda: format(recorded.load("bench_dog")["overhead_median"], ".2f"),
}
FIGURES: dict[str, Callable[[], str]] = {"bodies": bodies, "paper_pet_criteria": paper_pet_criteria,
                                         "policies": policies, "paper_pet": paper_pet,
                                         "benchmarks": benchmarks}
MEASURES: dict[str, Callable[[], dict[str, Any]]] = {"policies": measure_policies,
                                                     "paper_pet": measure_paper_pet,
                                                     "commands": measure_commands}


def measure(name: str) -> None:
    """Measures ``name`` again and records it: a benchmark by running its script."""
    if name in BENCHMARKS:
        cmd = [sys.executable, str(SCRIPTS / f"{name}.py"), "--record"]
        print("measuring:", " ".join(cmd), flush=True)
        if subprocess.run(cmd, cwd=ROOT, check=False).returncode:
            raise SystemExit(f"readme_figures: {name} failed; nothing recorded for it")
    else:
        recorded.record(name, MEASURES[name]())


def rewritten(text: str) -> str:
    """``text`` with every figure block and every inline value made anew."""
    def filler(makers: dict[str, Callable[[], str]], kind: str,
               end: str) -> Callable[[re.Match[str]], str]:
        def fill(m: re.Match[str]) -> str:
            name = m.group(2)
            if name not in makers:
                raise SystemExit(f"readme_figures: README.md names an unknown {kind} {name!r}; "
                                 f"{kind}s: {sorted(makers)}")
            return f"{m.group(1)}{makers[name]()}{end}{m.group(3)}"
        return fill

    block, value = filler(FIGURES, "figure", "\n"), filler(VALUES, "value", "")
    return VALUE.sub(value, BLOCK.sub(block, text))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--measure", nargs="+", default=[], choices=sorted({*MEASURES, *BENCHMARKS}),
                    metavar="NAME", help="measure these figures again (minutes) and record them "
                    f"in docs/figures.json: {', '.join(sorted({*MEASURES, *BENCHMARKS}))}")
    ap.add_argument("--check", action="store_true", help="exit 1 if the README is stale")
    args = ap.parse_args()
    if args.measure and args.check:
        ap.error("--check changes nothing; --measure records new figures: give one of them")
    for name in args.measure:
        measure(name)
    text = README.read_text()
    new = rewritten(text)
    if args.check:
        if new != text:
            print("README.md's figures are not what scripts/readme_figures.py writes: run it",
                  file=sys.stderr)
            return 1
        return 0
    if new != text:
        recorded.write_atomic(README, new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
