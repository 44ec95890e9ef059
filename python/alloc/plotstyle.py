"""One look for every figure the package draws (`reproduce`, `demo`, `bench`, examples).

- one colour per allocator, the same in every figure (`colour`, `label`); components of a
  vector (north/east/down, x/y/z) are told apart by line style, rotors by `ROTOR_COLOURS`;
- no axis offsets or multipliers (`finish`): a tick reads as the value it shows;
- lengths in the unit of their scale (`length_unit`: mm below half a metre);
- events (failure, gust, yaw step, wind change) drawn the same way everywhere (`mark`);
- attainable sets with equal aspect (`equal_aspect`).

Only matplotlib objects are made here; saving is the caller's.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Any

import numpy as np

#: Allocator name -> (label in legends, colour). Keys are the names the simulator and the
#: command line use; `canonical` maps class names (`PseudoInverse`, `TiltRelaxed`) onto
#: them. The tilt and multirotor pseudo-inverses are one law on two vehicles: one colour.
ALLOCATORS: dict[str, tuple[str, str]] = {
    "wca": ("WCA", "#0072B2"),
    "cca": ("CCA", "#D55E00"),
    "proposed": ("proposed", "#009E73"),
    "relaxed": ("relaxed", "#CC79A7"),
    "pseudo-inverse": ("pseudo-inverse", "#E69F00"),
    "sequential-desaturation": ("sequential desaturation", "#56B4E9"),
    "priority-mixer": ("priority mixer", "#8C564B"),
    "wls": ("WLS", "#9467BD"),
    "prioritized": ("prioritized", "#BCBD22"),
    "clamped-cca": ("clamped CCA", "#882255"),
}
#: Lines that belong to no allocator: references, limits, baselines, differences.
REFERENCE = "#000000"
LIMIT = "#555555"
BASELINE = "#7F7F7F"
#: Vector components (north/east/down or x/y/z, in that order) by line style.
COMPONENT_STYLES = ("-", "--", ":")
#: Six rotors, distinct from each other (Dark2, colour-blind safe in pairs).
ROTOR_COLOURS = ("#1B9E77", "#D95F02", "#7570B3", "#E7298A", "#66A61E", "#A6761D")
#: Event kinds: colour and line style of their marker; `gust` is a shaded span.
EVENTS = {
    "failure": ("#B2182B", "-"),
    "gust": ("#4393C3", "-"),
    "yaw step": ("#999999", ":"),
    "wind change": ("#4393C3", "--"),
    "crash": ("#B2182B", "x"),
}
_CLASS_NAMES = {"tiltallocator": "proposed", "tiltrelaxed": "relaxed"}


def canonical(name: str) -> str:
    """`"PseudoInverse"`, `"TiltPseudoInverse"`, `"pseudo_inverse"` -> `"pseudo-inverse"`."""
    kebab = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "-", name).lower().replace("_", "-")
    kebab = kebab.replace(" ", "-")
    if kebab.replace("-", "") in _CLASS_NAMES:
        return _CLASS_NAMES[kebab.replace("-", "")]
    if kebab.startswith("tilt-") and kebab[5:] in ALLOCATORS:
        return kebab[5:]
    if kebab not in ALLOCATORS:
        raise KeyError(f"no style for allocator {name!r}; known: {', '.join(ALLOCATORS)}")
    return kebab


def colour(name: str) -> str:
    return ALLOCATORS[canonical(name)][1]


def label(name: str) -> str:
    return ALLOCATORS[canonical(name)][0]


def length_unit(values: Iterable[Any]) -> tuple[float, str]:
    """(factor, unit) to plot lengths given in m: mm when every value is below 0.5 m."""
    finite = [np.max(np.abs(v)) for v in values if np.size(v)]
    largest = float(np.nanmax(finite)) if finite else 0.0
    return (1e3, "mm") if largest < 0.5 else (1.0, "m")


def mark(ax: Any, kind: str, start: float, end: float | None = None, text: str = "") -> None:
    """An event at `start` s (a span to `end` for a gust), labelled `text` in the legend.
    Its artist's gid is `event:<kind>`, so tests find it."""
    colour_, style = EVENTS[kind]
    text = text or kind
    if end is not None:
        artist = ax.axvspan(start, end, color=colour_, alpha=0.15, lw=0, label=text)
    else:
        artist = ax.axvline(start, color=colour_, ls=style, lw=1.0, label=text)
    artist.set_gid(f"event:{kind}")


def mark_crash(ax: Any, t: float, y: float) -> None:
    (artist,) = ax.plot([t], [y], "x", color=EVENTS["crash"][0], ms=9, mew=2, label="crash")
    artist.set_gid("event:crash")


def equal_aspect(ax: Any) -> None:
    ax.set_aspect("equal", adjustable="box")


def legend(ax: Any, **kwargs: Any) -> None:
    """A legend naming each labelled artist once (events repeat across lines)."""
    handles, labels = ax.get_legend_handles_labels()
    seen: dict[str, Any] = {}
    for h, t in zip(handles, labels):
        seen.setdefault(t, h)
    kwargs.setdefault("fontsize", 8)
    ax.legend(list(seen.values()), list(seen), **kwargs)


def no_offset(fig: Any) -> None:
    """No offset ("1e−5+9.9999") and no multiplier on any linear axis of `fig`."""
    from matplotlib.ticker import ScalarFormatter

    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            fmt = axis.get_major_formatter()
            if isinstance(fmt, ScalarFormatter):
                fmt.set_useOffset(False)
                fmt.set_scientific(False)


def finish(fig: Any, title: str) -> Any:
    """The figure's title (scenario and parameters), no offsets, a tight layout."""
    fig.suptitle(title, fontsize=11)
    no_offset(fig)
    fig.tight_layout()
    return fig


def pyplot() -> Any:
    """matplotlib's pyplot on the file-only Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
