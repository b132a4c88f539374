"""Speed against error: run settling-sphere and ergun-bed at several
resolutions (coupling interval, DEM step, grid), then write a table and a PNG
of each case's worst relative error against its wall time.

Usage: scripts/speed-vs-error [--out DIR] [--cases settling-sphere,ergun-bed]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COUPLER = os.path.join(os.environ.get("AUGUR_BIN_DIR", os.path.join(ROOT, "target", "release")), "coupler")

# (label, coupling interval, DEM step, grid spacing, grid cells) per level.
LEVELS = {
    "settling-sphere": [
        ("dt 4e-3/4e-5, 5 mm", 4e-3, 4e-5, [0.005] * 3, [3, 3, 10]),
        ("dt 2e-3/2e-5, 5 mm", 2e-3, 2e-5, [0.005] * 3, [3, 3, 10]),
        ("dt 1e-3/1e-5, 5 mm", 1e-3, 1e-5, [0.005] * 3, [3, 3, 10]),
        ("dt 5e-4/5e-6, 5 mm", 5e-4, 5e-6, [0.005] * 3, [3, 3, 10]),
        ("dt 1e-3/1e-5, 2.5 mm", 1e-3, 1e-5, [0.0025] * 3, [6, 6, 20]),
    ],
    "ergun-bed": [
        ("dt 2e-3/4e-5, 8x8x4 mm", 2e-3, 4e-5, [0.008, 0.008, 0.004], [2, 2, 10]),
        ("dt 1e-3/2e-5, 8x8x2 mm", 1e-3, 2e-5, [0.008, 0.008, 0.002], [2, 2, 20]),
        ("dt 5e-4/1e-5, 8x8x2 mm", 5e-4, 1e-5, [0.008, 0.008, 0.002], [2, 2, 20]),
        ("dt 1e-3/2e-5, 8x8x1.33 mm", 1e-3, 2e-5, [0.008, 0.008, 0.04 / 30], [2, 2, 30]),
        ("dt 1e-3/2e-5, 4x4x2 mm", 1e-3, 2e-5, [0.004, 0.004, 0.002], [4, 4, 20]),
    ],
}


def variant(text, dt_c, dt_dem, spacing, cells):
    """Rewrite the resolution keys of a case file (each must exist once)."""
    subs = [
        (r"(?m)^coupling_interval = .*$", f"coupling_interval = {dt_c!r}"),
        (r"(?m)^dt = .*$", f"dt = {dt_dem!r}"),
        (r"(?m)^spacing = .*$", "spacing = [" + ", ".join(repr(s) for s in spacing) + "]"),
        (r"(?m)^cells = .*$", "cells = [" + ", ".join(str(c) for c in cells) + "]"),
        (r"(?m)^snapshot_every = .*$", "snapshot_every = 0"),
    ]
    for pat, rep in subs:
        text, n = re.subn(pat, rep, text)
        if n != 1:
            sys.exit(f"speed-vs-error: key pattern {pat!r} matched {n} times, expected once")
    return text


def run_level(case, level, work, repeats):
    label, dt_c, dt_dem, spacing, cells = level
    src = open(os.path.join(ROOT, "cases", case, "case.toml")).read()
    tag = re.sub(r"[^A-Za-z0-9]+", "_", label)
    path = os.path.join(work, f"{case}-{tag}.toml")
    with open(path, "w") as f:
        f.write(variant(src, dt_c, dt_dem, spacing, cells))
    walls = []
    for k in range(repeats):
        out = os.path.join(work, f"{case}-{tag}-{k}")
        r = subprocess.run([COUPLER, "run", path, "--out", out, "--quiet"], capture_output=True, text=True)
        summary_path = os.path.join(out, "summary.json")
        if not os.path.exists(summary_path):
            sys.exit(f"speed-vs-error: {case} [{label}] produced no summary (exit {r.returncode}):\n{r.stderr}")
        s = json.load(open(summary_path))
        # The stepping loop, without process start-up: what the resolution costs.
        walls.append(s["wall_time_s"]["stepping"])
    errors = {k: v["relative_error"] for k, v in s["metrics"].items()}
    worst = max(errors.values())
    return {
        "case": case,
        "level": label,
        "coupling_interval": dt_c,
        "dem_dt": dt_dem,
        "cells": "x".join(map(str, cells)),
        "wall_s": statistics.median(walls),
        "wall_runs_s": walls,
        "max_rel_error": worst,
        "errors": errors,
        "exit": r.returncode,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "speed-vs-error"))
    ap.add_argument("--cases", default="settling-sphere,ergun-bed")
    ap.add_argument("--repeats", type=int, default=3, help="runs per level; the median stepping wall time is reported")
    args = ap.parse_args()
    cases = [c for c in args.cases.split(",") if c]
    for c in cases:
        if c not in LEVELS:
            sys.exit(f"speed-vs-error: unknown case {c!r}; allowed: {', '.join(LEVELS)}")
    if not os.path.exists(COUPLER):
        sys.exit(f"speed-vs-error: {COUPLER} missing; build with `cargo build --release`")
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for c in cases:
            for lv in LEVELS[c]:
                row = run_level(c, lv, work, args.repeats)
                rows.append(row)
                print(f"{c:16s} {row['level']:24s} wall {row['wall_s']:8.2f} s  max error {100 * row['max_rel_error']:7.3f} %", flush=True)
    with open(os.path.join(args.out, "table.csv"), "w") as f:
        f.write("case,level,coupling_interval,dem_dt,cells,wall_s,max_rel_error,exit\n")
        for r in rows:
            f.write(f"{r['case']},{r['level']},{r['coupling_interval']},{r['dem_dt']},{r['cells']},{r['wall_s']:.4f},{r['max_rel_error']:.6e},{r['exit']}\n")
    with open(os.path.join(args.out, "table.md"), "w") as f:
        f.write(f"| case | resolution (coupling/DEM step, cell) | cells | wall s (median of {args.repeats}, stepping loop) | max rel. error % |\n|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['case']} | {r['level']} | {r['cells']} | {r['wall_s']:.2f} | {100 * r['max_rel_error']:.3f} |\n")
    json.dump(rows, open(os.path.join(args.out, "runs.json"), "w"), indent=1)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(cases), figsize=(6 * len(cases), 4.5), squeeze=False)
    for ax, c in zip(axes[0], cases):
        rs = [r for r in rows if r["case"] == c]
        ax.loglog([r["wall_s"] for r in rs], [100 * r["max_rel_error"] for r in rs], "o")
        for r in rs:
            ax.annotate(r["level"], (r["wall_s"], 100 * r["max_rel_error"]), fontsize=7, xytext=(4, 4), textcoords="offset points")
        ax.set_xlabel("wall time of the stepping loop [s] (median)")
        ax.set_ylabel("max relative error [%]")
        ax.set_title(c)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    png = os.path.join(args.out, "speed-vs-error.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {os.path.join(args.out, 'table.md')} and {png}")


if __name__ == "__main__":
    main()
