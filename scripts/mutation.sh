#!/usr/bin/env bash
# Mutation testing of the framework (not part of CI): the kill rate of a seeded sample of mutants.
#
# The files to mutate and the test subset are configured in ONE place, pyproject.toml's
# [tool.mutmut] (only_mutate, pytest_add_cli_args_test_selection). Steps:
#   1. generate every mutant of those files into mutants/ (a fresh copy each run);
#   2. draw a seeded sample (SAMPLE mutants, at least PER_FILE of each file);
#   3. `mutmut run` the sample (each mutant against the tests mutmut finds calling its function);
#   4. re-run every mutant mutmut did not kill against the whole subset: mutmut's per-function
#      selection misses tests that share a session-scoped fixture (grid_episode) and code
#      reached only through a subprocess;
#   5. print the kill rate per file and overall, and the survivors.
# The same SEED on the same sources and tests prints the same figures.
#
# Usage: scripts/mutation.sh            (SEED=12 SAMPLE=150 PER_FILE=8 JOBS=1 by default)
#        SEED=3 SAMPLE=400 JOBS=2 scripts/mutation.sh
#        SAMPLE=0 scripts/mutation.sh   (every mutant: about 20 minutes here)
#        NAMES=old-report.txt scripts/mutation.sh   (only the mutants named in a file)
# Needs mutmut 3.10: pip install -e ".[mutation]"
set -euo pipefail
cd "$(dirname "$0")/.."

SEED=${SEED:-12}
SAMPLE=${SAMPLE:-150}
PER_FILE=${PER_FILE:-8}
JOBS=${JOBS:-1}  # mutmut workers; the machine has 2 cores shared with others

version=$(python -c "import importlib.metadata as m; print(m.version('mutmut'))" 2>/dev/null || true)
case "$version" in
  3.10.*) ;;
  *) echo "scripts/mutation.sh needs mutmut 3.10 (found: ${version:-none}); pip install -e '.[mutation]'" >&2
     exit 2 ;;
esac

start=$(date +%s)
rm -rf mutants
echo "== generating mutants"
python scripts/mutation.py generate | tail -1
if [ -n "${NAMES:-}" ]; then  # re-check a list of mutant names (e.g. an earlier run's survivors)
  grep -o 'embodied_pet\.[^ ]*__mutmut_[0-9]*' "$NAMES" > mutants/sample.txt
  echo "== checking the $(wc -l < mutants/sample.txt) mutants named in $NAMES"
else
  python scripts/mutation.py sample --seed "$SEED" --size "$SAMPLE" --per-file "$PER_FILE" \
    > mutants/sample.txt
  echo "== sample: $(wc -l < mutants/sample.txt) mutants (seed $SEED)"
fi

echo "== mutmut run"
# mutmut exits non-zero only when the clean or forced-fail run fails: then stop
xargs -a mutants/sample.txt mutmut run --max-children "$JOBS" > mutants/mutmut-run.log 2>&1 || {
  tail -40 mutants/mutmut-run.log >&2
  exit 1
}

echo "== confirming survivors against the whole subset"
python scripts/mutation.py confirm mutants/sample.txt
python scripts/mutation.py report mutants/sample.txt | tee mutants/report.txt
echo "== took $(( $(date +%s) - start )) s"
