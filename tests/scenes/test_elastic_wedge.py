"""Elastic wedge water entry (seed paper 4.1) against the analytical hydroelastic curves
(Zhang et al. 2021, Fig. 14), at the scene's sound speed (ten times Wagner's jet speed,
``scenes._wedge.jet_sound_speed``), the panel loaded with the water's push
(``load="reaction"``, not the paper's eq-18 load, which the unshifted face's first
particle row raises: docs/scheme.md), in the tank with absorbing far walls
(tests/scenes/test_wedge_tank.py).

Met: w_B within 8 % of the curve at t = 1.5 and 2.0 ms at the quick dx = 10 mm and, with
-m slow, at 5 mm. At 1.0 ms the 10 mm run lies within 8 % only through the first contact's
excess force, which falls with dx, so 1.0 ms is judged at 5 mm alone. Not met, kept as
strict xfails that fail the suite once they pass: the keel pressure p_A averaged over
0.3–1.0 ms within 10 % of the analytical average (7.26 MPa), whose start is Wagner's keel
pressure, 8 % above the exact rigid keel, and which the water's keel deficit lowers further
(docs/scheme.md, Known limits); the sampled force (eq 18) within 5 % of the panel's load,
the wall's reaction, on average from V t = 3 dx (the face's first particle row); with
-m slow, w_B at 1.0 ms within 8 % at 5 mm and the three resolutions (10 / 7.5 / 5 mm)
within 3 % of each other: the force over the first half millisecond falls with dx."""

from functools import cache

import numpy as np
import pytest
from helpers import build_scene, run_to_end

from scenes import elastic_wedge

INSTANTS = ("w_B_at_1.0ms", "w_B_at_1.5ms", "w_B_at_2.0ms")
RESOLUTIONS = (0.01, 0.0075, 0.005)  # m
SPREAD = 0.03  # the resolutions' w_B within 3 % of each other
T_END = 0.00201  # s: the last instant judged, the scene's run to there


@cache
def run(dx: float) -> tuple[dict, dict]:
    case = build_scene(elastic_wedge, threads=2, dx=dx, t_end=T_END)  # the same on 1 thread
    series = run_to_end(case)
    case.stepper.close()
    return series, {m.name: m for m in case.metrics(series)}


def check_deflection(dx: float, instants: tuple[str, ...]) -> None:
    series, metrics = run(dx)
    for name in instants:
        assert metrics[name].passed, metrics[name].as_dict()
    # the panel bends inwards and the fluid pushes the wedge up
    assert series["w_B"][-1] > 0.0 and series["F_y"][-1] > 0.0


def test_deflection_against_analytical():
    check_deflection(elastic_wedge.QUICK["dx"], INSTANTS[1:])


@pytest.mark.xfail(strict=True, reason="keel deficit and Wagner's start: docs/scheme.md")
def test_keel_pressure_against_analytical():
    metric = run(elastic_wedge.QUICK["dx"])[1]["p_A_mean_0.3_1.0ms"]
    assert metric.passed, metric.as_dict()


@pytest.mark.xfail(strict=True, reason="the face's first particle row: docs/scheme.md")
def test_sampled_force_agrees_with_the_reaction():
    metric = run(elastic_wedge.QUICK["dx"])[1]["F_y_sampled_over_reaction"]
    assert metric.passed, metric.as_dict()


@pytest.mark.slow
def test_deflection_at_5mm():
    check_deflection(0.005, INSTANTS[1:])


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the early force falls with dx: docs/scenes.md")
def test_early_deflection_at_5mm():
    check_deflection(0.005, INSTANTS[:1])


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the early force falls with dx: docs/scenes.md")
def test_resolutions_agree():
    values = np.array([[run(dx)[1][name].value for name in INSTANTS] for dx in RESOLUTIONS])
    spread = values.max(axis=0) / values.min(axis=0) - 1.0
    assert np.all(spread < SPREAD), dict(zip(INSTANTS, spread, strict=True))
