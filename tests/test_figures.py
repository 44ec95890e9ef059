"""Every figure the package draws is readable on its own: axes labelled, a legend wherever
several lines share an axis, no offset or multiplier on any axis, one colour per allocator
(the style module's), events marked, attainable sets at equal aspect and equal size.

The figures are drawn from short runs (their content is not what is tested here)."""

from __future__ import annotations

import numpy as np
import pytest

import alloc
from alloc import plotstyle as ps
from alloc.bench import figure as bench_figure
from alloc.demo import YAW_RESERVE, hexagons_figure
from alloc.sim import figures
from alloc.sim.report import HEXA_ALLOCATORS, TILT_ALLOCATORS
from alloc.sim.scenarios import HEXA_SCENARIOS, run_scenario

plt = ps.pyplot()
SHORT = {"duration": 0.4, "dt": 2e-3, "record_every": 10}
#: The yaw steps and motor failures start at 5 s: those runs go past it, at a coarse step.
PAST_5S = {"duration": 5.3, "dt": 5e-3, "record_every": 4}


@pytest.fixture(scope="module")
def results():
    out = {}
    for s in HEXA_SCENARIOS:
        for a in HEXA_ALLOCATORS:
            long = s.startswith(("yaw-", "failure-"))
            out[s, a] = run_scenario(s, a, **(PAST_5S if long else SHORT))
    for a in TILT_ALLOCATORS:
        out["tilt-pose", a] = run_scenario("tilt-pose", a, **SHORT)
    return out


@pytest.fixture(scope="module")
def drawn(results):
    figs = {name: draw(results) for name, draw in figures.FIGURES.items()}
    figs["hexagons.png"] = hexagons_figure(alloc.Hexacopter.ducard_hua_2023(), YAW_RESERVE)
    figs["bench.png"] = bench_figure(_bench_results())
    for fig in figs.values():
        fig.canvas.draw()  # tick labels and offset texts exist only once drawn
    yield figs
    for fig in figs.values():
        plt.close(fig)


def _bench_results():
    batch = [
        {"rows": n, "wca_ns_per_row": 5.0, "wca_out_ns_per_row": 4.0, "numpy_pinv_clip_s": n * 3e-8}
        for n in (1_000, 10_000)
    ]
    counts = [
        {
            "n": n,
            "soc_median_us": 20.0,
            "soc_no_shortcut_median_us": 40.0,
            "polytope8_median_us": 30,
            "polytope8_no_shortcut_median_us": 10.0,
        }
        for n in (4, 6)
    ]
    return {"hexa_batch": batch, "tilt_rotor_count": counts}


def _data_lines(ax):
    """Lines that carry data (not event markers)."""
    return [
        line
        for line in ax.get_lines()
        if not str(line.get_gid() or "").startswith("event:") and len(line.get_xdata()) > 2
    ]


NAMES = [*figures.FIGURES, "hexagons.png", "bench.png"]


@pytest.mark.parametrize("name", NAMES)
def test_axes_are_labelled_and_titled(drawn, name):
    fig = drawn[name]
    assert fig._suptitle is not None and len(fig._suptitle.get_text()) > 20
    for ax in fig.axes:
        siblings = ax.get_shared_x_axes().get_siblings(ax)
        assert any(s.get_xlabel() for s in siblings), f"{name}: an x axis without a label"
        assert ax.get_ylabel(), f"{name}: an axis without a y label"


@pytest.mark.parametrize("name", NAMES)
def test_every_line_is_in_a_legend(drawn, name):
    for ax in drawn[name].axes:
        lines = _data_lines(ax) + [p for p in ax.patches if p.get_label()[:1] != "_"]
        if not lines:
            continue
        leg = ax.get_legend()
        assert leg is not None, f"{name}: an axis with data and no legend"
        shown = {t.get_text() for t in leg.get_texts()}
        for line in _data_lines(ax):
            assert line.get_label() in shown, f"{name}: line {line.get_label()!r} not in legend"


@pytest.mark.parametrize("name", NAMES)
def test_no_axis_offset_or_multiplier(drawn, name):
    for ax in drawn[name].axes:
        for axis in (ax.xaxis, ax.yaxis):
            assert axis.get_offset_text().get_text() == "", f"{name}: offset text on an axis"


