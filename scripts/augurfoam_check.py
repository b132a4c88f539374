"""Standalone checks of augurFoam (gas-node/openfoam) against icoFoam.

Plays the coupler's side of the marker-file hand-over (exchange.H) without
Rust, on a small lid-driven cavity:
  1. eps = 1, Ksl = 0, S = 0, coupled mode (fields re-read every step):
     U and p must equal icoFoam's after the same steps (bit for bit is
     expected: every extra operation multiplies by 1 or adds 0);
  2. eps = 0.5 uniform and constant: eps cancels from model A, so U must
     equal icoFoam's to round-off (relative L2 < 1e-9);
  3. a `go` marker with the wrong step: `failed` marker, exit 1;
  4. no `go` within -timeout 1: `failed` marker naming the wait, exit 1.
Exit 0 when all pass. Usage: scripts/augurfoam-check [--out DIR] [--n 33] [--steps 50]
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foam_case as fc  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATCHES = ("movingWall", "fixedWalls")


def write_marker(d, name, text):
    tmp = os.path.join(d, name + ".tmp")
    with open(tmp, "w") as f:
        f.write(text)
    os.rename(tmp, os.path.join(d, name))


def wait_marker(d, names, proc, timeout):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        for n in names:
            p = os.path.join(d, n)
            if os.path.exists(p):
                text = open(p).read()
                os.remove(p)
                return n, dict(line.split(" ", 1) for line in text.splitlines() if " " in line)
        if proc.poll() is not None and not any(os.path.exists(os.path.join(d, n)) for n in names):
            raise RuntimeError(f"augurFoam exited {proc.returncode} while waiting for {names}")
        time.sleep(1e-4)
    raise RuntimeError(f"timeout waiting for {names} in {d}")


def write_coupling_fields(folder, n_cells, eps):
    zg = {p: {"type": "zeroGradient"} for p in PATCHES}
    zg["frontAndBack"] = {"type": "empty"}
    e = np.full(n_cells, eps)
    z3 = np.zeros((n_cells, 3))
    fc.write_dict(f"{folder}/eps", "volScalarField", "eps", fc.field_file("[0 0 0 0 0 0 0]", e, zg, False))
    fc.write_dict(f"{folder}/Ksl", "volScalarField", "Ksl", fc.field_file("[1 -3 -1 0 0 0 0]", np.zeros(n_cells), zg, False))
    fc.write_dict(f"{folder}/Us", "volVectorField", "Us", fc.field_file("[0 1 -1 0 0 0 0]", z3, zg, True))
    fc.write_dict(f"{folder}/S", "volVectorField", "S", fc.field_file("[1 -2 -2 0 0 0 0]", z3, zg, True))


def coupled_run(case, n, steps, eps, extra_args=(), wrong_step=False, send_go=True):
    """Run augurFoam in coupled mode on `case`; returns (proc returncode, markers seen, last folder)."""
    ex = os.path.join(case, "augur")
    os.makedirs(ex)
    write_coupling_fields(os.path.join(case, "0"), n * n, eps)
    log = open(os.path.join(case, "log.augurFoam"), "w")
    proc = subprocess.Popen(["augurFoam", "-exchange", ex, *extra_args], cwd=case, stdout=log, stderr=subprocess.STDOUT)
    try:
        kind, info = wait_marker(ex, ["ready", "failed"], proc, 60)
        if kind != "ready":
            raise RuntimeError(f"augurFoam failed at start: {info}")
        folder = info["time"]
        if not send_go:
            kind, info = wait_marker(ex, ["failed"], proc, 30)
            return proc.wait(30), kind, info
        for step in range(1, steps + 1):
            write_marker(ex, "go", f"step {step + 1 if wrong_step else step}\n")
            kind, info = wait_marker(ex, ["done", "failed"], proc, 60)
            if kind == "failed":
                return proc.wait(30), kind, info
            if int(info["step"]) != step:
                raise RuntimeError(f"done marker for step {info['step']}, expected {step}")
            folder = info["folder"]
            write_coupling_fields(os.path.join(case, folder), n * n, eps)
        write_marker(ex, "finish", "")
        kind, info = wait_marker(ex, ["finished", "failed"], proc, 60)
        return proc.wait(30), kind, {"folder": folder, **info}
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def rel_l2(a, b):
    return float(np.sqrt(np.sum((a - b) ** 2) / np.sum(b ** 2)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "augurfoam-check"))
    ap.add_argument("--n", type=int, default=33)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--re", type=float, default=100.0)
    a = ap.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    dt, n, steps = 0.01, a.n, a.steps
    ok = True

    ico = os.path.join(a.out, "icoFoam")
    fc.write_cavity_case(ico, n, 1.0 / a.re, dt, steps)
    fc.run(["blockMesh"], ico, "log.blockMesh")
    fc.run(["icoFoam"], ico, "log.icoFoam")
    last = fc.last_time_dir(ico)
    U0, p0 = fc.read_internal_field(f"{last}/U"), fc.read_internal_field(f"{last}/p")

    for label, eps, bitwise in (("eps = 1", 1.0, True), ("eps = 0.37", 0.37, False)):
        case = os.path.join(a.out, f"augurFoam-eps{eps}")
        fc.write_cavity_case(case, n, 1.0 / a.re, dt, steps, app="augurFoam")
        fc.run(["blockMesh"], case, "log.blockMesh")
        rc, kind, info = coupled_run(case, n, steps, eps)
        if rc != 0 or kind != "finished":
            print(f"FAIL {label}: exit {rc}, marker {kind} {info}")
            ok = False
            continue
        U = fc.read_internal_field(os.path.join(case, info["folder"], "U"))
        p = fc.read_internal_field(os.path.join(case, info["folder"], "p"))
        du, dp = rel_l2(U, U0), rel_l2(p, p0)
        passed = (du == 0.0 and dp == 0.0) if bitwise else (du < 1e-9)
        ok &= passed
        print(f"{'ok  ' if passed else 'FAIL'} {label}, {steps} coupled steps on {n}x{n}: "
              f"rel. L2 vs icoFoam U {du:.2e}, p {dp:.2e} (folder {info['folder']})")

    for label, kw, args in (("wrong step in go", {"wrong_step": True}, ()),
                            ("timeout 1 s without go", {"send_go": False}, ("-timeout", "1"))):
        case = os.path.join(a.out, "fail-" + label.split()[0])
        fc.write_cavity_case(case, n, 1.0 / a.re, dt, steps, app="augurFoam")
        fc.run(["blockMesh"], case, "log.blockMesh")
        t0 = time.monotonic()
        rc, kind, info = coupled_run(case, n, 1, 1.0, extra_args=args, **kw)
        passed = rc == 1 and kind == "failed"
        ok &= passed
        print(f"{'ok  ' if passed else 'FAIL'} {label}: exit {rc}, marker '{kind}' after "
              f"{time.monotonic() - t0:.1f} s: {info.get('reason', info)}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
