"""Rigid wedge at 30 m/s against the similarity solution (scenes/_similarity.py, which
reproduces Zhao & Faltinsen's 1993 peak, tests/scenes/test_wedge_similarity.py) and Zhao &
Faltinsen's peak (Cp_max, z_max/(V t)) as tabulated by Iafrati 2013, Table 1.

At the scene's sound speed (Mach 0.1 for Wagner's jet: 5350 m/s at 10°, 1630 m/s at 30°) in
unbounded water, unshifted, coarse (dx = 10 mm, to 2 ms), the impact-load targets that are
met: at 10° the wall's reaction within 5 % of the similarity solution at every output instant
from V t = 3 dx, and the density variation under 1 %; at 30° the reaction within 5 % of the
similarity force on average, the sampled force (eq 18, the face's wet points) within 5 % of
the reaction, and the peak pressure coefficient within 10 % of Zhao & Faltinsen's
Cp_max = 6.927.

Conservation, at 10° shifted (ζ = 0.05, the elastic gate's) in a rigid tank at c0 = 1000 m/s,
to 1.5 ms, before its echo reaches the keel: the reaction's impulse within 2 % of the water's
momentum, the sampled force's within 5 %, the pressure peak at Zhao & Faltinsen's height
within 25 %, and the density variation above 1 %, as the seed paper reports, and under 5 %.

With -m slow the 30° wedge at 5 mm against the same bounds and targets.

The targets not met are strict xfails, which fail the suite once they pass: the sampled
force and its peak carry the first particle row's excess pressure at 10°, and the keel
pressure late in the run the tank's hold on the water's near field; the peak's Cp and height
are cut by the jet root, thinner than dx; at 30° the keel pressure and the reaction scatter
once the spray root's sampled pressure turns negative (docs/scheme.md, Known limits)."""

from functools import cache

import pytest
from helpers import build_scene, run_to_end

from scenes import rigid_wedge
from scenes._wedge import jet_sound_speed

TARGETS = {  # the relative tolerance of each target
    "F_y_worst_over_similarity": 0.05,
    "F_y_reaction_worst_over_similarity": 0.05,
    "F_y_sampled_over_reaction": 0.05,
    "p_A_worst_over_similarity": 0.05,
    "cp_max_over_zhao_faltinsen": 0.10,
    "z_peak_over_zhao_faltinsen": 0.05,
}
MET = {10.0: ("F_y_reaction_worst_over_similarity",),
       30.0: ("F_y_sampled_over_reaction", "cp_max_over_zhao_faltinsen")}  # at 10 mm
TANK = {"c0": 1000.0, "far_field": "rigid", "shift": 0.05}  # sound at a wall at 1.5 ms


@cache
def run(**overrides) -> tuple[dict, dict, dict]:
    """The run's series, metrics by name and parameters."""
    case = build_scene(rigid_wedge, threads=2, **overrides)  # the same on 1 thread
    series = run_to_end(case)
    return series, {m.name: m for m in case.metrics(series)}, case.params


def at_sound_speed(deadrise_deg: float, fine: bool = False) -> dict:
    """The metrics at the scene's sound speed rule for ``deadrise_deg``, in unbounded water:
    coarse (10 mm), or ``fine`` (5 mm), to 2 ms."""
    c0 = jet_sound_speed(30.0, deadrise_deg)
    return run(deadrise_deg=deadrise_deg, c0=c0, dx=0.005 if fine else 0.01, t_end=0.002)[1]


def in_the_tank() -> tuple[dict, dict, dict]:
    """The 10° wedge's run in the rigid tank at 1000 m/s, shifted, coarse (10 mm)."""
    return run(deadrise_deg=10.0, dx=0.01, **TANK)


def check_target(metrics: dict, name: str) -> None:
    metric = metrics[name]
    assert abs(metric.value / metric.reference - 1.0) < TARGETS[name], metric.as_dict()


def test_the_reaction_at_10_degrees():
    metrics = at_sound_speed(10.0)
    for name in MET[10.0]:
        check_target(metrics, name)
    assert metrics["rho_dev_max"].value < 0.01, metrics["rho_dev_max"].as_dict()


def check_30_degrees(metrics: dict) -> None:
    reaction = metrics["F_y_reaction_over_similarity"]
    assert abs(reaction.value - 1.0) < 0.05, reaction.as_dict()
    for name in MET[30.0]:
        check_target(metrics, name)


def test_30_degree_wedge_against_the_similarity_solution():
    check_30_degrees(at_sound_speed(30.0))


@pytest.mark.slow
def test_30_degree_wedge_at_5mm():
    check_30_degrees(at_sound_speed(30.0, fine=True))


def test_the_sampled_force_is_the_water_s_push_at_10_degrees():
    metrics = in_the_tank()[1]
    assert metrics["z_peak_over_zhao_faltinsen"].passed, metrics["z_peak_over_zhao_faltinsen"]
    assert 0.01 < metrics["rho_dev_max"].value < 0.05
    momentum = metrics["impulse_over_sampled"]
    assert abs(momentum.value - 1.0) < 0.05, momentum.as_dict()


def test_the_reaction_is_the_rate_of_the_water_s_momentum():
    """F_y_reaction is the force the face exerts on the water, so its impulse is the water's
    vertical momentum (conservation, fluxes.py) until the sound from the keel reaches a tank
    wall, whose push then adds to it: within 2 %, the reaction being each output row's last
    step and its impulse the trapezoids between the rows (20 µs)."""
    series, _, params = in_the_tank()
    k, impulse = rigid_wedge.impulse_before_echo(params, series, "F_y_reaction")
    assert abs(-series["P_y"][k] / impulse - 1.0) < 0.02, (series["t"][k], series["P_y"][k],
                                                           impulse)


NOT_MET = ("the first row's excess, the jet root, the tank's near field, the late spray root: "
           "docs/scheme.md, Known limits")


@pytest.mark.xfail(strict=True, reason=NOT_MET)
@pytest.mark.parametrize("deadrise_deg,name", [(d, n) for d in (10.0, 30.0) for n in TARGETS
                                               if n not in MET[d]])
def test_impact_load_target(deadrise_deg, name):
    check_target(at_sound_speed(deadrise_deg), name)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=NOT_MET)
@pytest.mark.parametrize("name", [n for n in TARGETS if n not in MET[30.0]])
def test_impact_load_target_at_5mm_30_degrees(name):
    check_target(at_sound_speed(30.0, fine=True), name)
