"""Lid-driven cavity: Augur's gas node against OpenFOAM v1912 icoFoam.

Both run the unit-square cavity (lid speed 1, nu = 1/Re) on the same
n x n x 1 grid (one cell deep, `empty` front/back in OpenFOAM), with the same
time step and step count, from rest. The Augur side runs the project's case
cases/cavity-re<Re>/case.toml (its grid, dt and step count are the defaults;
--steps-* changes end_time only), or a case written here where there is none. For each the
script prints the wall time and the centreline error against Ghia, Ghia &
Shin (1982), tables I and II.

icoFoam settings: PISO with 2 correctors, Euler, Gauss linear convection and
the cavity tutorial's solvers (p: PCG/DIC, tolerance 1e-6, relTol 0.05, final
corrector relTol 0; U: symGaussSeidel to 1e-5). Its wall time is that of the
icoFoam process alone (blockMesh excluded); OpenFOAM's own ClockTime is shown
beside it. Augur's wall time is the coupler's stepping-loop time from
summary.json.

Usage: scripts/cavity-vs-icofoam [--re 100,1000] [--n 129] [--dt D]
       [--steps-100 N] [--steps-1000 N] [--out DIR] [--skip-augur] [--augurfoam]
       [--openfoam-node] [--write-every N]
"""
import argparse
import json
import os
import re as re_mod
import subprocess
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foam_case  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COUPLER = os.path.join(os.environ.get("AUGUR_BIN_DIR", os.path.join(ROOT, "target", "release")), "coupler")

# Ghia, Ghia & Shin, J. Comput. Phys. 48 (1982) 387-411. Table I: u along the
# vertical line through the geometric centre (x = 0.5); table II: v along the
# horizontal line (y = 0.5). Wall points (y or x = 0 and 1) are left out: they
# are boundary values, not results.
GHIA_Y = [0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
          0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547]
GHIA_U = {
    100: [0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581,
          -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717],
    1000: [0.65928, 0.57492, 0.51117, 0.46604, 0.33304, 0.18719, 0.05702, -0.06080,
           -0.10648, -0.27805, -0.38289, -0.29730, -0.22220, -0.20196, -0.18109],
}
GHIA_X = [0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
          0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625]
GHIA_V = {
    100: [-0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454,
          0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233],
    1000: [-0.21388, -0.27669, -0.33714, -0.39188, -0.51550, -0.42665, -0.31966, 0.02526,
           0.32235, 0.33075, 0.37095, 0.32627, 0.30353, 0.29012, 0.27485],
}
LID = 1.0


