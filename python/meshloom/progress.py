"""Progress bars for long C++ calls.

C++ calls report ``(fraction, stage)`` through a callback; these helpers turn that into a tqdm bar
on stderr. Ctrl-C reaches the C++ code through the same callback and stops it cleanly.
"""
from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Callable, Iterator, Optional, Union

ProgressArg = Union[None, bool, Callable[[float, str], None]]

# Work above this many points shows a bar by default (when stderr is a terminal).
AUTO_THRESHOLD = 2_000_000


def prepare(progress: ProgressArg) -> None:
    """Load what the bars of ``progress`` need (tqdm and its write lock) now, ahead of a timed
    region: in a fresh process they took 30-95 ms and 10 ms, more than the NACA 0012 C-grid
    (350 x 100, 17 ms) whose seconds they were counted in. Only for ``True``: the default (None)
    shows bars for work of AUTO_THRESHOLD points and more, which outlasts the import."""
    if progress is True:
        from tqdm import tqdm

        tqdm.get_lock()


@contextmanager
def progress_callback(progress: ProgressArg, size: int = 0) -> Iterator[Optional[Callable[[float, str], None]]]:
    """Yields the callback to hand to ``_core``: the user's own callable, a tqdm bar (``True``, or
    ``None`` for work of at least AUTO_THRESHOLD points on a terminal), or ``None`` (no reporting;
    Ctrl-C still works)."""
    if callable(progress):
        yield progress
        return
    show = progress is True or (progress is None and size >= AUTO_THRESHOLD and sys.stderr.isatty())
    if not show:
        yield None
        return
    from tqdm import tqdm

    # disable=None: tqdm stays quiet when stderr is not a terminal (logs, CI).
    bar = tqdm(total=1000, unit="‰", leave=False, dynamic_ncols=True, file=sys.stderr, disable=None)

    def update(fraction: float, stage: str) -> None:
        bar.set_description(stage, refresh=False)
        bar.n = int(round(1000 * fraction))
        bar.refresh()

    try:
        yield update
    finally:
        bar.close()
