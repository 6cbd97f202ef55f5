"""The corpus of broken inputs (issue 14): each case keeps the command line's promise.

One line ``exobench: error: ...`` naming the culprit, exit code 2, no traceback, nothing
written and nothing deleted; or, for the inputs that are valid after all, a run that completes
with at most one-line warnings. `python -m tests.corpus` prints the same cases as a tally.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.corpus.cases import CASES, Case
from tests.corpus.runner import run_case
from tests.corpus.workspace import build_base


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_base(tmp_path_factory.mktemp("corpus") / "base")


def test_the_corpus_covers_every_class_of_the_issue() -> None:
    by_class = {klass: [c for c in CASES if c.klass == klass] for klass in range(1, 8)}
    assert all(len(cases) >= 10 for cases in by_class.values()), {
        k: len(v) for k, v in by_class.items()
    }
    assert len({c.name for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_broken_input_keeps_the_promise(case: Case, base: Path, tmp_path: Path) -> None:
    outcome = run_case(case, base, tmp_path / "case")
    assert not outcome.problems(case), (outcome.problems(case), outcome.stderr, outcome.crash)
