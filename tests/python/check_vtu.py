#!/usr/bin/env python3
"""Read a .vtu file with meshio and check it.

Usage:
    check_vtu.py FILE.vtu [--expect-points N] [--expect-cells N]
                 [--field NAME]... [--dump-bits OUT.json]

Checks that meshio reads the file, that the point and cell counts match when
given, that the points are finite, and that every --field exists (as point or
cell data) and holds only finite values. Prints one summary line and exits 0;
on any failure prints "FAIL <file>: <reason>" to stderr and exits 1 (argparse
exits 2 on bad usage).

--dump-bits writes every array as exact integers (float64 values as their
IEEE-754 bit patterns, uint64) so another program can compare what meshio read
with what it wrote bit for bit, without trusting a decimal float parser.
"""

import argparse
import json
import sys

import numpy as np


class CheckError(Exception):
    pass


def bits(array):
    """Exact integer form of an array: float64 bit patterns, ints as they are."""
    a = np.asarray(array)
    if a.dtype.kind == "f":
        return np.ascontiguousarray(a, dtype="<f8").view("<u8").ravel().tolist()
    if a.dtype.kind in "iub":
        return a.astype(np.int64).ravel().tolist()
    raise CheckError(f"unsupported dtype {a.dtype}")


def describe(array):
    a = np.asarray(array)
    return {"dtype": str(a.dtype), "shape": list(a.shape), "values": bits(a)}


def check_finite(name, array):
    a = np.asarray(array)
    if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
        bad = int(np.count_nonzero(~np.isfinite(a)))
        raise CheckError(f"field '{name}' has {bad} non-finite value(s)")


def check(args):
    import meshio  # imported here so a missing install is reported as FAIL

    try:
        mesh = meshio.read(args.file, file_format="vtu")
    except Exception as e:  # meshio raises many kinds; all mean "unreadable"
        raise CheckError(f"meshio cannot read it: {type(e).__name__}: {e}")

    n_points = len(mesh.points)
    n_cells = sum(len(block.data) for block in mesh.cells)
    if args.expect_points is not None and n_points != args.expect_points:
        raise CheckError(f"{n_points} points, expected {args.expect_points}")
    if args.expect_cells is not None and n_cells != args.expect_cells:
        raise CheckError(f"{n_cells} cells, expected {args.expect_cells}")
    check_finite("points", mesh.points)

    # meshio keeps cell data as one array per cell block; join the blocks.
    cell_data = {k: np.concatenate(v) if v else np.empty(0) for k, v in mesh.cell_data.items()}
    for name in args.field:
        if name in mesh.point_data:
            data, where, count = mesh.point_data[name], "point", n_points
        elif name in cell_data:
            data, where, count = cell_data[name], "cell", n_cells
        else:
            known = sorted(mesh.point_data) + sorted(cell_data)
            raise CheckError(f"no field '{name}' (fields: {', '.join(known) or 'none'})")
        if len(data) != count:
            raise CheckError(f"{where} field '{name}' has {len(data)} values for {count} {where}s")
        check_finite(name, data)

    if args.dump_bits:
        dump = {
            "points": describe(mesh.points),
            "cells": [{"type": b.type, "connectivity": bits(b.data)} for b in mesh.cells],
            "point_data": {k: describe(v) for k, v in mesh.point_data.items()},
            "cell_data": {k: describe(v) for k, v in cell_data.items()},
        }
        with open(args.dump_bits, "w") as f:
            json.dump(dump, f)

    types = ", ".join(f"{b.type}:{len(b.data)}" for b in mesh.cells) or "none"
    return (
        f"OK {args.file}: {n_points} points, {n_cells} cells ({types}); "
        f"point fields [{', '.join(mesh.point_data)}]; "
        f"cell fields [{', '.join(cell_data)}]; meshio {meshio.__version__}"
    )


def main(argv=None):
    p = argparse.ArgumentParser(description="Check a .vtu file with meshio.")
    p.add_argument("file")
    p.add_argument("--expect-points", type=int)
    p.add_argument("--expect-cells", type=int)
    p.add_argument("--field", action="append", default=[], metavar="NAME")
    p.add_argument("--dump-bits", metavar="OUT.json")
    args = p.parse_args(argv)
    try:
        print(check(args))
    except (CheckError, ImportError, OSError) as e:
        print(f"FAIL {args.file}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