def centrelines(u, v, n):
    """u(y) on x = 0.5 and v(x) on y = 0.5 from cell-centred n x n fields (x
    fastest). n odd: the centrelines pass through the middle cell column/row.
    Returns (y, u_line), (x, v_line) with the wall values appended so that
    points between the last centre and the wall interpolate linearly."""
    if n % 2 == 0:
        mid_u = 0.5 * (u.reshape(n, n)[:, n // 2 - 1] + u.reshape(n, n)[:, n // 2])
        mid_v = 0.5 * (v.reshape(n, n)[n // 2 - 1, :] + v.reshape(n, n)[n // 2, :])
    else:
        mid_u = u.reshape(n, n)[:, n // 2]
        mid_v = v.reshape(n, n)[n // 2, :]
    c = (np.arange(n) + 0.5) / n
    y = np.concatenate(([0.0], c, [1.0]))
    return (y, np.concatenate(([0.0], mid_u, [LID]))), (y, np.concatenate(([0.0], mid_v, [0.0])))


def ghia_error(u, v, n, re):
    """(max, rms) of |u - u_Ghia| and |v - v_Ghia| over tabulated interior points, / lid speed."""
    (y, ul), (x, vl) = centrelines(u, v, n)
    du = np.interp(GHIA_Y, y, ul) - np.array(GHIA_U[re])
    dv = np.interp(GHIA_X, x, vl) - np.array(GHIA_V[re])
    d = np.concatenate((du, dv)) / LID
    return {"u_max": float(np.max(np.abs(du)) / LID), "v_max": float(np.max(np.abs(dv)) / LID),
            "max": float(np.max(np.abs(d))), "rms": float(np.sqrt(np.mean(d * d)))}


def run_icofoam(work, n, re, dt, steps, app="icoFoam", write_every=None):
    case = os.path.join(work, f"{app}-re{re}")
    if os.path.exists(case):
        subprocess.run(["rm", "-rf", case], check=True)
    foam_case.write_cavity_case(case, n, 1.0 / re, dt, steps, LID, app, write_every)
    foam_case.run(["blockMesh"], case, "log.blockMesh")
    wall = foam_case.run([app], case, f"log.{app}")
    _, clock = foam_case.execution_time(os.path.join(case, f"log.{app}"))
    history = []
    for d in foam_case.time_dirs(case):
        U = foam_case.read_internal_field(os.path.join(d, "U"))
        history.append((os.path.basename(d), ghia_error(U[:, 0], U[:, 1], n, re)))
    return {"wall_s": wall, "clock_s": clock, "u": U[:, 0], "v": U[:, 1], "dir": case,
            "history": history}


# --- Augur side ---------------------------------------------------------------
# The gas-only cavity case for the coupler (keys of coupler/src/case/raw.rs):
# walls, the lid as a moving wall, slip front/back one cell apart (the same
# as OpenFOAM's `empty`), central ("linear") convection as icoFoam's Gauss
# linear, the pressure solved to the same 1e-6.
def augur_case_toml(n, re, dt, steps):
    h = 1.0 / n
    return f"""# written by scripts/cavity_vs_icofoam.py: lid-driven cavity, Re {re}
[case]
name = "cavity-re{re}"
[run]
end_time = {dt * steps!r}
coupling_interval = {dt!r}
gravity = [0.0, 0.0, 0.0]
snapshot_every = 0
step_timeout = 600.0
[coupling.grid]
origin = [0.0, 0.0, 0.0]
spacing = [{h!r}, {h!r}, {h!r}]
cells = [{n}, {n}, 1]
[gas]
density = 1.0
viscosity = {1.0 / re!r}
convection = "linear"
pressure_tolerance = 1e-6
[gas.boundaries]
xmin = {{ type = "wall" }}
xmax = {{ type = "wall" }}
ymin = {{ type = "wall" }}
ymax = {{ type = "moving-wall", velocity = [{LID!r}, 0.0, 0.0] }}
zmin = {{ type = "slip" }}
zmax = {{ type = "slip" }}
"""


def openfoam_bin_dir(work):
    """A bin folder whose `gas-node` is `openfoam-node`: the coupler starts
    it in the gas role (until the case key gas.solver = "openfoam" does so)."""
    d = os.path.join(work, "openfoam-bin")
    os.makedirs(d, exist_ok=True)
    real = os.path.dirname(COUPLER)
    for name, target in (("gas-node", "openfoam-node"), ("dem-node", "dem-node"), ("coupler", "coupler")):
        link = os.path.join(d, name)
        if os.path.lexists(link):
            os.remove(link)
        os.symlink(os.path.join(real, target), link)
    return d


def project_case(re):
    """cases/cavity-re<Re>/case.toml, if the project has it."""
    p = os.path.join(ROOT, "cases", f"cavity-re{re}", "case.toml")
    return p if os.path.isfile(p) else None


def case_text(n, re, dt, steps):
    """The project's cavity case with end_time set to dt * steps (its
    coupling interval must be dt), else the case written here."""
    p = project_case(re)
    if p is None:
        return augur_case_toml(n, re, dt, steps)
    text = open(p).read()
    run = tomllib.loads(text)["run"]
    cells = tomllib.loads(text)["coupling"]["grid"]["cells"]
    if run["coupling_interval"] != dt or cells != [n, n, 1]:
        sys.exit(f"cavity-vs-icofoam: {p} has dt {run['coupling_interval']} and cells {cells}; "
                 f"asked for dt {dt} and {n} x {n} x 1 (drop --dt/--n to use the case's)")
    text, k = re_mod.subn(r"(?m)^end_time = .*$", f"end_time = {dt * steps!r}", text)
    text = re_mod.sub(r"(?m)^\[verification\][\s\S]*?(?=^\[|\Z)", "", text)
    return text


def run_augur(work, n, re, dt, steps, openfoam=False):
    """Run the gas node alone through the coupler; read <out>/gas_final.csv
    (columns x,y,z,u,v,w,p per cell, x fastest) and summary.json."""
    tag = "openfoam-node" if openfoam else "augur"
    case = os.path.join(work, f"{tag}-re{re}.toml")
    out = os.path.join(work, f"{tag}-re{re}")
    with open(case, "w") as f:
        f.write(case_text(n, re, dt, steps))
    env = dict(os.environ)
    if openfoam:
        env["AUGUR_BIN_DIR"] = openfoam_bin_dir(work)
    r = subprocess.run([COUPLER, "run", case, "--out", out, "--quiet"], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise RuntimeError(f"coupler run {case} exited {r.returncode}:\n{r.stderr[-2000:]}")
    data = np.genfromtxt(os.path.join(out, "gas_final.csv"), delimiter=",", names=True)
    if data.shape[0] != n * n:
        raise RuntimeError(f"{out}/gas_final.csv has {data.shape[0]} rows, expected {n * n}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    return {"wall_s": float(summary["wall_time_s"]["stepping"]), "u": data["u"], "v": data["v"], "dir": out}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--re", default="100,1000")
    ap.add_argument("--n", type=int, default=None, help="cells per side (default: the case's, else 129)")
    ap.add_argument("--dt", type=float, default=None, help="time step (default: the case's, else 0.005)")
    ap.add_argument("--steps-100", type=int, default=None, help="steps at Re 100 (default: the case's, else 2000)")
    ap.add_argument("--steps-1000", type=int, default=None, help="steps at Re 1000 (default: the case's, else 8000)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "cavity-vs-icofoam"))
    ap.add_argument("--write-every", type=int, default=None,
                    help="icoFoam writes every this many steps; the Ghia error of each is printed (steady-state check)")
    ap.add_argument("--skip-augur", action="store_true", help="run only the OpenFOAM side")
    ap.add_argument("--augurfoam", action="store_true", help="also run augurFoam standalone (eps = 1, K = 0)")
    ap.add_argument("--openfoam-node", action="store_true",
                    help="also run the coupler with openfoam-node as the gas node (augurFoam through files)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for re in [int(s) for s in a.re.split(",")]:
        if re not in GHIA_U:
            sys.exit(f"cavity-vs-icofoam: --re {re}: Ghia's tables exist for 100 and 1000 only")
        steps, dt, n = (a.steps_100 if re == 100 else a.steps_1000), a.dt, a.n
        pc = project_case(re)
        if pc:
            c = tomllib.load(open(pc, "rb"))
            dt = dt or c["run"]["coupling_interval"]
            n = n or c["coupling"]["grid"]["cells"][0]
            steps = steps or round(c["run"]["end_time"] / c["run"]["coupling_interval"])
        dt, n = dt or 0.005, n or 129
        steps = steps or (2000 if re == 100 else 8000)
        runs = [("icoFoam", run_icofoam(a.out, n, re, dt, steps, write_every=a.write_every))]
        if a.write_every:
            for t, e in runs[0][1]["history"]:
                print(f"Re {re} icoFoam t = {t}: Ghia max error {e['max']:.4f}, rms {e['rms']:.4f}")
        if a.augurfoam:
            runs.append(("augurFoam", run_icofoam(a.out, n, re, dt, steps, app="augurFoam")))
        if not a.skip_augur:
            runs.append(("augur gas-node", run_augur(a.out, n, re, dt, steps)))
        if a.openfoam_node:
            runs.append(("openfoam-node", run_augur(a.out, n, re, dt, steps, openfoam=True)))
        ref = runs[0][1]
        for name, r in runs:
            e = ghia_error(r["u"], r["v"], n, re)
            diff = np.sqrt(np.sum((r["u"] - ref["u"]) ** 2 + (r["v"] - ref["v"]) ** 2)
                           / np.sum(ref["u"] ** 2 + ref["v"] ** 2))
            rows.append((re, steps, name, r["wall_s"], r.get("clock_s", float("nan")), e, diff, dt, n))
    print(f"lid-driven cavity, lid speed {LID}, from rest; Ghia error over the 15 interior points per centreline")
    print(f"{'Re':>5} {'n':>4} {'dt':>7} {'steps':>6} {'solver':<15} {'wall s':>8} {'OF clock':>8} "
          f"{'max|du|':>8} {'max|dv|':>8} {'max err':>8} {'rms err':>8} {'L2 vs ico':>9}")
    for re, steps, name, wall, clock, e, diff, dt, n in rows:
        print(f"{re:>5} {n:>4} {dt:>7} {steps:>6} {name:<15} {wall:8.2f} {clock:8.2f} {e['u_max']:8.4f} "
              f"{e['v_max']:8.4f} {e['max']:8.4f} {e['rms']:8.4f} {diff:9.2e}")
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump([{"re": re, "steps": s, "dt": dt, "n": n, "solver": nm, "wall_s": w,
                    "openfoam_clock_s": c, "ghia": e, "rel_l2_vs_icofoam": d}
                   for re, s, nm, w, c, e, d, dt, n in rows], f, indent=1)
    for re, steps, name, wall, _, e, *_ in rows:
        if name == "augur gas-node":
            ico = next(r for r in rows if r[0] == re and r[2] == "icoFoam")
            ok = wall <= 0.5 * ico[3] and e["max"] <= ico[5]["max"]
            print(f"Re {re}: Augur {wall / ico[3]:.2f} x icoFoam's wall time, error "
                  f"{e['max']:.4f} vs {ico[5]['max']:.4f}: target {'met' if ok else 'NOT met'}")


if __name__ == "__main__":
    main()