@pytest.mark.parametrize("name", NAMES)
def test_allocator_colours_are_the_style_modules(drawn, name):
    found = 0
    labels = {label: key for key, (label, _) in ps.ALLOCATORS.items()}
    for ax in drawn[name].axes:
        artists = [(a.get_label(), a.get_color()) for a in ax.get_lines()]
        artists += [(c.get_label(), c.patches[0].get_facecolor()) for c in ax.containers]
        artists.append((ax.get_title(), ax.title.get_color()))  # a panel per allocator
        for words, colour in artists:
            key = next(
                (labels[w] for w in sorted(labels, key=len)[::-1] if words.startswith(w)), None
            )
            if key is None:
                continue
            found += 1
            assert np.allclose(
                plt.matplotlib.colors.to_rgb(colour), plt.matplotlib.colors.to_rgb(ps.colour(key))
            ), f"{name}: {words!r} drawn in {colour}, the style says {ps.colour(key)}"
    assert found > 0, f"{name}: no line names an allocator"


def test_one_colour_per_allocator_and_names_map_onto_them():
    colours = [c for _, c in ps.ALLOCATORS.values()]
    assert len(set(colours)) == len(colours)
    assert (
        ps.colour("PseudoInverse") == ps.colour("TiltPseudoInverse") == ps.colour("pseudo_inverse")
    )
    assert ps.colour("TiltAllocator") == ps.colour("proposed")
    assert ps.colour("SequentialDesaturation") == ps.colour("sequential-desaturation")
    assert ps.colour("ClampedCCA") == ps.colour("clamped-cca")
    assert ps.colour("WLS") == ps.colour("wls")
    with pytest.raises(KeyError, match="no style"):
        ps.colour("nonesuch")


def _events(fig):
    kinds = set()
    for ax in fig.axes:
        for artist in [*ax.get_lines(), *ax.patches]:
            gid = str(artist.get_gid() or "")
            if gid.startswith("event:"):
                kinds.add(gid[6:])
    return kinds


def test_events_are_marked(drawn):
    assert {"failure", "gust"} <= _events(drawn["failures.png"])
    assert "yaw step" in _events(drawn["yaw.png"])
    assert "yaw step" in _events(drawn["rotor_speeds.png"])
    assert "wind change" in _events(drawn["wind.png"])


def test_failures_autoscale_to_what_happened(results, drawn):
    # No fixed range: every recorded error lies inside its axis.
    for ax in drawn["failures.png"].axes:
        lo, hi = ax.get_ylim()
        for line in _data_lines(ax):
            y = np.asarray(line.get_ydata())
            assert lo <= y.min() and y.max() <= hi


def test_wind_shows_the_difference_of_the_allocators(results, drawn):
    ax = drawn["wind.png"].axes[-1]
    assert "CCA − WCA" in ax.get_ylabel()
    cca, wca = results["wind", "cca"], results["wind", "wca"]
    scale = 1e3 if "[mm]" in ax.get_ylabel() else 1.0
    down = next(line for line in ax.get_lines() if line.get_label() == "down")
    expected = (cca.position - cca.position_ref)[:, 2] - (wca.position - wca.position_ref)[:, 2]
    assert np.allclose(down.get_ydata(), expected * scale)


def test_small_errors_are_in_mm():
    assert ps.length_unit([np.array([1e-4, -2e-3])]) == (1e3, "mm")
    assert ps.length_unit([np.array([0.1, 3.0])]) == (1.0, "m")


def test_rotor_speeds_show_six_distinct_rotors(drawn):
    for ax in drawn["rotor_speeds.png"].axes:
        rotors = [line for line in _data_lines(ax) if line.get_label() in "123456"]
        assert len(rotors) == 6
        assert len({line.get_color() for line in rotors}) == 6


def test_hexagons_equal_aspect_equal_size_and_the_yaw_reserve(drawn):
    fig = drawn["hexagons.png"]
    hexa = alloc.Hexacopter.ducard_hua_2023()
    widths = {round(ax.get_position().width, 6) for ax in fig.axes}
    assert len(widths) == 1, f"panels of unequal width: {widths}"
    span = hexa.thrust_max - hexa.thrust_min
    for ax, f in zip(fig.axes, (0.15, 0.3, 0.5, 0.75)):
        assert ax.get_aspect() == 1.0
        r = alloc.reachable(hexa, hexa.thrust_min + f * span, yaw_reserve=YAW_RESERVE)
        wca = next(line for line in ax.get_lines() if line.get_label() == "WCA")
        assert np.allclose(wca.get_xydata()[:-1], r.wca_vertices)
        # Without the reserve the hexagon is another one: the test can tell.
        bare = alloc.reachable(hexa, hexa.thrust_min + f * span)
        assert not np.allclose(bare.wca_vertices, r.wca_vertices)
