"""Water entry of an elastic aluminium wedge at 30 m/s, the seed paper's case 4.1: deadrise
10°, each panel 0.6 m long in horizontal projection and 0.04 m thick, clamped at keel and
chine to a rigid frame that falls at a constant speed; half model, no gravity. Reference:
the analytical hydroelastic solution (w_B, p_A, p_C) digitised from Zhang et al. 2021, Fig. 14;
beside it, the panel under Wagner's and the similarity solution's pressure, one way.
"""

from functools import partial

import numpy as np

from fem import Beam, Structure
from scenes import DATA
from scenes import _common as common
from scenes import _wedge as wedge
from warpsph import Case, FSICoupling, Metric, Param, Reference, run_script, scheme_params
from warpsph.app.params import Range, run_params
from warpsph.app.validation.plan import grid

NAME = "elastic-wedge"
DESCRIPTION = "elastic aluminium wedge entering water at 30 m/s (seed paper, case 4.1)"
ANALYTICAL = [
    Reference(series, DATA / f"elastic_wedge_{curve}_analytical.csv",
              "analytical, Zhang et al. 2021 Fig. 14")
    for series, curve in (("w_B", "deflection_B"), ("p_A", "pressure_A"), ("p_C", "pressure_C"))
]
ONE_WAY = [Reference("w_B", DATA / f"elastic_wedge_deflection_B_one_way_{load}.csv",
                     f"panel under {name} pressure, one way (scenes._one_way)")
           for load, name in (("wagner", "Wagner's"), ("similarity", "the similarity solution's"))]
REFERENCES = ANALYTICAL + ONE_WAY
PARAMS = {
    **wedge.wedge_params(c0=wedge.jet_sound_speed(30.0, 10.0)),
    "thickness": Param(0.04, "m", "thickness of the panel"),
    **common.beam_params(E=67.5e9, nu=0.34, rho_s=2700.0, n_elements=60, section="beam"),
    "integrator": Param("hht", "", "the panel's time integrator (fem.newmark): hht, newmark"),
    "keel_height": Param(0.0, "m", "keel above the free surface at t = 0", valid=Range(0, 0.05)),
    "ends": Param("clamped", "", "supports at keel and chine", valid=("clamped", "pinned")),
    "rigid": Param(False, "", "clamp the whole panel: the rigid wedge of the same shape"),
    "dx": Param(0.0075, "m", "particle spacing"),
    **scheme_params(),
    **common.coupling_params(coupling="parallel", load="reaction"),
    "fluid_steps": Param(1, "", "fluid steps per structural step", valid=Range(1, 1000)),
    **run_params(t_end=0.0022, frame_dt=0.00005, series_dt=0.00002),
}
QUICK = {"dx": 0.01, "t_end": 0.0021}
STUDIES = {"section": [{"section": "beam"}, {"section": "plate-strip"}],
           "resolution": [{"dx": 0.01}, {"dx": 0.0075}, {"dx": 0.005}],
           "modelling": [{}, {"panel_length": 0.6 * np.cos(np.radians(10.0))},
                         {"keel_height": 0.005}, {"ends": "pinned"}, {"n_nearest": 12}],
           "wall_layer": grid(shift=[0.0, 0.05], load=["reaction", "sampled"]),
           "sound_speed": [{"c0": c0} for c0 in (1500.0, 2000.0, 3000.0, PARAMS["c0"].default,
                                                  2.0 * PARAMS["c0"].default)]}
SENSORS = {"p_A": 0.0, "p_D": 0.15, "p_B": 0.3, "p_C": 0.45}  # x from the keel, m
framing = wedge.framing  # the renders' view: the wet face close up, the tank


