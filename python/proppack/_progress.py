"""Progress bars for ``simulate(progress=True)``: tqdm when installed, else a plain one."""

from __future__ import annotations

import sys
import time
from typing import Any, Callable, Optional, TextIO, Tuple

ProgressCallback = Callable[[int, int], Any]


class _Line:
    """A one-line display on stderr, redrawn at most ten times a second."""

    def __init__(self, stream: Optional[TextIO] = None) -> None:
        self._stream = stream if stream is not None else sys.stderr
        self._start = time.monotonic()
        self._last_draw = -1.0
        self._drawn = False

    def _due(self, final: bool = False) -> Optional[float]:
        """Seconds since the start if a redraw is due now, else None."""
        now = time.monotonic()
        if now - self._last_draw < 0.1 and not final:
            return None
        self._last_draw = now
        return max(now - self._start, 1e-9)

    def _draw(self, text: str) -> None:
        self._stream.write("\r" + text)
        self._stream.flush()
        self._drawn = True

    def close(self) -> None:
        if self._drawn:
            self._stream.write("\n")
            self._stream.flush()


class _PlainBar(_Line):
    """A bar of spheres placed against the estimated total."""

    def __call__(self, placed: int, total: int) -> None:
        elapsed = self._due(final=placed >= total)
        if elapsed is None:
            return
        fraction = min(placed / total, 1.0) if total > 0 else 1.0
        filled = int(round(30 * fraction))
        bar = "#" * filled + "-" * (30 - filled)
        self._draw(f"proppack [{bar}] {placed:,}/~{total:,} spheres {100 * fraction:3.0f}% {placed / elapsed:,.0f}/s")


class FlowBar(_Line):
    """The flow solver's line: steps, the residual against the tolerance, and the time left.

    The time left comes from the step at which the residual's trend reaches
    the tolerance (``expected_steps``, from the solver); until the residual
    falls steadily there is none. A second run (``richardson=True``)
    starts a new count.
    """

    def __init__(self) -> None:
        super().__init__()
        self._run_start = self._start
        self._last_step = -1

    def __call__(
        self, step: int, max_steps: int, residual: float, tolerance: float, expected_steps: Optional[int] = None
    ) -> None:
        if step < self._last_step:
            self._run_start = time.monotonic()  # the next run of a pair
        self._last_step = step
        if self._due() is None:
            return
        elapsed = max(time.monotonic() - self._run_start, 1e-9)
        rate = step / elapsed
        if expected_steps is not None and rate > 0:
            left = f"about {max(expected_steps - step, 0) / rate:,.0f} s left (step ~{expected_steps:,})"
        else:
            left = f"no estimate yet (at most {max_steps:,} steps)"
        self._draw(
            f"proppack flow: step {step:,}, residual {residual:.2e} (tolerance {tolerance:.0e}),"
            f" {rate:,.0f} steps/s, {left}   "
        )


class StressBar(_Line):
    """The compaction line: the face stress against its target."""

    def __init__(self, unit: str, target: float) -> None:
        super().__init__()
        self._unit = unit
        self._target = target

    def __call__(self, stress: float, target: float) -> None:
        elapsed = self._due()
        if elapsed is None:
            return
        self._draw(
            f"proppack compact: face stress {stress:,.0f} of {target:,.0f} {self._unit} "
            f"({100 * stress / target:5.1f}%), {elapsed:,.0f} s   "
        )


class _TqdmBar:
    """Adapts a tqdm bar to the ``(placed, estimated_total)`` callback."""

    def __init__(self, tqdm: Any) -> None:
        self._bar = tqdm(total=0, unit=" spheres", unit_scale=True, desc="proppack", leave=True)
        self._placed = 0

    def __call__(self, placed: int, total: int) -> None:
        if total != self._bar.total:
            self._bar.total = total
            self._bar.refresh()
        self._bar.update(placed - self._placed)
        self._placed = placed

    def close(self) -> None:
        self._bar.close()


def interactive() -> bool:
    """Whether stderr is a terminal (where progress is shown by default)."""
    isatty = getattr(sys.stderr, "isatty", None)
    return bool(isatty and isatty())


def resolve(progress: Any, make: Callable[[], Any]) -> Tuple[Optional[Callable[..., Any]], Any]:
    """The callback for a ``progress`` argument, and the bar to close (or None).

    ``True`` makes a bar with ``make()``; ``None`` (the default of every long
    call) makes one when stderr is a terminal and none otherwise; ``False``
    means no callback; a callable is used as it is; anything else is a
    TypeError.
    """
    if progress is None:
        progress = interactive()
    if progress is True:
        bar = make()
        return bar, bar
    if progress is False:
        return None, None
    if callable(progress):
        return progress, None
    raise TypeError(f"progress must be a bool or a callable, not {type(progress).__name__}")


def resolve_stage_progress(
    progress: Any, what: str, unit: str, target: float
) -> Tuple[Callable[[float], Any], Callable[[], None]]:
    """``report(value)`` for a run driven to ``target``, and ``close()``.

    ``True`` draws a :class:`StressBar` on stderr (``None``: when stderr is
    a terminal); a callable is called as ``progress(value, target)``;
    ``False`` reports nothing.
    """
    del what  # one kind of stage so far: the stress of a compaction
    callback, bar = resolve(progress, lambda: StressBar(unit, target))

    def report(value: float) -> None:
        if callback is not None:
            callback(value, target)

    def close() -> None:
        if bar is not None:
            bar.close()

    return report, close


def make_bar() -> Any:
    """A progress callback with a ``close()`` method: tqdm if installed, else plain."""
    try:
        from tqdm.auto import tqdm  # type: ignore[import-untyped,import-not-found,unused-ignore]
    except ImportError:
        return _PlainBar()
    return _TqdmBar(tqdm)
