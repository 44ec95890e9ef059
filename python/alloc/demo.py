"""The demo: the three CCA examples of Section III-G next to WCA, and the attainable
roll/pitch hexagons of both allocators at a few thrusts (Figs. 19 and 21), on the
Table 1 vehicle."""

from __future__ import annotations

from pathlib import Path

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


def plot_hexagons(hexa: alloc.Hexacopter, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    thrusts = np.array([0.15, 0.3, 0.5, 0.75]) * (hexa.thrust_max - hexa.thrust_min)
    thrusts += hexa.thrust_min
    fig, axes = plt.subplots(1, len(thrusts), figsize=(4 * len(thrusts), 4.2), sharey=True)
    for ax, t in zip(axes, thrusts):
        r = alloc.reachable(hexa, float(t))
        for verts, label, style in ((r.wca_vertices, "WCA", "-"), (r.cca_vertices, "CCA", "--")):
            closed = np.vstack([verts, verts[:1]])
            ax.plot(closed[:, 0], closed[:, 1], style, label=label)
        ax.set_title(f"T = {t:.1f} N")
        ax.set_xlabel("roll torque L [N·m]")
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("pitch torque M [N·m]")
    axes[0].legend()
    fig.suptitle("Attainable (L, M) at N = 0: WCA reaches every physically producible torque")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(out: str) -> None:
    hexa = alloc.Hexacopter.ducard_hua_2023()
    print(examples(hexa))
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    png = folder / "hexagons.png"
    plot_hexagons(hexa, png)
    print(f"wrote {png}")
