"""Tally the corpus: `python -m tests.corpus [NAME-SUBSTRING ...]` prints each case's line."""

from __future__ import annotations

import os
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from tests.corpus.cases import CASES
from tests.corpus.runner import run_case
from tests.corpus.workspace import build_base


def tally(patterns: list[str]) -> int:
    """Run the cases whose names hold one of `patterns` (all without), print, count."""
    chosen = [c for c in CASES if not patterns or any(p in c.name for p in patterns)]
    with tempfile.TemporaryDirectory() as scratch:
        base = build_base(Path(scratch) / "base")
        passed: Counter[int] = Counter()
        total: Counter[int] = Counter()
        for index, case in enumerate(chosen):
            start = time.perf_counter()
            outcome = run_case(case, base, Path(scratch) / f"case{index}")
            problems = outcome.problems(case)
            total[case.klass] += 1
            passed[case.klass] += not problems
            line = outcome.stderr.strip().splitlines()[-1:] or [""]
            mark = "ok  " if not problems else "FAIL"
            took = time.perf_counter() - start
            print(f"{mark} [{case.klass}] {case.name} ({took:.1f} s): {line[0][:220]}")
            for problem in problems:
                print(f"       {problem}")
            if outcome.crash and os.environ.get("CORPUS_TRACEBACKS"):
                print(outcome.crash)
    print(f"\n{sum(passed.values())} of {sum(total.values())} cases keep the promise")
    for klass in sorted(total):
        print(f"  class {klass}: {passed[klass]} of {total[klass]}")
    return 0 if passed == total else 1


if __name__ == "__main__":
    sys.exit(tally(sys.argv[1:]))
