"""Direct dynamics timing against Exudyn and MuJoCo.

Problems
--------
* the regular four-bar of tests/test_simulate.py (``seeds_four_bar(ground=0.17)``: crank 0.04,
  coupler 0.13, rocker 0.09, ground 0.17 m; 2, 3, 4 kg; 0.2, 0.3, 0.4 kg·m² about the centres
  of mass at the link mid-points; gravity (0, -9.81) m/s²), 1 N·m on the crank, from rest at
  crank 90°, for 2 s.  Error: final crank angle against a tight reference
  (``simulate_one_dof`` at rtol 1e-12, atol 1e-14), rad.
* Andrews' squeezing mechanism (examples/andrews.yaml) to 0.03 s.  Error: the largest relative
  error of the seven test-set angles against ``make_andrews.REFERENCE``.

Solvers
-------
* kinematica ``simulate``, the public entry as a user calls it (its automatic choice: minimal
  coordinates, compiled, on the four-bar; the DAE on Andrews' file, which has no driver), and
  ``simulate(method="dae")`` (augmented DAE + projection, DOP853: the old default), ``simulate_one_dof``
  (Eksergian, DOP853 via solve_ivp), ``sim_fast.simulate_four_bar_fast`` (compiled
  closed-form four-bar kernel + compiled DOP853; four-bars only) and
  ``sim_fast.simulate_tabulated`` (Eksergian coefficients as Fourier series over one turn of
  the driver, from the kinematic sweep, + compiled DOP853; any one-driver mechanism with
  pose-dependent loads).  Andrews' file has no driver: the minimal-coordinate rows add an
  angle driver at O (beta) with zero effort; the other angles come from the sweep at the
  final beta.
* Exudyn: NodeRigidBody2D / ObjectRigidBody2D at the centres of mass, ObjectJointRevolute2D for
  every pin (a compound pin of n links as n-1 joints), LoadMassProportional for gravity,
  LoadTorqueVector for torques, ObjectConnectorSpringDamper for Andrews' spring; the implicit
  generalized-alpha solver (index 3, spectral radius 1, tight Newton tolerances), fixed steps.
  (Exudyn's explicit integrators do not take algebraic joints.)
* MuJoCo: a spanning tree of hinge joints (axis z) from the ground, the remaining pins as
  ``equality connect`` constraints with stiff solref/solimp, gravity in -y, torques by
  ``xfrc_applied`` / ``qfrc_applied``, Andrews' spring as a spatial tendon; RK4, fixed steps.

The peers are built from the same compiled kinematica Mechanism (bodies, pins, loads), so
the three packages see the same model.  Wall times exclude model building; the first call of
the compiled kinematica kernel (numba compilation, cached on disk) is done before timing.

    python benchmarks/bench_simulate.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "tests"))

from kinematica.model.mechanism import (
    GROUND,
    AngleDriver,
    BodyTorque,
    Revolute,
    SpringDamper,
)


def timed(fn, repeat=1):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


# ============================================================== a neutral description of the model


def describe(mech, efforts):
    """Bodies (global cg in the sketch, mass, inertia), pins, torques, springs of a revolute-only
    Mechanism in the sketch; ``efforts``: driver name -> constant torque (dropped drivers)."""
    bodies = []
    for b in mech.bodies:
        cg = np.array(b.origin, float) + np.array(b.cg or (0.0, 0.0), float)
        bodies.append({"name": b.name, "cg": cg, "origin": np.array(b.origin, float), "m": b.mass, "J": b.inertia})
    pins = []
    for j in mech.joints:
        if not isinstance(j, Revolute):
            raise ValueError(f"peers: only revolute joints ({j.name} is {type(j).__name__})")
        pins.append({"name": j.name, "i": j.i, "j": j.j, "at": np.array(j.at, float)})
    torques = []  # (body, value) on moving bodies
    springs = []
    for ld in mech.loads:
        if isinstance(ld, BodyTorque) and ld.function is None:
            torques.append((ld.body, float(ld.value)))
        elif isinstance(ld, SpringDamper):

            def glob(b, loc):
                return np.array(loc, float) if b == GROUND else bodies[b]["origin"] + np.array(loc, float)

            springs.append(
                {
                    "a": ld.body_a,
                    "pa": glob(ld.body_a, ld.local_a),
                    "b": ld.body_b,
                    "pb": glob(ld.body_b, ld.local_b),
                    "k": ld.stiffness,
                    "c": ld.damping,
                    "l0": ld.free_length,
                }
            )
        else:
            raise ValueError(f"peers: load {ld.name} ({type(ld).__name__})")
    for d in mech.drivers:
        u = efforts.get(d.name, 0.0)
        if not isinstance(d, AngleDriver):
            raise ValueError("peers: angle drivers only")
        if d.j != GROUND:
            torques.append((d.j, u))
        if d.i != GROUND:
            torques.append((d.i, -u))
    return {"bodies": bodies, "pins": pins, "torques": torques, "springs": springs, "gravity": tuple(mech.gravity)}


# ============================================================== Exudyn


def exudyn_run(model, t_end, h, spectral_radius=1.0):
    """Returns the rotations of the bodies from the sketch at t_end (rad) and the wall time of the solve."""
    import exudyn as exu
    import exudyn.itemInterface as ii

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    og = mbs.AddObject(ii.ObjectGround(referencePosition=[0, 0, 0]))
    nodes, objs = [], []
    for b in model["bodies"]:
        n = mbs.AddNode(
            ii.NodeRigidBody2D(referenceCoordinates=[b["cg"][0], b["cg"][1], 0.0], initialVelocities=[0.0, 0.0, 0.0])
        )
        o = mbs.AddObject(ii.ObjectRigidBody2D(nodeNumber=n, physicsMass=b["m"], physicsInertia=b["J"]))
        nodes.append(n)
        objs.append(o)

    def marker(body, p):
        if body == GROUND:
            return mbs.AddMarker(ii.MarkerBodyPosition(bodyNumber=og, localPosition=[p[0], p[1], 0.0]))
        c = model["bodies"][body]["cg"]
        return mbs.AddMarker(
            ii.MarkerBodyPosition(bodyNumber=objs[body], localPosition=[p[0] - c[0], p[1] - c[1], 0.0])
        )

    for p in model["pins"]:
        mbs.AddObject(ii.ObjectJointRevolute2D(markerNumbers=[marker(p["i"], p["at"]), marker(p["j"], p["at"])]))
    gx, gy = model["gravity"]
    if gx or gy:
        for o in objs:
            mk = mbs.AddMarker(ii.MarkerBodyMass(bodyNumber=o))
            mbs.AddLoad(ii.LoadMassProportional(markerNumber=mk, loadVector=[gx, gy, 0.0]))
    for body, u in model["torques"]:
        mk = mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=objs[body]))
        mbs.AddLoad(ii.LoadTorqueVector(markerNumber=mk, loadVector=[0.0, 0.0, u]))
    for s in model["springs"]:
        mbs.AddObject(
            ii.ObjectConnectorSpringDamper(
                markerNumbers=[marker(s["a"], s["pa"]), marker(s["b"], s["pb"])],
                stiffness=s["k"],
                damping=s["c"],
                referenceLength=s["l0"],
            )
        )
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = t_end
    ss.timeIntegration.numberOfSteps = round(t_end / h)
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    ss.timeIntegration.newton.relativeTolerance = 1e-12
    ss.timeIntegration.newton.absoluteTolerance = 1e-14
    ss.solutionSettings.writeSolutionToFile = False
    wall, _ = timed(lambda: exu.SolveDynamic(mbs, ss, solverType=exu.DynamicSolverType.GeneralizedAlpha))
    phi = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates)[2] for n in nodes])
    return wall, phi


# ============================================================== MuJoCo


def _f(x):
    return repr(float(x))


def mujoco_xml(model, h, solref, solimp):
    """A spanning tree of hinges from the ground; the other pins as equality connect."""
    nb = len(model["bodies"])
    children = {GROUND: []}
    tree_pin = {}
    seen = {GROUND}
    frontier = [GROUND]
    loop = []
    pins = model["pins"]
    used = set()
    while frontier:
        nxt = []
        for parent in frontier:
            for k, p in enumerate(pins):
                if k in used:
                    continue
                if parent in (p["i"], p["j"]):
                    other = p["j"] if p["i"] == parent else p["i"]
                    if other in seen:
                        continue
                    used.add(k)
                    seen.add(other)
                    tree_pin[other] = (parent, p["at"])
                    children.setdefault(parent, []).append(other)
                    nxt.append(other)
        frontier = nxt
    loop = [p for k, p in enumerate(pins) if k not in used]
    if len(seen) != nb + 1:
        raise ValueError("MuJoCo: the pins do not connect every body to the ground")
    frame = {GROUND: np.zeros(2)}

    def body_xml(b, depth):
        parent, at = tree_pin[b]
        frame[b] = at
        rel = at - frame[parent]
        B = model["bodies"][b]
        c = B["cg"] - at
        J = B["J"]
        pad = "  " * depth
        s = (
            f'{pad}<body name="b{b}" pos="{_f(rel[0])} {_f(rel[1])} 0">\n'
            f'{pad}  <joint name="j{b}" type="hinge" axis="0 0 1"/>\n'
            f'{pad}  <inertial pos="{_f(c[0])} {_f(c[1])} 0" mass="{_f(B["m"])}" diaginertia="{_f(J / 2)} {_f(J / 2)} {_f(J)}"/>\n'
        )
        for sp in model["springs"]:
            for end in ("a", "b"):
                if sp[end] == b:
                    p = sp["p" + end] - at
                    s += f'{pad}  <site name="s{id(sp)}{end}" pos="{_f(p[0])} {_f(p[1])} 0"/>\n'
        for ch in children.get(b, []):
            s += body_xml(ch, depth + 1)
        return s + f"{pad}</body>\n"

    world = ""
    for sp in model["springs"]:
        for end in ("a", "b"):
            if sp[end] == GROUND:
                p = sp["p" + end]
                world += f'    <site name="s{id(sp)}{end}" pos="{_f(p[0])} {_f(p[1])} 0"/>\n'
    for ch in children[GROUND]:
        world += body_xml(ch, 2)
    eq = ""
    for p in loop:
        i, j = p["i"], p["j"]
        if i == GROUND:
            i, j = j, i
        anchor = p["at"] - frame[i]
        b2 = "world" if j == GROUND else f"b{j}"
        eq += (
            f'    <connect body1="b{i}" body2="{b2}" anchor="{_f(anchor[0])} {_f(anchor[1])} 0" '
            f'solref="{solref}" solimp="{solimp}"/>\n'
        )
    tendons = ""
    for sp in model["springs"]:
        tendons += (
            f'    <spatial stiffness="{_f(sp["k"])}" damping="{_f(sp["c"])}" springlength="{_f(sp["l0"])}">'
            f'<site site="s{id(sp)}a"/><site site="s{id(sp)}b"/></spatial>\n'
        )
    gx, gy = model["gravity"]
    return (
        f'<mujoco>\n  <compiler angle="radian"/>\n'
        f'  <option timestep="{_f(h)}" gravity="{_f(gx)} {_f(gy)} 0" integrator="RK4" tolerance="1e-12" iterations="100">\n'
        f'    <flag contact="disable" refsafe="disable"/>\n  </option>\n'
        f"  <worldbody>\n{world}  </worldbody>\n"
        f"  <equality>\n{eq}  </equality>\n"
        + (f"  <tendon>\n{tendons}  </tendon>\n" if tendons else "")
        + "</mujoco>\n"
    ), tree_pin


def mujoco_run(model, t_end, h, solref="0.00002 1", solimp="0.9999 0.9999 0.0001 0.5 2"):
    import mujoco

    xml, tree_pin = mujoco_xml(model, h, solref, solimp)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    nb = len(model["bodies"])
    for body, u in model["torques"]:
        d.xfrc_applied[m.body(f"b{body}").id, 5] += u
    n = round(t_end / h)

    def run():
        for _ in range(n):
            mujoco.mj_step(m, d)

    wall, _ = timed(run)
    q = {b: float(d.qpos[m.joint(f"j{b}").qposadr[0]]) for b in range(nb)}

    def rot(b):
        return 0.0 if b == GROUND else q[b] + rot(tree_pin[b][0])

    return wall, np.array([rot(b) for b in range(nb)])


# ============================================================== main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer and looser settings (a smoke run, ~1 min)")
    args = ap.parse_args(argv)
    quick = args.quick

    import make_andrews as MA

    from kinematica import compile_mechanism, load_mechanism
    from kinematica.dynamics.sim_fast import (
        pose,
        simulate_four_bar_fast,
        simulate_tabulated,
        tabulate,
    )
    from kinematica.dynamics.simulate import simulate, simulate_one_dof
    from kinematica.model import spec_from_data
    from test_simulate import seeds_four_bar

    rows = []

    def row(problem, solver, wall, err, note=""):
        rows.append((problem, solver, wall, err, note))

    # ------------------------------------------------ four-bar
    fb = seeds_four_bar(ground=0.17)
    crank = fb.body_index("crank")
    th_sketch = fb.bodies[crank].reference_angle
    w, ref_res = timed(lambda: simulate_one_dof(fb, 2.0, effort=1.0, rtol=1e-12, atol=1e-14))
    ref = ref_res.theta[-1]
    P = "four-bar 2 s"
    row(P, "reference: kinematica simulate_one_dof rtol=1e-12", w, 0.0, f"theta(2 s) = {ref:.12f} rad")
    simulate_four_bar_fast(fb, 0.01, effort=1.0)  # compile (cached on disk)
    for rtol in (1e-10,) if quick else (1e-8, 1e-10, 1e-12):
        w, r = timed(
            lambda rtol=rtol: simulate_four_bar_fast(fb, 2.0, effort=1.0, rtol=rtol, atol=rtol * 1e-2), repeat=5
        )
        row(P, f"kinematica sim_fast (numba DOP853) rtol={rtol:g}", w, abs(r.theta[-1] - ref))
    wt, tab = timed(lambda: tabulate(fb))
    row(P, "kinematica sim_fast tabulate (Fourier, once)", wt, float("nan"), f"{tab.n_samples} samples")
    simulate_tabulated(fb, 0.01, effort=1.0, table=tab)
    for rtol in (1e-10,) if quick else (1e-8, 1e-10, 1e-12):
        w, r = timed(
            lambda rtol=rtol: simulate_tabulated(fb, 2.0, effort=1.0, table=tab, rtol=rtol, atol=rtol * 1e-2), repeat=5
        )
        row(P, f"kinematica sim_fast tabulated rtol={rtol:g}", w, abs(r.theta[-1] - ref), f"+ tabulate: {w + wt:.4f} s")
    for rtol in (1e-10,) if quick else (1e-8, 1e-10):
        w, r = timed(lambda rtol=rtol: simulate_one_dof(fb, 2.0, effort=1.0, rtol=rtol, atol=rtol * 1e-2))
        row(P, f"kinematica simulate_one_dof rtol={rtol:g}", w, abs(r.theta[-1] - ref))
    simulate(fb, 0.01, efforts={"crank": 1.0})  # compile (cached on disk)
    for rtol in (1e-10,) if quick else (1e-8, 1e-10, 1e-12):
        w, r = timed(lambda rtol=rtol: simulate(fb, 2.0, efforts={"crank": 1.0}, rtol=rtol, atol=rtol * 1e-2), repeat=5)
        row(P, f"kinematica simulate rtol={rtol:g}", w, abs(r.body_state("crank")["angle"][-1] - ref), r.formulation)
    for rtol in (1e-8,) if quick else (1e-8, 1e-10):
        w, r = timed(
            lambda rtol=rtol: simulate(fb, 2.0, efforts={"crank": 1.0}, rtol=rtol, atol=rtol * 1e-2, method="dae")
        )
        row(
            P,
            f"kinematica simulate method=dae rtol={rtol:g}",
            w,
            abs(r.body_state("crank")["angle"][-1] - ref),
            "the old default",
        )
    model = describe(fb, {"crank": 1.0})
    try:
        for h in (1e-3,) if quick else (1e-3, 1e-4):
            w, phi = exudyn_run(model, 2.0, h)
            row(P, f"Exudyn GeneralizedAlpha h={h:g}", w, abs(th_sketch + phi[crank] - ref))
    except Exception as exc:  # noqa: BLE001
        row(P, "Exudyn", float("nan"), float("nan"), f"failed: {exc}")
    try:
        for h in (1e-4,) if quick else (1e-4, 1e-5):
            w, phi = mujoco_run(model, 2.0, h, solref=f"{4 * h!r} 1")
            row(P, f"MuJoCo RK4 h={h:g} connect solref={4 * h:g}", w, abs(th_sketch + phi[crank] - ref))
    except Exception as exc:  # noqa: BLE001
        row(P, "MuJoCo", float("nan"), float("nan"), f"failed: {exc}")

    # ------------------------------------------------ Andrews
    an = load_mechanism(ROOT / "examples" / "andrews.yaml")
    aref = np.array(list(MA.REFERENCE.values()))

    def aerr(phi):
        q = np.zeros(an.nq)
        q[2::3] = phi
        return float(np.max(np.abs(MA.angles(q, an) - aref) / np.abs(aref)))

    P = "Andrews 0.03 s"
    for rtol in (1e-7,) if quick else (1e-7, 1e-9):
        w, r = timed(lambda rtol=rtol: simulate(an, 0.03, rtol=rtol, atol=1e-13))
        row(P, f"kinematica simulate rtol={rtol:g}", w, aerr(r.q[-1, 2::3]), f"{r.formulation} (no driver)")
    # the minimal-coordinate paths need the coordinate: a driver at O (beta), its effort 0
    spec = an.spec.model_dump(mode="json")
    spec["drivers"] = {
        "beta": {"type": "angle", "joint": "O", "motion": {"type": "constant_speed", "speed": "1 rad/s"}}
    }
    md = compile_mechanism(spec_from_data(spec))

    def one_dof_err(theta):
        return aerr(pose(md, theta)[2::3])

    for rtol in (1e-10,) if quick else (1e-8, 1e-10, 1e-12):
        w, r = timed(lambda rtol=rtol: simulate(md, 0.03, rtol=rtol, atol=rtol * 1e-2, t_eval=[0.0, 0.03]))
        row(
            P,
            f"kinematica simulate rtol={rtol:g} (+ driver beta)",
            w,
            aerr(r.q[-1, 2::3]),
            f"{r.formulation}, tabulates per call",
        )
    for rtol in (1e-9,) if quick else (1e-9, 1e-11):
        w, r = timed(lambda rtol=rtol: simulate_one_dof(md, 0.03, rtol=rtol, atol=1e-13))
        row(P, f"kinematica simulate_one_dof rtol={rtol:g}", w, one_dof_err(r.theta[-1]), "driver beta added")
    wt, tab = timed(lambda: tabulate(md))
    row(P, "kinematica sim_fast tabulate (Fourier, once)", wt, float("nan"), f"{tab.n_samples} samples")
    simulate_tabulated(md, 0.001, table=tab)
    for rtol in (1e-10,) if quick else (1e-8, 1e-10, 1e-12):
        w, r = timed(lambda rtol=rtol: simulate_tabulated(md, 0.03, table=tab, rtol=rtol, atol=rtol * 1e-2), repeat=5)
        row(
            P,
            f"kinematica sim_fast tabulated rtol={rtol:g}",
            w,
            one_dof_err(r.theta[-1]),
            f"+ tabulate: {w + wt:.4f} s",
        )
    amodel = describe(an, {})
    try:
        for h in (1e-5,) if quick else (1e-5, 1e-6):
            w, phi = exudyn_run(amodel, 0.03, h)
            row(P, f"Exudyn GeneralizedAlpha h={h:g}", w, aerr(phi))
    except Exception as exc:  # noqa: BLE001
        row(P, "Exudyn", float("nan"), float("nan"), f"failed: {exc}")
    try:
        for h in (1e-6,) if quick else (1e-6, 1e-7):
            w, phi = mujoco_run(amodel, 0.03, h, solref=f"{4 * h!r} 1")
            row(P, f"MuJoCo RK4 h={h:g} connect solref={4 * h:g}", w, aerr(phi))
    except Exception as exc:  # noqa: BLE001
        row(P, "MuJoCo", float("nan"), float("nan"), f"failed: {exc}")

    # ------------------------------------------------ table
    import exudyn
    import mujoco

    print(f"kinematica vs Exudyn {exudyn.__version__} / MuJoCo {mujoco.__version__}" + (" (--quick)" if quick else ""))
    print("error: four-bar |crank angle - reference| at 2 s (rad); Andrews max relative error of the 7 angles")
    print("ratio: wall time / wall time of the fastest kinematica row of the problem")
    print(f"{'problem':15s} {'solver':52s} {'wall [s]':>9s} {'ratio':>8s} {'error':>9s}  note")
    for prob in dict.fromkeys(r[0] for r in rows):
        mine = [r[2] for r in rows if r[0] == prob and r[1].startswith("kinematica") and np.isfinite(r[2])]
        base = min(mine) if mine else float("nan")
        for p, s, w, e, note in rows:
            if p == prob:
                print(f"{p:15s} {s:52s} {w:9.4f} {w / base:8.3g} {e:9.2e}  {note}")


if __name__ == "__main__":
    main()
