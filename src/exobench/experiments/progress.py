"""Progress shown on long runs (rich, on stderr), silent when disabled."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn


@contextmanager
def progress_bar(label: str, total: int, enabled: bool = True) -> Iterator[Callable[[], None]]:
    """A progress bar over ``total`` steps.

    Args:
        label: Shown before the bar.
        total: Number of steps.
        enabled: Show it at all.

    Yields:
        A function to call once per step.
    """
    if not enabled:
        yield lambda: None
        return
    console = Console(stderr=True)
    columns = (TextColumn(label), BarColumn(), TextColumn("{task.percentage:>3.0f}%"))
    with Progress(*columns, TimeRemainingColumn(), console=console, transient=True) as progress:
        task = progress.add_task(label, total=total)
        count = 0

        def advance() -> None:
            nonlocal count
            count += 1
            # Redrawing every control step would cost more than the step itself.
            if count % 50 == 0 or count == total:
                progress.update(task, completed=count)

        yield advance
