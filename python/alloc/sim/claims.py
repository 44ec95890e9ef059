"""The WCA paper's six simulated flight claims (Section VII-A, VII-B), each a predicate on
the `SimResult`s of the runs it needs.

A claim reads the runs of one point of parameter space: `runs[key, allocator]`, `key` one
of `RUNS` (a scenario and the overrides that make it), `allocator` `"cca"` and the
*subject*, `"wca"` for the paper's claim or `"clamped-cca"` for the ablation (CCA behind
WCA's thrust clamp and yaw limit) flown in WCA's place. Each returns a `Verdict`: whether
the claim holds and a margin (> 0 where it holds, in the claim's own units, for plots).

Definitions (the paper's words, then how we read them):

1. wind (VII-A1, Figs. 22–23): "the z-position error is reduced by a factor 100" —
   CCA's altitude RMSE at least 10^1.5 ≈ 32 times the subject's (within half a decade of
   100); margin log10(ratio) − 1.5.
2. yaw-gains (VII-A2, Figs. 25–28): CCA's altitude error "increases when the yaw P or
   yaw-rate P gains increase", while WCA's is "almost insensitive to the tuning ... equal
   in all tuning cases to the performance obtained with CCA in the slow tuning case" —
   CCA's altitude RMSE rises slow < tuned ≤ detuned (a crash the largest), and the
   subject's in every set is at most twice CCA's slow-set RMSE plus 1 mm; margin
   log10((2 CCA slow + 1 mm) / subject's largest) (−∞ if CCA does not rise).
3. yaw-tracking (VII-A2, Fig. 29): "yaw-angle tracking is worse with WCA than with CCA" —
   the subject's yaw RMSE above CCA's for every gain set both fly without crashing (and at
   least one); margin the least log10(subject / CCA).
4. payload (VII-A3, Fig. 30): "the CCA altitude-tracking error is between 2 to 17 times
   the error of WCA ... decreases until a mass of 3.4 kg" — CCA/subject altitude RMSE ≥ 2
   at every mass, and CCA's smallest at 3.4 kg; margin log10(smallest other CCA RMSE /
   CCA RMSE at 3.4 kg) (the minimum's depth; −∞ where a ratio is below 2).
5. failures, subject (VII-B, Fig. 33): the subject "can be stabilized if either one or two
   opposite motors fail" and not with motors 1+3 — it survives `failure-1` and
   `failure-1-4` and crashes in `failure-1-3`; margin: cases as the paper minus 3.
6. failures, CCA (VII-B, Fig. 32): "with CCA, it is not possible to handle any of the
   failures" — CCA crashes in all three; margin: cases as the paper minus 3. The subject
   is not involved: the ablation column repeats the claim.

A crashed run's altitude RMSE counts as infinite (the run stopped; its error would grow).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from alloc.sim.scenarios import SimResult

#: The runs of one point: key -> (scenario, overrides). `payload-2.8` is the `yaw-tuned`
#: run (the same settings), so it is not flown twice.
RUNS: dict[str, tuple[str, dict[str, Any]]] = {
    "wind": ("wind", {}),
    "yaw-slow": ("yaw-tuned", {"yaw_gains": "slow"}),
    "yaw-tuned": ("yaw-tuned", {}),
    "yaw-detuned": ("yaw-tuned", {"yaw_gains": "detuned"}),
    "payload-3.2": ("yaw-tuned", {"mass": 3.2}),
    "payload-3.4": ("yaw-tuned", {"mass": 3.4}),
    "payload-3.6": ("yaw-tuned", {"mass": 3.6}),
    "failure-1": ("failure-1", {}),
    "failure-1-4": ("failure-1", {"failures": (1, 4)}),
    "failure-1-3": ("failure-1", {"failures": (1, 3)}),
}
GAIN_KEYS = ("yaw-slow", "yaw-tuned", "yaw-detuned")
PAYLOAD_KEYS = ("yaw-tuned", "payload-3.2", "payload-3.4", "payload-3.6")
PAYLOAD_MASSES = (2.8, 3.2, 3.4, 3.6)
FAILURE_KEYS = ("failure-1", "failure-1-4", "failure-1-3")
#: Where the paper says each allocator survives.
PAPER_SURVIVES = {
    "wca": (True, True, False),
    "cca": (False, False, False),
}
WIND_FACTOR = 10**1.5
#: Altitude RMSE (m) below which two runs are alike whatever their ratio.
GAIN_FLOOR = 1e-3

Runs = Mapping[tuple[str, str], SimResult]


@dataclass(frozen=True)
class Verdict:
    holds: bool
    margin: float


@dataclass(frozen=True)
class Claim:
    name: str
    paper: str
    keys: tuple[str, ...]
    judge: Callable[[Runs, str], Verdict]
    #: The subject's edge over CCA in the claim's quantity (log10 of a ratio, or a count),
    #: to say how much of WCA's the ablation keeps; None for claim 6 (CCA's alone).
    advantage: Callable[[Runs, str], float] | None = None


def altitude(r: SimResult) -> float:
    return math.inf if r.metrics["crashed"] else float(r.metrics["altitude_rmse"])


def _log_ratio(a: float, b: float) -> float:
    if a == b:
        return 0.0
    if b == 0 or math.isinf(a):
        return math.inf
    if a == 0 or math.isinf(b):
        return -math.inf
    return math.log10(a / b)


def wind(runs: Runs, subject: str) -> Verdict:
    margin = _log_ratio(altitude(runs["wind", "cca"]), altitude(runs["wind", subject]))
    margin -= math.log10(WIND_FACTOR)
    return Verdict(margin >= 0, margin)


def yaw_gains(runs: Runs, subject: str) -> Verdict:
    cca = [altitude(runs[k, "cca"]) for k in GAIN_KEYS]
    ours = [altitude(runs[k, subject]) for k in GAIN_KEYS]
    # A crash counts as the largest error, so crashing with the tuned and detuned sets rises.
    rises = cca[0] < cca[1] <= cca[2]
    if not rises:
        return Verdict(False, -math.inf)
    margin = _log_ratio(2.0 * cca[0] + GAIN_FLOOR, max(ours))
    return Verdict(margin >= 0, margin)


def yaw_tracking(runs: Runs, subject: str) -> Verdict:
    flown = [
        k
        for k in GAIN_KEYS
        if not runs[k, "cca"].metrics["crashed"] and not runs[k, subject].metrics["crashed"]
    ]
    if not flown:
        return Verdict(False, -math.inf)
    margin = min(
        _log_ratio(runs[k, subject].metrics["yaw_rmse"], runs[k, "cca"].metrics["yaw_rmse"])
        for k in flown
    )
    return Verdict(margin > 0, margin)


def payload(runs: Runs, subject: str) -> Verdict:
    cca = [altitude(runs[k, "cca"]) for k in PAYLOAD_KEYS]
    ours = [altitude(runs[k, subject]) for k in PAYLOAD_KEYS]
    if any(_log_ratio(c, s) < math.log10(2.0) for c, s in zip(cca, ours)):
        return Verdict(False, -math.inf)
    at = PAYLOAD_MASSES.index(3.4)
    others = min(c for i, c in enumerate(cca) if i != at)
    margin = _log_ratio(others, cca[at])
    return Verdict(margin > 0, margin)


def altitude_advantage(keys: tuple[str, ...]) -> Callable[[Runs, str], float]:
    """The least log10(CCA / subject altitude RMSE) over the runs `keys`."""

    def advantage(runs: Runs, subject: str) -> float:
        return min(_log_ratio(altitude(runs[k, "cca"]), altitude(runs[k, subject])) for k in keys)

    return advantage


def yaw_disadvantage(runs: Runs, subject: str) -> float:
    """The mean log10(subject / CCA yaw RMSE) over the gain sets both fly."""
    logs = [
        _log_ratio(runs[k, subject].metrics["yaw_rmse"], runs[k, "cca"].metrics["yaw_rmse"])
        for k in GAIN_KEYS
        if not runs[k, "cca"].metrics["crashed"] and not runs[k, subject].metrics["crashed"]
    ]
    return sum(logs) / len(logs) if logs else math.nan


def survivals_over_cca(runs: Runs, subject: str) -> float:
    """Failure cases the subject survives, less those CCA survives."""
    return float(
        sum(
            (not runs[k, subject].metrics["crashed"]) - (not runs[k, "cca"].metrics["crashed"])
            for k in FAILURE_KEYS
        )
    )


def _failures(runs: Runs, allocator: str, paper: tuple[bool, ...]) -> Verdict:
    survives = [not runs[k, allocator].metrics["crashed"] for k in FAILURE_KEYS]
    agree = sum(s == p for s, p in zip(survives, paper))
    return Verdict(agree == len(paper), float(agree - len(paper)))


def failures_subject(runs: Runs, subject: str) -> Verdict:
    return _failures(runs, subject, PAPER_SURVIVES["wca"])


def failures_cca(runs: Runs, subject: str) -> Verdict:
    return _failures(runs, "cca", PAPER_SURVIVES["cca"])


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "wind",
        "VII-A1: in wind, altitude error ~100× smaller with WCA",
        ("wind",),
        wind,
        altitude_advantage(("wind",)),
    ),
    Claim(
        "yaw-gains",
        "VII-A2: WCA's altitude error insensitive to the yaw gains, CCA's grows with them",
        GAIN_KEYS,
        yaw_gains,
        altitude_advantage(("yaw-detuned",)),
    ),
    Claim(
        "yaw-tracking",
        "VII-A2: yaw tracking worse with WCA (5 % reserve) than with CCA",
        GAIN_KEYS,
        yaw_tracking,
        yaw_disadvantage,
    ),
    Claim(
        "payload",
        "VII-A3: CCA's altitude error 2–17× WCA's over 2.8–3.6 kg, smallest at 3.4 kg",
        PAYLOAD_KEYS,
        payload,
        altitude_advantage(PAYLOAD_KEYS),
    ),
    Claim(
        "failures-wca",
        "VII-B: WCA survives motor 1 and motors 1+4 out, not 1+3",
        FAILURE_KEYS,
        failures_subject,
        survivals_over_cca,
    ),
    Claim(
        "failures-cca",
        "VII-B: CCA survives none of the three failures",
        FAILURE_KEYS,
        failures_cca,
    ),
)
