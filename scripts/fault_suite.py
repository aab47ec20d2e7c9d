"""Every named fault on a few seeds: each run must survive or fail cleanly, never anything else.

For each fault (``embodied-pet run --fault NAME@TICK``, video and recording on, as a user runs it)
and seed, it prints whether the run

- **survived**: exit 0, hunger stayed below 1, every artefact is there and not empty; or
- **failed cleanly**: exit 3, one line on stderr, nothing left behind (no run folder, no
  temporary folder, no lock);
- or **BROKE**: anything else (a traceback, debris, a lost artefact), which the suite exits 1 on.

Usage: python scripts/fault_suite.py [--seeds 0-2] [--ticks 300] [--at 100] [--no-video]
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

from embodied_pet.bodies.arena.faults import FAULTS
from embodied_pet.validate import parse_seeds

ARTEFACTS = ("episode.csv", "trace.jsonl", "config.json", "fig4_needs.png", "fig5_occurrences.png",
             "model.xml")
MEDIA = ("video.mp4", "poster.png", "recording.rrd")


def verdict(out: Path, code: int, stderr: str, media: bool) -> tuple[str, str]:
    """(verdict, why) of one run."""
    lines = stderr.strip().splitlines()
    debris = [p.name for p in out.parent.iterdir() if p.name.startswith(".")]
    if code == 0:
        missing = [a for a in ARTEFACTS + (MEDIA if media else ())
                   if not (out / a).is_file() or (out / a).stat().st_size == 0]
        if "episode.csv" in missing:
            return "BROKE", f"no episode.csv; missing {missing}, debris {debris}"
        with open(out / "episode.csv", newline="") as f:
            hunger = max(float(r["hunger"]) for r in csv.DictReader(f))
        if missing or hunger >= 1.0 or debris:
            return "BROKE", f"missing {missing}, hunger max {hunger:.2f}, debris {debris}"
        return "survived", f"hunger max {hunger:.2f}"
    if code == 3 and len(lines) == 1 and not out.exists() and not debris:
        return "failed cleanly", lines[0].split(": ", 2)[-1][:70]
    return "BROKE", f"exit {code}, {len(lines)} stderr lines, debris {debris}: {stderr[-200:]}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-2", help="seeds, e.g. 0-2 or 0,5,9")
    ap.add_argument("--ticks", type=int, default=300)
    ap.add_argument("--at", type=int, default=100, help="the tick the fault strikes")
    ap.add_argument("--no-video", action="store_true")
    args = ap.parse_args()
    broke = 0
    print(f"{'fault':12s} {'seed':>4s}  {'verdict':15s} detail")
    for fault in FAULTS:
        for seed in parse_seeds(args.seeds):
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp) / "run"
                cmd = [sys.executable, "-m", "embodied_pet", "run", "--fault",
                       f"{fault}@{args.at}", "--ticks", str(args.ticks), "--seed", str(seed),
                       "--out", str(out), "--quiet"] + (["--no-video", "--no-rerun"]
                                                        if args.no_video else [])
                res = subprocess.run(cmd, capture_output=True, text=True, check=False)
                what, why = verdict(out, res.returncode, res.stderr, not args.no_video)
            broke += what == "BROKE"
            print(f"{fault:12s} {seed:4d}  {what:15s} {why}")
    print("every fault survived or failed cleanly" if not broke else f"{broke} runs BROKE")
    sys.exit(1 if broke else 0)


if __name__ == "__main__":
    main()
