"""Helper of scripts/mutation.sh: generate mutants, draw a seeded sample, confirm survivors, report.

Everything it mutates and every test it runs comes from ``[tool.mutmut]`` in pyproject.toml:
``only_mutate`` (the files) and ``pytest_add_cli_args_test_selection`` (the test subset).

Subcommands (run from the repository root, with mutmut 3.10 installed):

- ``generate``: write every mutant of the listed files into ``mutants/`` (no test runs).
- ``sample --seed S --size N``: print a seeded sample of mutant names, one a line. Every file gets
  ``min(its mutants, --per-file)`` mutants, the rest of the sample is shared out in proportion to
  the files' mutant counts; within a file the mutants are drawn from their sorted names.
  ``--size 0`` prints every mutant.
- ``confirm NAMES_FILE``: run every sampled mutant that mutmut did not kill against the whole test
  subset (mutmut's per-function test selection misses tests that share a session-scoped fixture,
  and code reached only through a subprocess); write ``mutants/confirmed.json``.
- ``report NAMES_FILE``: print the kill rate per file and overall, and the surviving mutants.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tomllib
from collections import defaultdict
from pathlib import Path

MUTANTS = Path("mutants")
CONFIRMED = MUTANTS / "confirmed.json"
KILLED = {"killed", "timeout", "caught by type check"}
EXIT_STATUS = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 2: "interrupted", 33: "no tests",
               34: "skipped", 36: "timeout", 37: "caught by type check", -24: "timeout",
               24: "timeout", 152: "timeout", 255: "timeout", -11: "segfault", -9: "segfault"}


def settings() -> dict:
    return tomllib.loads(Path("pyproject.toml").read_text())["tool"]["mutmut"]


def files() -> list[str]:
    return list(settings()["only_mutate"])


def subset() -> list[str]:
    return list(settings()["pytest_add_cli_args_test_selection"])


def meta(path: str) -> dict:
    return json.loads((MUTANTS / f"{path}.meta").read_text())


def generate() -> None:
    from mutmut.__main__ import (
        copy_also_copy_files,
        copy_src_dir,
        create_mutants,
        setup_source_paths,
    )
    from mutmut.configuration import config, get_mutants_dir
    from mutmut.mutation.trampoline import set_mutant_under_test

    set_mutant_under_test("mutant_generation")
    config()
    os.makedirs(get_mutants_dir(), exist_ok=True)
    copy_src_dir()
    copy_also_copy_files()
    setup_source_paths()
    create_mutants(1)
    counts = {f: len(meta(f)["exit_code_by_key"]) for f in files()}
    print(f"{sum(counts.values())} mutants: " + ", ".join(f"{Path(f).stem} {n}"
                                                          for f, n in counts.items()))


def sample(seed: int, size: int, per_file: int) -> list[str]:
    names = {f: sorted(meta(f)["exit_code_by_key"]) for f in files()}
    if size <= 0:  # every mutant
        return [n for f in files() for n in names[f]]
    quota = {f: min(len(n), per_file) for f, n in names.items()}
    left = size - sum(quota.values())
    spare = {f: len(n) - quota[f] for f, n in names.items()}
    total = sum(spare.values())
    if left > 0 and total > 0:
        share = {f: left * s / total for f, s in spare.items()}
        extra = {f: int(v) for f, v in share.items()}
        # largest remainder first, ties by file order, so the allocation is deterministic
        order = sorted(share, key=lambda f: -(share[f] - extra[f]))
        for f in order[: left - sum(extra.values())]:
            extra[f] += 1
        for f in quota:
            quota[f] += min(extra[f], spare[f])
    rng = random.Random(seed)
    chosen: list[str] = []
    for f in files():
        chosen += sorted(rng.sample(names[f], quota[f]))
    return chosen


def status_of(name: str, metas: dict[str, dict]) -> str:
    for data in metas.values():
        if name in data["exit_code_by_key"]:
            return EXIT_STATUS.get(data["exit_code_by_key"][name], "suspicious")
    raise KeyError(f"{name} is not a mutant of {files()}")


def confirm(names: list[str], timeout: int) -> None:
    metas = {f: meta(f) for f in files()}
    confirmed: dict[str, dict] = {}
    todo = [n for n in names if status_of(n, metas) not in KILLED]
    print(f"re-running {len(todo)} mutants that mutmut did not kill against {' '.join(subset())}")
    for i, name in enumerate(todo, 1):
        env = {**os.environ, "MUTANT_UNDER_TEST": name, "PYTHONDONTWRITEBYTECODE": "1"}
        cmd = ["timeout", str(timeout), sys.executable, "-m", "pytest", "-x", "-q",
               "-p", "no:cacheprovider", *subset()]
        rc = subprocess.run(cmd, cwd=MUTANTS, env=env, capture_output=True, text=True,
                            check=False).returncode
        verdict = "survived" if rc == 0 else "timeout" if rc == 124 else "killed"
        confirmed[name] = {"mutmut": status_of(name, metas), "subset": verdict, "rc": rc}
        print(f"  [{i}/{len(todo)}] {verdict:8} {name}", flush=True)
    CONFIRMED.write_text(json.dumps(confirmed, indent=1, ensure_ascii=False))


def report(names: list[str]) -> None:
    metas = {f: meta(f) for f in files()}
    confirmed = json.loads(CONFIRMED.read_text()) if CONFIRMED.exists() else {}
    per_file: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    survivors: list[str] = []
    owner = {n: f for f, d in metas.items() for n in d["exit_code_by_key"]}
    for name in names:
        f = owner[name]
        status = confirmed.get(name, {}).get("subset") or status_of(name, metas)
        killed = status in KILLED
        per_file[f][0] += killed
        per_file[f][1] += 1
        if not killed:
            survivors.append(name)
    width = max(len(f) for f in files())
    print(f"\n{'file':{width}}  killed / sampled  (mutants)")
    for f in files():
        k, n = per_file[f]
        rate = f"{100 * k / n:5.1f} %" if n else "    -  "
        print(f"{f:{width}}  {k:3d} / {n:3d}  {rate}  ({len(metas[f]['exit_code_by_key'])})")
    k = sum(v[0] for v in per_file.values())
    n = sum(v[1] for v in per_file.values())
    print(f"{'overall':{width}}  {k:3d} / {n:3d}  {100 * k / n:5.1f} %")
    print(f"\n{len(survivors)} surviving mutants (`mutmut show NAME` prints the change):")
    for name in survivors:
        print(f"  {name}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("generate")
    p = sub.add_parser("sample")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--size", type=int, required=True)
    p.add_argument("--per-file", type=int, default=8)
    p = sub.add_parser("confirm")
    p.add_argument("names")
    p.add_argument("--timeout", type=int, default=300)
    p = sub.add_parser("report")
    p.add_argument("names")
    args = parser.parse_args()
    if args.command == "generate":
        generate()
    elif args.command == "sample":
        print("\n".join(sample(args.seed, args.size, args.per_file)))
    else:
        names = Path(args.names).read_text().split()
        confirm(names, args.timeout) if args.command == "confirm" else report(names)


if __name__ == "__main__":
    main()
