"""Water entry of a rigid wedge at 30 m/s, 10° deadrise (``--set deadrise_deg=30``: 30°), in
unbounded water (a tank with absorbing floor and far side), the water's sound speed the
elastic wedge's: Mach 0.1 for the jet at 10° (``_wedge.jet_sound_speed``; at 30°,
1630 m/s suffices).

References, closed forms or computed: Wagner (1932) and the modified Logvinovich model
(Korobkin 2004), force and keel pressure; the similarity solution (Zhao & Faltinsen 1993),
computed by ``scenes._similarity`` for 10° and 30°, force, keel pressure and face Cp; the
peak's Cp and height by Zhao & Faltinsen (1993; Iafrati 2013, Table 1).
"""

from functools import partial

import numpy as np

from scenes import _wedge as wedge
from scenes._similarity import Similarity, stored
from warpsph import (
    Case,
    Metric,
    Param,
    PressureProbes,
    Simulation,
    run_script,
    scheme_params,
    track_wet_walls,
)
from warpsph.app.params import run_params
from warpsph.app.validation.plan import grid

NAME = "rigid-wedge"
DESCRIPTION = "rigid wedge entering water at constant speed, against Wagner and similarity"
REFERENCES = []
PARAMS = {
    **wedge.wedge_params(c0=wedge.jet_sound_speed(30.0, 10.0)),
    "dx": Param(0.005, "m", "particle spacing"),
    **scheme_params(),
    **run_params(t_end=0.002, frame_dt=0.00004, series_dt=0.00002),
}
QUICK = {"dx": 0.0075, "t_end": 0.0015}
STUDIES = {"convergence": grid(dx=[0.0075, 0.005, 0.00375], c0=[1500.0, 2000.0, 3000.0]),
           "deadrise_30": grid(dx=[0.0075, 0.005], deadrise_deg=[30.0], c0=[1500.0, 3000.0]),
           "wall_layer": [{"shift": 0.0}, {"shift": 0.05}]}
N_FACE = 121  # points on the face for the force integral
# Zhao & Faltinsen 1993 similarity solution, (Cp_max, z_max / (V t)) by deadrise (deg)
ZHAO_FALTINSEN = {10.0: (77.85, 0.5556), 20.0: (17.77, 0.5087), 30.0: (6.927, 0.4243)}
framing = wedge.framing  # the renders' view: the wet face close up, the tank


def build(params: dict, device: str = "cpu", threads: int = 1) -> Case:
    # --- geometry: the face keel → chine, moving down at the entry speed ------------------
    speed, beta = params["speed"], np.radians(params["deadrise_deg"])
    length = params["panel_length"]
    face0 = np.linspace(0.0, 1.0, N_FACE)[:, None] * np.array([length, length * np.tan(beta)])
    velocity = np.array([0.0, -speed])
    normals = np.tile([np.sin(beta), -np.cos(beta)], (N_FACE, 1))  # into the water

    def face(t: float) -> tuple[np.ndarray, np.ndarray]:
        return face0 + t * velocity, np.tile(velocity, (N_FACE, 1))

    # --- fluid ----------------------------------------------------------------------------
    sim = wedge.wedge_fluid(params, device, threads)
    sim.set_walls([wedge.wedge_boundary(face, params)])
    track_wet_walls(sim, face(0.0)[0])
    probe = PressureProbes(sim, n_nearest=params["n_nearest"])
    exact = stored(params["deadrise_deg"])  # None where none is stored
    row = partial(probes, sim, probe, face, normals, exact, speed)
    return Case.from_params(NAME, params, sim, row, description=DESCRIPTION,
                            metrics=partial(metrics, params, exact, sim.cfg.eos.rho0))


# --- probes -------------------------------------------------------------------------------
def probes(sim: Simulation, probe: PressureProbes, face, normals: np.ndarray,
           exact: Similarity | None, speed: float) -> dict[str, float]:
    """Force (sampled, eq 18, and the wall's reaction over the last step), keel pressure, the
    water's vertical momentum P_y (whole wedge), the face's peak Cp and its height over V t,
    its Cp against the similarity solution's (relative L2)."""
    pts, _ = face(sim.t)
    p_face, force, p_sensors = wedge.face_load(probe, pts, normals, {"p_A": 0.0})
    k, depth = int(np.argmax(p_face)), speed * max(sim.t, 1e-30)
    cp = p_face / (0.5 * sim.cfg.eos.rho0 * speed**2)
    out = {"F_y": force, "F_y_reaction": wedge.reaction_force(sim, pts, normals), **p_sensors,
           "rho_dev_max": sim.density_check()[0],
           "P_y": 2.0 * float(sim.momentum()[1]), "cp_max": float(cp[k]),
           "z_peak": float(pts[k, 1]) / depth}
    if exact is not None:
        out["cp_rel_l2"] = exact.cp_error(pts[:, 1] / depth, cp)
    return out


# --- metrics ------------------------------------------------------------------------------
def impulse_before_echo(params: dict, series: dict, force: str) -> tuple[int, float]:
    """(k, the impulse of ``series[force]`` to row k), k the last output row before the sound
    from the keel reaches a tank wall (0 for a single row): trapezoids between the rows."""
    t = series["t"]
    t_sound = min(wedge.tank(params)) / params["c0"]
    k = min(max(1, int(np.searchsorted(t, t_sound)) - 1), len(t) - 1)
    f = series[force][: k + 1]
    return k, float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t[: k + 1])))


def metrics(params: dict, exact: Similarity | None, rho0: float, series: dict) -> list[Metric]:
    """Means over the last 3/4 of the run (after the acoustic start) against the references,
    the worst instant once V t >= 3 dx against the similarity solution, for the sampled
    force and the wall's reaction, and the one over the other; the water's momentum against
    the sampled force's impulse until the sound hits a wall."""
    t, speed, beta = series["t"], params["speed"], params["deadrise_deg"]
    late, resolved = t > 0.25 * t[-1], speed * t >= 3.0 * params["dx"]
    k, impulse = impulse_before_echo(params, series, "F_y")
    return [
        *(Metric(f"{name}_over_zhao_faltinsen", float(np.mean(series[name][late])) / value, 1.0,
                 0.25, note=f"mean over the last 3/4 of the run; similarity solution {value}")
          for name, value in zip(("cp_max", "z_peak"), ZHAO_FALTINSEN.get(beta, ()),
                                 strict=False)),
        *(wedge.similarity_metrics(exact, series, late, resolved, speed, rho0)
          if exact is not None else []),
        wedge.load_agreement(series, resolved, "F_y_reaction"),
        *wedge.theory_metrics(series, late, speed, beta),
        Metric("impulse_over_sampled", -float(series["P_y"][k]) / impulse if impulse > 0.0
               else float("nan"), 1.0, 1.0, relative=False, informative=True,
               note="momentum of the water / impulse of the sampled F_y, at t = "
               f"{t[k]:.2e} s, before the sound reaches a tank wall"),
        Metric("rho_dev_max", float(series["rho_dev_max"].max()), 0.0, 0.05, relative=False,
               note="the paper reports more than 1 % for c0 = 300 m/s"),
    ]


if __name__ == "__main__":
    run_script(__file__)
