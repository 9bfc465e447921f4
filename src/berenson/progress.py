"""Progress bars for long runs: one helper, rich on standard error, nothing when not wanted.

The bar is drawn only when ``enabled`` and standard error is a terminal (a log file or a
pipe gets no control characters), and it disappears when done.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

T = TypeVar("T")


class Bar:
    """What :func:`progress_bar` yields: ``advance(n)`` or ``update(completed)``."""

    def __init__(self, advance: Callable[[float], None], update: Callable[[float], None]) -> None:
        self.advance = advance
        self.update = update


@contextlib.contextmanager
def progress_bar(
    total: float | None,
    description: str,
    *,
    enabled: bool = True,
    completed: float = 0,
    unit: str | None = None,
) -> Iterator[Bar]:
    """A progress bar on standard error for ``total`` steps (``unit``: e.g. ``"s"`` shows
    ``12/180 s`` instead of a count). Yields a :class:`Bar`; a no-op one when not shown."""
    from rich.console import Console

    console = Console(stderr=True)
    if not enabled or not console.is_terminal:
        yield Bar(lambda n=1: None, lambda c: None)
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    count = (
        TextColumn(f"{{task.completed:.0f}}/{{task.total:.0f}} {unit}")
        if unit
        else MofNCompleteColumn()
    )
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        count,
        TimeRemainingColumn(),
        console=console,
        transient=True,
    ) as prog:
        task = prog.add_task(description, total=total, completed=completed)
        yield Bar(lambda n=1: prog.advance(task, n), lambda c: prog.update(task, completed=c))


def track(
    items: Iterable[T], description: str, *, total: int | None = None, enabled: bool = True
) -> Iterator[T]:
    """Iterate over ``items`` with a progress bar on stderr (nothing when not ``enabled``)."""
    if total is None and hasattr(items, "__len__"):
        total = len(items)  # type: ignore[arg-type]
    with progress_bar(total, description, enabled=enabled) as bar:
        for item in items:
            yield item
            bar.advance(1)
