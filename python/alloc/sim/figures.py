"""The figures of `python -m alloc reproduce`, one function per figure: each takes the
results of `report.run_all` (keyed `(scenario, allocator)`) and returns a matplotlib Figure
drawn with `alloc.plotstyle`, so a short run can be drawn and inspected by the tests."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np

import alloc
from alloc import plotstyle as ps
from alloc.sim.hexacopter import YAW_GAINS
from alloc.sim.scenarios import FAILURE_TIME, GUST, HEXA_SCENARIOS, SimResult

# The failure scenarios' default gust (the figures show default runs).
GUST_START = float(cast(float, GUST["gust_start"]))
GUST_END = GUST_START + float(cast(float, GUST["gust_duration"]))
GUST_VELOCITY = tuple(float(v) for v in cast("tuple[float, ...]", GUST["gust_velocity"]))

Results = dict[tuple[str, str], SimResult]
HEXA = ("cca", "wca")
TILT = ("proposed", "relaxed", "pseudo-inverse")
NED = ("north", "east", "down")
YAW_SETS = ("yaw-slow", "yaw-tuned", "yaw-detuned")
FAILURES = ("failure-1", "failure-1-4", "failure-1-3")


def _present(results: Results, scenario: str, allocators: Sequence[str]) -> list[str]:
    return [a for a in allocators if (scenario, a) in results]


def _yaw_steps(ax: Any, end: float) -> None:
    for t in np.arange(5.0, end, 5.0):
        ps.mark(ax, "yaw step", float(t), text="yaw step (±90°)")


def _crash(ax: Any, r: SimResult, y: np.ndarray) -> None:
    if r.metrics["crashed"] and len(y):
        ps.mark_crash(ax, float(r.time[-1]), float(y[-1]))


def wind(results: Results) -> Any:
    """Figs. 22–23: position errors of both allocators in the wind, and their difference."""
    plt = ps.pyplot()
    present = _present(results, "wind", HEXA)
    errors = {a: results["wind", a].position - results["wind", a].position_ref for a in present}
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    scale, unit = ps.length_unit(errors.values())
    for k, name in enumerate(NED):
        for a in present:
            r = results["wind", a]
            axes[k].plot(
                r.time,
                errors[a][:, k] * scale,
                color=ps.colour(a),
                ls="-" if a == "wca" else "--",
                label=ps.label(a),
            )
        axes[k].set_ylabel(f"{name} error [{unit}]")
    if len(present) == 2:
        cca, wca = (results["wind", a] for a in ("cca", "wca"))
        n = min(len(cca.time), len(wca.time))
        diff = errors["cca"][:n] - errors["wca"][:n]
        dscale, dunit = ps.length_unit([diff])
        for k, name in enumerate(NED):
            axes[3].plot(
                cca.time[:n],
                diff[:, k] * dscale,
                color=ps.REFERENCE,
                ls=ps.COMPONENT_STYLES[k],
                label=name,
            )
        axes[3].set_ylabel(f"CCA − WCA [{dunit}]")
        axes[3].set_title("difference of the two allocators' errors", fontsize=9)
    for ax in axes:
        ps.mark(ax, "wind change", 20.0, text="wind: 7 → 7.5 m/s, 0.5 → 0.4 Hz")
        ps.legend(ax, loc="upper right", ncol=3)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    return ps.finish(
        fig,
        "wind (eq. 50): hover at 10 m, 7 m/s at 0.5 Hz then 7.5 m/s at 0.4 Hz from 20 s;"
        " position error, NED",
    )


def yaw(results: Results) -> Any:
    """Figs. 24–29: altitude error and yaw of both allocators for each yaw gain set."""
    plt = ps.pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for row, g in enumerate(YAW_SETS):
        present = _present(results, g, HEXA)
        for a in present:
            r = results[g, a]
            alt = np.abs(r.position[:, 2] - r.position_ref[:, 2]) * 1e3
            alt[alt == 0] = np.nan  # exactly on the reference: no point on a log axis
            axes[row, 0].semilogy(r.time, alt, color=ps.colour(a), label=ps.label(a))
            _crash(axes[row, 0], r, alt)
            deg = np.degrees(r.attitude[:, 2])
            axes[row, 1].plot(r.time, deg, color=ps.colour(a), label=ps.label(a))
            _crash(axes[row, 1], r, deg)
        if present:
            r = results[g, present[0]]
            axes[row, 1].plot(
                r.time,
                np.degrees(r.attitude_ref[:, 2]),
                color=ps.REFERENCE,
                ls=":",
                label="reference",
            )
            end = max(results[g, a].time[-1] for a in present)
            for ax in axes[row]:
                _yaw_steps(ax, float(end))
        kp, kd = YAW_GAINS[g.split("-")[1]]
        axes[row, 0].set_title(f"{g}: yaw gains ({kp:g}, {kd:g})", fontsize=9)
        axes[row, 1].set_title(f"{g}: yaw gains ({kp:g}, {kd:g})", fontsize=9)
        axes[row, 0].set_ylabel("|altitude error| [mm]")
        axes[row, 1].set_ylabel("yaw [deg]")
        for ax in axes[row]:
            ps.legend(ax, loc="upper right", ncol=2)
            ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return ps.finish(
        fig,
        "yaw steps: ±90° every 5 s, hover at 10 m, 2.8 kg, three yaw gain sets (yaw, yaw rate);"
        " WCA yaw reserve 5 % of T_max",
    )


def altitude_rmse(results: Results) -> Any:
    """Figs. 26–30: altitude RMSE by yaw gain set and by payload, both allocators."""
    plt = ps.pyplot()
    payloads = tuple(s for s in HEXA_SCENARIOS if s.startswith("payload"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, group, xlabel in (
        (axes[0], YAW_SETS, "yaw gain set"),
        (axes[1], payloads, "total mass (tuned yaw gains)"),
    ):
        group = tuple(s for s in group if any((s, a) in results for a in HEXA))
        x = np.arange(len(group))
        for k, a in enumerate(HEXA):
            heights = [
                results[s, a].metrics["altitude_rmse"] * 1e3 if (s, a) in results else 0.0
                for s in group
            ]
            ax.bar(x + 0.4 * k, heights, 0.4, color=ps.colour(a), label=ps.label(a))
        names = [s.split("-", 1)[1] + (" kg" if s.startswith("payload") else "") for s in group]
        ax.set_xticks(x + 0.2, names)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("altitude RMSE [mm]")
        ax.set_yscale("log")
        ps.legend(ax)
        ax.grid(True, axis="y", alpha=0.3)
    return ps.finish(fig, "altitude RMSE, hover at 10 m with ±90° yaw steps every 5 s")


def failures(results: Results) -> Any:
    """Figs. 32–33: position errors after motor failures at 5 s, with the gust."""
    plt = ps.pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    for col, s in enumerate(FAILURES):
        rotors = "+".join(s.split("-")[1:])
        for row, a in enumerate(HEXA):
            ax = axes[row, col]
            if (s, a) not in results:
                continue
            r = results[s, a]
            err = r.position - r.position_ref
            for k, name in enumerate(NED):
                ax.plot(
                    r.time,
                    err[:, k],
                    color=ps.colour(a),
                    ls=ps.COMPONENT_STYLES[k],
                    label=f"{ps.label(a)} {name}",
                )
            _crash(ax, r, err[:, 2])
            ps.mark(ax, "failure", FAILURE_TIME, text=f"motor {rotors} stops ({FAILURE_TIME:g} s)")
            ps.mark(ax, "gust", GUST_START, GUST_END, text=f"gust {GUST_VELOCITY} m/s")
            what = (
                f"crashes at {r.metrics['crash_time']:.1f} s ({r.metrics['crash_reason']})"
                if r.metrics["crashed"]
                else "survives"
            )
            ax.set_title(f"{s}, {ps.label(a)}: {what}", fontsize=9)
            ax.set_ylabel("position error [m]")
            ps.legend(ax, loc="best", fontsize=7)
            ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return ps.finish(
        fig,
        f"motor failures at {FAILURE_TIME:g} s (unknown to the allocator), gust"
        f" {GUST_START:g}–{GUST_END:g} s; hover at 10 m, NED",
    )


def rotor_speeds(results: Results, scenario: str = "yaw-tuned") -> Any:
    """The six rotor speeds of both allocators against their limits."""
    plt = ps.pyplot()
    hexa = alloc.Hexacopter.ducard_hua_2023()
    present = _present(results, scenario, HEXA)
    fig, axes = plt.subplots(1, len(present), figsize=(6 * len(present), 4.2), sharey=True)
    for ax, a in zip(np.atleast_1d(axes), present):
        r = results[scenario, a]
        for i in range(6):
            # Rotors of one spin direction coincide in a pure yaw manoeuvre: thinner lines
            # on top keep every rotor visible.
            ax.plot(
                r.time,
                r.rotor_speed[:, i],
                lw=3.2 - 0.5 * i,
                color=ps.ROTOR_COLOURS[i],
                label=f"{i + 1}",
            )
        ax.axhline(hexa.omega_min, color=ps.LIMIT, ls="--", lw=0.8, label="ω_min, ω_max")
        ax.axhline(hexa.omega_max, color=ps.LIMIT, ls="--", lw=0.8, label="ω_min, ω_max")
        _yaw_steps(ax, float(r.time[-1]))
        ax.set_title(f"{ps.label(a)}", fontsize=10, color=ps.colour(a))
        ax.set_xlabel("time [s]")
        ax.set_ylabel("rotor speed ω [rad/s]")
        ps.legend(ax, title="rotor", ncol=4, loc="lower right")
        ax.grid(True, alpha=0.3)
    return ps.finish(
        fig,
        f"{scenario}: rotor speeds (state) against their limits; ±90° yaw steps every 5 s"
        " (rotors of one spin direction overlap)",
    )


def tilt_pose(results: Results) -> Any:
    """Tilt paper, Figs. 2–3: pose, rotor 1 speed and tilt for the three methods."""
    plt = ps.pyplot()
    present = _present(results, "tilt-pose", TILT)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharex=True)
    for a in present:
        r = results["tilt-pose", a]
        c = ps.colour(a)
        for k in range(3):
            style = ps.COMPONENT_STYLES[k]
            axes[0, 0].plot(
                r.time, r.position[:, k], color=c, ls=style, label=f"{ps.label(a)} {'xyz'[k]}"
            )
            axes[0, 1].plot(
                r.time,
                np.degrees(r.attitude[:, k]),
                color=c,
                ls=style,
                label=f"{ps.label(a)} {('roll', 'pitch', 'yaw')[k]}",
            )
        axes[1, 0].plot(r.time, r.rotor_speed[:, 0], color=c, label=ps.label(a))
        if r.tilt is not None:
            axes[1, 1].plot(r.time, np.degrees(r.tilt[:, 0]), color=c, label=ps.label(a))
    if present:
        r = results["tilt-pose", present[0]]
        for k in range(3):
            axes[0, 0].plot(
                r.time, r.position_ref[:, k], color=ps.REFERENCE, ls=":", lw=0.8, label="target"
            )
            axes[0, 1].plot(
                r.time,
                np.degrees(r.attitude_ref[:, k]),
                color=ps.REFERENCE,
                ls=":",
                lw=0.8,
                label="target",
            )
    rotor = alloc.TiltRotorVehicle.nery_bezerra_santos().rotors[0]
    for lim in (rotor.omega_min, rotor.omega_max):
        axes[1, 0].axhline(lim, color=ps.LIMIT, ls="--", lw=0.8, label="ω_min, ω_max")
    for lim in (-rotor.tilt_max, rotor.tilt_max):
        axes[1, 1].axhline(np.degrees(lim), color=ps.LIMIT, ls="--", lw=0.8, label="±ε_max")
    axes[0, 0].set_ylabel("position [m] (x —, y - -, z ···)")
    axes[0, 1].set_ylabel("roll —, pitch - -, yaw ··· [deg]")
    axes[1, 0].set_ylabel("rotor 1 speed (state) [rad/s]")
    axes[1, 1].set_ylabel("rotor 1 tilt (state) [deg]")
    for ax in axes.flat:
        ps.legend(ax, ncol=2 if ax in axes[0] else 1, fontsize=7, loc="best")
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    return ps.finish(
        fig,
        "tilt-pose (Section 4 vehicle): from (0, 0, 10) m to (10, 10, 20) m and"
        " (roll, pitch, yaw) = (−30°, 30°, 30°), z up",
    )


#: Every figure of the report, by file name.
FIGURES: dict[str, Callable[[Results], Any]] = {
    "wind.png": wind,
    "yaw.png": yaw,
    "altitude_rmse.png": altitude_rmse,
    "failures.png": failures,
    "rotor_speeds.png": rotor_speeds,
    "tilt_pose.png": tilt_pose,
}
