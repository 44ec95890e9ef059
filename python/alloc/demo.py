"""The demo: the three CCA examples of Section III-G next to WCA, and the attainable
roll/pitch hexagons of both allocators at a few thrusts (Figs. 19 and 21), on the
Table 1 vehicle."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import alloc

EXAMPLES = {
    "Fig. 7  (unachievable roll)": [45.0, 6.0, 0.0, 0.0],
    "Fig. 8  (wrong-sign pitch)": [45.0, 4.0, 1.0, 0.65],
    "Fig. 10 (large yaw)": [45.0, 6.0, 0.0, 1.2],
}
YAW_RESERVE = 0.05  # N·m


def _row(label: str, v: np.ndarray) -> str:
    return f"  {label:<5} T={v[0]:7.2f} N  L={v[1]:6.3f}  M={v[2]:6.3f}  N={v[3]:6.3f} N·m"


def examples(hexa: alloc.Hexacopter) -> str:
    cca, wca = alloc.CCA(hexa), alloc.WCA(hexa, yaw_reserve=YAW_RESERVE)
    lines = [f"Table 1 vehicle, WCA yaw reserve {YAW_RESERVE} N·m"]
    for name, v in EXAMPLES.items():
        lines.append(f"{name}")
        lines.append(_row("asked", np.asarray(v)))
        lines.append(_row("CCA", cca.allocate(v).achieved))
        r = wca.allocate(v)
        lines.append(_row("WCA", r.achieved) + f"  weights={np.round(r.weights, 4).tolist()}")
    return "\n".join(lines)


#: Fractions of the thrust range at which `hexagons_figure` draws the attainable sets.
HEXAGON_THRUSTS = (0.15, 0.3, 0.5, 0.75)


def hexagons_figure(hexa: alloc.Hexacopter, yaw_reserve: float = YAW_RESERVE) -> Any:
    """Figs. 19 and 21: the attainable (L, M) of WCA and CCA at N = 0, with the yaw reserve
    WCA is run with (it shrinks the thrust range, hence both hexagons), at a few thrusts.
    One scale for every panel, so sizes compare across thrusts."""
    from alloc import plotstyle as ps

    plt = ps.pyplot()
    span = hexa.thrust_max - hexa.thrust_min
    thrusts = [hexa.thrust_min + f * span for f in HEXAGON_THRUSTS]
    fig, axes = plt.subplots(
        1, len(thrusts), figsize=(3.6 * len(thrusts), 4.4), sharex=True, sharey=True
    )
    for ax, t in zip(axes, thrusts):
        r = alloc.reachable(hexa, float(t), yaw_reserve=yaw_reserve)
        for verts, name, style in ((r.wca_vertices, "wca", "-"), (r.cca_vertices, "cca", "--")):
            closed = np.vstack([verts, verts[:1]])
            ax.plot(closed[:, 0], closed[:, 1], style, color=ps.colour(name), label=ps.label(name))
        ax.set_title(f"T = {t:.1f} N", fontsize=10)
        ax.set_xlabel("roll torque L [N·m]")
        ax.set_ylabel("pitch torque M [N·m]")
        ps.equal_aspect(ax)
        ax.grid(True, alpha=0.3)
        ps.legend(ax, loc="upper right")
    return ps.finish(
        fig,
        "attainable (L, M) at N = 0, Table 1 vehicle, WCA yaw reserve"
        f" {yaw_reserve:g} N·m: WCA reaches every physically producible torque",
    )


def plot_hexagons(hexa: alloc.Hexacopter, path: Path) -> None:
    from alloc import plotstyle

    fig = hexagons_figure(hexa, YAW_RESERVE)
    fig.savefig(path, dpi=120)
    plotstyle.pyplot().close(fig)


def run(out: str) -> None:
    hexa = alloc.Hexacopter.ducard_hua_2023()
    print(examples(hexa))
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    png = folder / "hexagons.png"
    plot_hexagons(hexa, png)
    print(f"wrote {png}")
