"""The reproduction map's structure and definitions on a tiny space (not its outcomes)."""

import numpy as np
import pytest

from alloc.sim import claims, map_report
from alloc.sim import reproduction_map as rm

TINY = (
    rm.Parameter("drag_linear", 0.1, 0.6, unit="N·s/m", why="test"),
    rm.Parameter("yaw_reserve_reading", levels=("max-thrust", "hover-thrust"), why="test"),
    rm.Parameter("wind_scale", 0.7, 1.3, why="test"),
)


def test_latin_hypercube_has_one_point_per_stratum():
    u = rm.latin_hypercube(7, 4, seed=3)
    assert u.shape == (7, 4) and (u >= 0).all() and (u < 1).all()
    for axis in u.T:
        assert sorted(np.floor(axis * 7).astype(int)) == list(range(7))
    np.testing.assert_array_equal(u, rm.latin_hypercube(7, 4, seed=3))


def test_points_lie_in_the_space_and_become_overrides():
    points = rm.sample(8, 1)
    by_name = {p.name: p for p in rm.SPACE}
    for pt in points:
        for name, value in pt.items():
            p = by_name[name]
            assert value in p.levels if p.levels else p.low <= value <= p.high
    pt = points[0]
    wind = rm.overrides(pt, "wind", "wca")
    assert wind["wind_amplitude"] == pytest.approx((7.0 * pt["wind_scale"], 7.5 * pt["wind_scale"]))
    assert wind["yaw_reserve_fraction"] == pt["yaw_reserve_fraction"]
    assert "yaw_reserve_fraction" not in rm.overrides(pt, "wind", "cca")
    slow = rm.overrides(pt, "yaw-slow", "cca")["yaw_gains"]
    assert slow == pytest.approx(tuple(pt["yaw_gain_scale"] * g for g in rm.YAW_SETS["slow"]))
    assert rm.overrides(pt, "payload-3.4", "wca")["mass"] == 3.4
    assert rm.overrides(pt, "failure-1-3", "wca")["failures"] == (1, 3)


@pytest.fixture(scope="module")
def tiny_map():
    durations = {"wind": 0.4, "yaw-tuned": 0.4, "failure-1": 0.4}
    return rm.build(2, 5, {"dt": 4e-3, "record_every": 5}, space=TINY, durations=durations)


def test_tiny_map_structure_and_definitions(tiny_map, tmp_path):
    m = tiny_map
    assert len(m.points) == 2 and len(m.runs) == 2
    assert [cm.claim.name for cm in m.claims] == [c.name for c in claims.CLAIMS]
    for runs in m.runs:
        assert set(runs) == {(k, a) for k in claims.RUNS for a in rm.ALLOCATORS}
    text = map_report.markdown(m)
    for cm in m.claims:
        for subject in rm.SUBJECTS:
            # The table's fraction is the predicate evaluated on the results.
            again = [cm.claim.judge(runs, subject) for runs in m.runs]
            assert again == cm.verdicts[subject]
            assert cm.fraction[subject] == np.mean([v.holds for v in again])
            assert 0.0 <= cm.fraction[subject] <= 1.0
            # The margin's sign agrees with the verdict.
            assert all(v.margin >= 0 if v.holds else v.margin <= 0 for v in again)
        assert all(0.0 <= effect <= 1.0 for _, effect, _ in cm.deciders)
        assert {name for name, _, _ in cm.deciders} <= {p.name for p in TINY}
        row = next(line for line in text.splitlines() if line.startswith(f"| {cm.claim.name}:"))
        assert f"| {100 * cm.fraction['wca']:.0f} % |" in row
    assert map_report.advantage_kept(m.claims[-1], m) == "n/a (CCA only)"  # claim 6
    png = map_report.plot(m, tmp_path / "map.png")
    assert png.stat().st_size > 1000


def test_claims_read_crashes_as_the_paper_counts_them(tiny_map):
    runs = dict(tiny_map.runs[0])
    # Short flights (no failure yet): every allocator survives every failure case.
    assert claims.failures_cca(runs, "wca") == claims.Verdict(False, -3.0)
    assert claims.failures_subject(runs, "wca") == claims.Verdict(False, -1.0)