def panel(params: dict) -> tuple[Structure, np.ndarray, np.ndarray]:
    """The panel on its falling frame: the structure, the displacement DOFs of B (mid-span)
    and the panel's normal into the wedge (w_B = d[dofs] · normal)."""
    # --- geometry: the panel's midline, its wet (lower) face, the keel at keel_height -----
    beta, thick = np.radians(params["deadrise_deg"]), params["thickness"]
    length = params["panel_length"]
    inward = np.array([-np.sin(beta), np.cos(beta)])  # panel normal into the wedge
    keel = np.array([0.0, params["keel_height"]])
    mid = keel + np.array([np.zeros(2), [length, length * np.tan(beta)]]) + 0.5 * thick * inward
    # --- materials ------------------------------------------------------------------------
    mat = common.material(params)
    # --- structure: the panel clamped to the frame, or clamped everywhere (rigid) ---------
    beam = Beam.polyline(mid, n_elements=params["n_elements"], thickness=thick, material=mat,
                         plate_strip=common.plate_strip(params))
    clamps = ({lambda x: np.ones(x.shape[1], bool): "clamped"} if params["rigid"]
              else {0: params["ends"], -1: params["ends"]})
    structure = Structure(beam, supports=clamps, integrator=params["integrator"],
                          support_velocity=lambda t: (0.0, -params["speed"]), wet=-1)
    node_b = int(np.argmin(np.abs(beam.nodes[:, 0] - 0.5 * length)))  # B: mid-span
    return structure, beam.node_dofs[node_b, :2], inward


def build(params: dict, device: str = "cpu", threads: int = 1) -> Case:
    # --- geometry, materials, structure: the panel on its frame ---------------------------
    structure, dofs_b, inward = panel(params)
    # --- fluid: the water at rest in its tank ---------------------------------------------
    sim = wedge.wedge_fluid(params, device, threads)
    # --- coupling -------------------------------------------------------------------------
    coupling = FSICoupling(sim, structure, mode=params["coupling"], load=params["load"],
                           n_nearest=params["n_nearest"], fluid_steps=params["fluid_steps"])
    sim.set_walls([wedge.wedge_boundary(coupling.surface_at, params)])
    row = partial(probes, coupling, dofs_b, inward)
    return Case.from_params(NAME, params, sim, row, stepper=coupling, structure=coupling,
                            references=REFERENCES, metrics=partial(metrics, params),
                            description=DESCRIPTION)


# --- probes -------------------------------------------------------------------------------
def probes(coupling: FSICoupling, dofs_b: np.ndarray, inward: np.ndarray) -> dict[str, float]:
    """w_B, the deflection at B (mid-span) normal to the panel, positive into the wedge;
    the sensors' pressures; the vertical force, the load, work and energies of the whole
    wedge."""
    structure = coupling.structure
    pts, nrm, _ = structure.wet_surface()
    p_face, force, p_sensors = wedge.face_load(coupling.probes, pts, nrm, SENSORS)
    return {"w_B": float(structure.d[dofs_b] @ inward), **p_sensors, "F_y": force,
            "F_y_load": 2.0 * float(coupling.force[1]), "work": 2.0 * coupling.work,
            **common.energies(structure, 2.0), "rho_dev_max": coupling.sim.density_check()[0]}


# --- metrics ------------------------------------------------------------------------------
def metrics(params: dict, series: dict) -> list[Metric]:
    """w_B at 1.0, 1.5 and 2.0 ms within 8 %; p_A averaged over 0.3–1.0 ms within 10 %;
    w_B's relative L2 over the run; with the reaction load, the sampled force over it."""
    refs = {r.series: r.load() for r in ANALYTICAL}
    (t_w, w_ref), (t_a, p_ref), t = refs["w_B"], refs["p_A"], series["t"]
    out = [Metric(f"w_B_at_{t_probe * 1e3:.1f}ms", float(np.interp(t_probe, t, series["w_B"])),
                  float(np.interp(t_probe, t_w, w_ref)), 0.08)
           for t_probe in (0.0010, 0.0015, 0.0020) if t[-1] >= t_probe]
    win, ref_win = (t > 0.0003) & (t < 0.0010), (t_a > 0.0003) & (t_a < 0.0010)
    if t[-1] >= 0.0010:
        out.append(Metric("p_A_mean_0.3_1.0ms", float(np.mean(series["p_A"][win])),
                          float(np.mean(p_ref[ref_win])), 0.10))
    if params["load"] == "reaction":
        out.append(wedge.load_agreement(series, params["speed"] * t >= 3.0 * params["dx"],
                                        "F_y_load"))
    cmp = common.rel_l2(series, ANALYTICAL[0])
    out.append(Metric("w_B_rel_L2", cmp["rel_l2"] if cmp else float("nan"), 0.0, 1.0,
                      relative=False, informative=True, note="relative L2 over the run"))
    return out


if __name__ == "__main__":
    run_script(__file__)
