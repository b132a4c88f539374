"""Write, run and read small OpenFOAM (v1912) cases from Python.

Used by scripts/cavity_vs_icofoam.py and the augurFoam standalone check. The
dictionaries are generated here (not copied from the tutorials); their keys
are those OpenFOAM v1912 reads (checked against the v1912 source tree).
"""
import os
import re
import subprocess
import time

import numpy as np

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""


def write_dict(path, cls, obj, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER.format(cls=cls, obj=obj))
        f.write(body)


def block_mesh_dict(lo, hi, cells, patches):
    """One hex block from `lo` to `hi` with `cells` cells; `patches` maps a
    patch name to (type, [face names]) with faces from xmin xmax ymin ymax zmin zmax.
    Cell order of a single block is x fastest, then y, then z."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    verts = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
             (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    # Faces with outward normals (OpenFOAM orders boundary faces by right-hand rule).
    faces = {"xmin": (0, 4, 7, 3), "xmax": (1, 2, 6, 5), "ymin": (0, 1, 5, 4),
             "ymax": (3, 7, 6, 2), "zmin": (0, 3, 2, 1), "zmax": (4, 5, 6, 7)}
    v = "\n".join(f"    ({a!r} {b!r} {c!r})" for a, b, c in verts)
    bnd = []
    for name, (ptype, fnames) in patches.items():
        fl = "\n".join("            (%d %d %d %d)" % faces[n] for n in fnames)
        bnd.append(f"    {name}\n    {{\n        type {ptype};\n        faces\n        (\n{fl}\n        );\n    }}")
    nx, ny, nz = cells
    return (f"convertToMeters 1;\nvertices\n(\n{v}\n);\n"
            f"blocks\n(\n    hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1)\n);\n"
            "edges\n(\n);\nboundary\n(\n" + "\n".join(bnd) + "\n);\nmergePatchPairs\n(\n);\n")


def field_file(dims, internal, boundary, vector):
    """Body of a vol field file; `internal` is a scalar/tuple (uniform) or an
    array (nonuniform), `boundary` maps patch name to its entries (dict)."""
    if isinstance(internal, np.ndarray):
        n = internal.shape[0]
        if vector:
            rows = "\n".join("(%r %r %r)" % tuple(float(c) for c in r) for r in internal)
            txt = f"nonuniform List<vector>\n{n}\n(\n{rows}\n)"
        else:
            rows = "\n".join(repr(float(c)) for c in internal)
            txt = f"nonuniform List<scalar>\n{n}\n(\n{rows}\n)"
    elif vector:
        txt = "uniform (%r %r %r)" % tuple(float(c) for c in internal)
    else:
        txt = f"uniform {float(internal)!r}"
    b = []
    for name, entries in boundary.items():
        e = "\n".join(f"        {k} {val};" for k, val in entries.items())
        b.append(f"    {name}\n    {{\n{e}\n    }}")
    return f"dimensions {dims};\ninternalField {txt};\nboundaryField\n{{\n" + "\n".join(b) + "\n}\n"


def control_dict(app, dt, steps, write_every=None):
    we = write_every or steps
    return (f"application {app};\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n"
            f"endTime {dt * steps!r};\ndeltaT {dt!r};\nwriteControl timeStep;\n"
            f"writeInterval {we};\npurgeWrite 0;\nwriteFormat ascii;\nwritePrecision 17;\n"
            "writeCompression off;\ntimeFormat general;\ntimePrecision 12;\n"
            "runTimeModifiable false;\n")


FV_SCHEMES = """ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; div(phiEps,U) Gauss linear; }
laplacianSchemes { default Gauss linear orthogonal; }
interpolationSchemes { default linear; }
snGradSchemes { default orthogonal; }
"""


def fv_solution(p_tol=1e-6, p_rel=0.05, n_correctors=2):
    """The icoFoam cavity tutorial's solver settings: p by PCG/DIC to 1e-6
    (relTol 0.05, final corrector 0), U by symmetric Gauss-Seidel to 1e-5."""
    return (f"solvers\n{{\n    p {{ solver PCG; preconditioner DIC; tolerance {p_tol!r}; relTol {p_rel!r}; }}\n"
            f"    pFinal {{ solver PCG; preconditioner DIC; tolerance {p_tol!r}; relTol 0; }}\n"
            "    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }\n}\n"
            f"PISO\n{{\n    nCorrectors {n_correctors};\n    nNonOrthogonalCorrectors 0;\n"
            "    pRefCell 0;\n    pRefValue 0;\n}\n")


def write_cavity_case(case, n, nu, dt, steps, lid=1.0, app="icoFoam", write_every=None):
    """Unit-square lid-driven cavity, n x n x 1 cells, depth 1/n, empty front/back."""
    h = 1.0 / n
    patches = {"movingWall": ("wall", ["ymax"]), "fixedWalls": ("wall", ["xmin", "xmax", "ymin"]),
               "frontAndBack": ("empty", ["zmin", "zmax"])}
    write_dict(f"{case}/system/blockMeshDict", "dictionary", "blockMeshDict",
               block_mesh_dict((0.0, 0.0, 0.0), (1.0, 1.0, h), (n, n, 1), patches))
    write_dict(f"{case}/system/controlDict", "dictionary", "controlDict", control_dict(app, dt, steps, write_every))
    write_dict(f"{case}/system/fvSchemes", "dictionary", "fvSchemes", FV_SCHEMES)
    write_dict(f"{case}/system/fvSolution", "dictionary", "fvSolution", fv_solution())
    write_dict(f"{case}/constant/transportProperties", "dictionary", "transportProperties",
               f"nu [0 2 -1 0 0 0 0] {nu!r};\n")
    write_dict(f"{case}/0/U", "volVectorField", "U", field_file(
        "[0 1 -1 0 0 0 0]", (0.0, 0.0, 0.0),
        {"movingWall": {"type": "fixedValue", "value": f"uniform ({lid!r} 0 0)"},
         "fixedWalls": {"type": "noSlip"}, "frontAndBack": {"type": "empty"}}, True))
    # icoFoam solves for p/rho [m2/s2]; augurFoam for the pressure in Pa (rho = 1 here).
    p_dims = "[1 -1 -2 0 0 0 0]" if app == "augurFoam" else "[0 2 -2 0 0 0 0]"
    write_dict(f"{case}/0/p", "volScalarField", "p", field_file(
        p_dims, 0.0,
        {"movingWall": {"type": "zeroGradient"}, "fixedWalls": {"type": "zeroGradient"},
         "frontAndBack": {"type": "empty"}}, False))


def run(cmd, case, log, timed=False):
    """Run an OpenFOAM utility in `case`; return its wall seconds. Raises with
    the log's tail on failure."""
    t0 = time.perf_counter()
    with open(os.path.join(case, log), "w") as f:
        r = subprocess.run(cmd, cwd=case, stdout=f, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        tail = open(os.path.join(case, log)).read()[-2000:]
        raise RuntimeError(f"{' '.join(cmd)} failed in {case} (exit {r.returncode}):\n{tail}")
    return wall


def last_time_dir(case):
    return time_dirs(case)[-1]


def time_dirs(case):
    """Time folders > 0 of a case, in time order."""
    times = []
    for d in os.listdir(case):
        try:
            t = float(d)
        except ValueError:
            continue
        if t > 0 and os.path.isdir(os.path.join(case, d)):
            times.append((t, d))
    if not times:
        raise RuntimeError(f"no time folder > 0 in {case}")
    return [os.path.join(case, d) for _, d in sorted(times)]


_NUM = r"[-+0-9.eEinfa]+"


def read_internal_field(path):
    """internalField of an ASCII vol field file as an (n,) or (n, 3) array."""
    text = open(path).read()
    m = re.search(r"internalField\s+nonuniform\s+List<(scalar|vector)>\s*(\d+)\s*\(", text)
    if not m:
        u = re.search(r"internalField\s+uniform\s+(\([^)]*\)|" + _NUM + ")", text)
        if not u:
            raise RuntimeError(f"{path}: no internalField")
        raise RuntimeError(f"{path}: uniform internalField {u.group(1)} (need the cell count)")
    kind, n = m.group(1), int(m.group(2))
    body = text[m.end():]
    if kind == "vector":
        vals = re.findall(r"\(\s*(" + _NUM + r")\s+(" + _NUM + r")\s+(" + _NUM + r")\s*\)", body)
        arr = np.array(vals[:n], dtype=float)
    else:
        end = body.index(")")
        arr = np.array(body[:end].split(), dtype=float)
    if arr.shape[0] != n:
        raise RuntimeError(f"{path}: read {arr.shape[0]} of {n} values")
    return arr


def execution_time(log_path):
    """Last 'ExecutionTime = a s  ClockTime = b s' of a solver log: (cpu, clock)."""
    m = re.findall(r"ExecutionTime = ([0-9.e+-]+) s\s+ClockTime = ([0-9.e+-]+) s", open(log_path).read())
    return (float(m[-1][0]), float(m[-1][1])) if m else (float("nan"), float("nan"))
