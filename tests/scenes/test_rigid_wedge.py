"""Rigid wedge at 30 m/s with the scene's particle shifting, against the similarity solution
(scenes/_similarity.py, which reproduces Zhao & Faltinsen's 1993 peak,
tests/scenes/test_wedge_similarity.py) and Zhao & Faltinsen's peak (Cp_max, z_max/(V t)) as
tabulated by Iafrati 2013, Table 1.

At the scene's sound speed (Mach 0.1 for Wagner's jet: 5350 m/s at 10°, 1630 m/s at 30°) in
unbounded water, coarse (dx = 10 mm): the force the water exerts on the face (the wall's
reaction) within 5 % of the similarity solution on average, at both deadrises; at 10° the
keel pressure within 5 % on average and the density variation under 1 %; at 30° the peak
pressure coefficient within 25 % of Zhao & Faltinsen's Cp_max = 6.927 (at 10° the peak,
Cp_max = 77.85, is a few mm wide and needs a finer resolution).

Conservation, at 10° in a rigid tank at c0 = 1000 m/s (dx = 7.5 mm), whose echo reaches the
keel late: the reaction's impulse within 2 % of the water's momentum, the sampled force's
(eq 18, the face's wet points) within 5 %, the pressure peak at Zhao & Faltinsen's height
within 25 %, and the density variation above 1 %, as the seed paper reports, and under 5 %.

With -m slow the 30° wedge at 5 mm, to 2 ms, against the same bounds and targets.

The impact-load targets, at the scene's sound speed: F_y and the keel pressure within 5 % of
the similarity solution at every output instant from V t = 3 dx, for the sampled force and
for the wall's reaction, and the one within 5 % of the other on average; Cp_max within 10 %
and its height within 5 % of Zhao & Faltinsen's. Not met, kept as strict xfails that fail the
suite once they pass: with the scene's shifting the instants' loads carry the pulses of the
contact line crossing the particle columns, and the particles' pressures miss the spray
root's peak, which the wall's reaction carries (docs/scheme.md, Known limits)."""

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
TANK = {"c0": 1000.0, "far_field": "rigid"}  # the start's sound reaches a wall at 1.1 ms


@cache
def run(**overrides) -> tuple[dict, dict, dict]:
    """The run's series, metrics by name and parameters."""
    case = build_scene(rigid_wedge, threads=2, **overrides)  # the same on 1 thread
    series = run_to_end(case)
    return series, {m.name: m for m in case.metrics(series)}, case.params


def at_sound_speed(deadrise_deg: float, fine: bool = False) -> dict:
    """The metrics at the scene's sound speed rule for ``deadrise_deg``, in unbounded water:
    coarse (10 mm), or ``fine`` (5 mm, the scene's run to 2 ms)."""
    c0 = jet_sound_speed(30.0, deadrise_deg)
    if fine:
        return run(deadrise_deg=deadrise_deg, c0=c0, dx=0.005, t_end=0.002)[1]
    return run(deadrise_deg=deadrise_deg, c0=c0, dx=0.01)[1]


def in_the_tank() -> tuple[dict, dict, dict]:
    """The 10° wedge's run in the rigid tank at 1000 m/s."""
    return run(deadrise_deg=10.0, **TANK)


def test_the_reaction_and_keel_pressure_at_10_degrees():
    metrics = at_sound_speed(10.0)
    for name in ("F_y_reaction_over_similarity", "p_A_over_similarity"):
        assert abs(metrics[name].value - 1.0) < 0.05, metrics[name].as_dict()
    assert metrics["rho_dev_max"].value < 0.01, metrics["rho_dev_max"].as_dict()


def check_30_degrees(metrics: dict) -> None:
    reaction = metrics["F_y_reaction_over_similarity"]
    assert abs(reaction.value - 1.0) < 0.05, reaction.as_dict()
    assert metrics["cp_max_over_zhao_faltinsen"].passed, metrics["cp_max_over_zhao_faltinsen"]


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


def check_target(metrics: dict, name: str) -> None:
    metric = metrics[name]
    assert abs(metric.value / metric.reference - 1.0) < TARGETS[name], metric.as_dict()


@pytest.mark.xfail(strict=True, reason="wetting pulses and the spray root: docs/scheme.md")
@pytest.mark.parametrize("deadrise_deg,name", [(d, n) for d in (10.0, 30.0) for n in TARGETS])
def test_impact_load_target(deadrise_deg, name):
    check_target(at_sound_speed(deadrise_deg), name)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="wetting pulses and the spray root: docs/scheme.md")
@pytest.mark.parametrize("name", list(TARGETS))
def test_impact_load_target_at_5mm_30_degrees(name):
    check_target(at_sound_speed(30.0, fine=True), name)
