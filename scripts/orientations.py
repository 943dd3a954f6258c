"""Run one impactor shape in M random orientations and report the spread.

    scripts/orientations FILE.prm --out DIR [--count M] [--first-seed S]
        [--speeds V1,V2] [--jobs J] [--set "Sub/Entry=value"]... [--report-only]

Each run is FILE.prm with Impactor/Random orientation = true and
Impactor/Orientation seed = S, S+1, ..., at each speed (m/s), through
scripts/sweep's runner (resumable: a run with the same command is not
redone). DIR/orientations.csv has one row per run (seed, speed, crater
depth, footprint extents (length, breadth, equal-area diameter, whether it
reaches the block's side) and radial width, volume, detached glass, removal mode, crack kind, peak force, energy loss,
rebound speed and spin, the lowest point's kind); DIR/orientations.md the
distribution per speed (mean, standard deviation, smallest, median,
largest; the share that cracks) beside the paper's experiment and, with
--sphere DIR, a sphere's run; DIR/orientations.png the depths and volumes
against speed.
"""

import argparse
import csv
import json
import os
import statistics
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep import ROOT, run_one  # noqa: E402

# The paper's experiment (12.8 um, normal): depth, width in um by speed.
PAPER_EXPERIMENT = {35: (0.21, 1.6), 50: (0.41, 2.9)}
# The widths of a polyhedron's crater are its footprint's: largest extent
# (length), smallest extent (breadth) and the diameter of a circle of its
# area (summary.json crater_footprint_*); the radial profile's width, made
# for round craters, beside them.
FIGURES = [("crater_depth_m", 1e6, "crater depth (um)"),
           ("crater_footprint_width_m", 1e6, "footprint length (um)"),
           ("crater_footprint_breadth_m", 1e6, "footprint breadth (um)"),
           ("crater_footprint_equivalent_diameter_m", 1e6,
            "footprint equal-area diameter (um)"),
           ("crater_width_m", 1e6, "crater width: radial profile (um)"),
           ("crater_volume_m3", 1e18, "crater volume (um^3)"),
           ("detached_volume_m3", 1e18, "detached glass (um^3)"),
           ("max_contact_force_N", 1e3, "peak force (mN)"),
           ("energy_loss_fraction", 100, "energy lost (%)"),
           ("rebound_speed_m_per_s", 1, "rebound speed (m/s)"),
           ("rebound_angular_speed_rad_per_s", 1e-6, "rebound spin (rad/us)")]


def row_of(summary, seed, speed):
    r = {"seed": seed, "speed_m_per_s": speed,
         "removal_mode": summary.get("removal_mode", ""),
         "crack_kind": summary.get("crack_kind", ""),
         "status": summary.get("status", ""),
         "footprint_at_block_side": summary.get("crater_footprint_at_block_side", "")}
    for key, _, _ in FIGURES:
        v = summary.get(key)
        r[key] = v if isinstance(v, (int, float)) else float("nan")
    if not summary.get("crater_found", False):
        for key in ("crater_depth_m", "crater_width_m", "crater_volume_m3",
                    "crater_footprint_width_m", "crater_footprint_breadth_m",
                    "crater_footprint_equivalent_diameter_m"):
            r[key] = 0.0
    return r


def describe(values):
    v = sorted(x for x in values if x == x)
    if not v:
        return "-"
    sd = statistics.stdev(v) if len(v) > 1 else 0.0
    return (f"{statistics.mean(v):.3g} +- {sd:.2g} "
            f"({v[0]:.3g}, {statistics.median(v):.3g}, {v[-1]:.3g})")


def report(rows, out, sphere):
    lines = ["# Orientations", "",
             "Per speed: mean +- standard deviation (smallest, median, largest) "
             f"over the orientations; {len(rows)} runs.", ""]
    speeds = sorted({r["speed_m_per_s"] for r in rows})
    head = "| figure | " + " | ".join(f"{v:g} m/s" for v in speeds) + " |"
    lines += [head, "|---|" + "---|" * len(speeds)]
    for key, scale, name in FIGURES:
        cells = [describe([r[key] * scale for r in rows if r["speed_m_per_s"] == v])
                 for v in speeds]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    cells = []
    for v in speeds:
        sel = [r for r in rows if r["speed_m_per_s"] == v]
        k = sum(1 for r in sel if r["removal_mode"] == "brittle")
        cells.append(f"{k} of {len(sel)}")
    lines.append("| brittle (cracks) | " + " | ".join(cells) + " |")
    cells = []
    for v in speeds:
        sel = [r for r in rows if r["speed_m_per_s"] == v
               and r["footprint_at_block_side"] != ""]
        k = sum(1 for r in sel if r["footprint_at_block_side"] is True)
        cells.append(f"{k} of {len(sel)}" if sel else "-")
    lines.append("| footprint reaches the block's side (extents are lower bounds) | "
                 + " | ".join(cells) + " |")
    cells = [f"{PAPER_EXPERIMENT[int(v)][0]:g} / {PAPER_EXPERIMENT[int(v)][1]:g}"
             if int(v) in PAPER_EXPERIMENT else "-" for v in speeds]
    lines.append("| paper's experiment: depth / width (um) | " + " | ".join(cells) + " |")
    if sphere:
        cells = []
        for v in speeds:
            s = sphere.get(v)
            cells.append(f"{s['crater_depth_m'] * 1e6:.3g} / {s['crater_width_m'] * 1e6:.3g}"
                         if s and s.get("crater_found") else "-")
        lines.append("| the sphere: depth / width (um) | " + " | ".join(cells) + " |")
    open(os.path.join(out, "orientations.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, axs = plt.subplots(1, 3, figsize=(13, 3.6))
    # Depth and the footprint's equal-area diameter beside the paper's depth
    # and width (hollow: a footprint that reaches the block's side, its
    # diameter a lower bound); the volume.
    volume = next(f for f in FIGURES if f[0] == "crater_volume_m3")
    diameter = next(f for f in FIGURES
                    if f[0] == "crater_footprint_equivalent_diameter_m")
    for ax, (key, scale, name), k in ((axs[0], FIGURES[0], 0), (axs[1], diameter, 1),
                                      (axs[2], volume, None)):
        for v in speeds:
            sel = [r for r in rows if r["speed_m_per_s"] == v and r[key] == r[key]]
            for side, style in ((False, "o"), (True, "o")):
                y = [r[key] * scale for r in sel
                     if (key == diameter[0] and r["footprint_at_block_side"] is True) == side]
                ax.plot([v] * len(y), y, style, ms=4, alpha=0.6, color="C0",
                        mfc="none" if side else "C0",
                        label=("orientations" + (", at the block's side" if side else ""))
                        if v == speeds[0] and y else None)
            if k is not None and int(v) in PAPER_EXPERIMENT:
                ax.plot(v, PAPER_EXPERIMENT[int(v)][k], "s", color="C3", ms=7,
                        label="paper's experiment" if v == speeds[0] else None)
            if sphere and sphere.get(v) and sphere[v].get("crater_found"):
                ax.plot(v, sphere[v][key] * scale, "^", color="k", ms=7,
                        label="sphere" if v == speeds[0] else None)
        ax.set_xlabel("impact speed (m/s)")
        ax.set_ylabel(name)
        ax.set_xlim(min(speeds) - 10, max(speeds) + 10)
    axs[0].legend(fontsize=8)
    axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "orientations.png"), dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("prm")
    p.add_argument("--out", required=True)
    p.add_argument("--count", type=int, default=20)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--speeds", default="")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--sphere", default="",
                   help="a directory of sphere runs named v<speed> to draw beside")
    p.add_argument("--binary", default=os.path.join(ROOT, "build", "crater"))
    p.add_argument("--report-only", action="store_true",
                   help="run nothing: report the runs of --count and --speeds "
                        "that have finished (an interrupted study)")
    a = p.parse_args()
    if not os.path.exists(a.binary):
        sys.exit(f"orientations: {a.binary} not found: build first (scripts/setup)")
    if a.count < 1:
        sys.exit("orientations: --count must be at least 1")
    speeds = [float(v) for v in a.speeds.split(",") if v.strip()] or [None]
    for s in a.set:
        if s.split("=")[0].strip() in ("Impactor/Random orientation",
                                       "Impactor/Orientation seed", "Impactor/Speed"):
            sys.exit(f"orientations: --set {s}: the driver sets that entry")
    jobs = max(1, a.jobs)
    threads = max(1, (os.cpu_count() or 1) // jobs)
    tasks = []
    for v in speeds:
        for seed in range(a.first_seed, a.first_seed + a.count):
            sets = list(a.set) + ["Impactor/Random orientation=true",
                                  f"Impactor/Orientation seed={seed}"]
            name = f"seed{seed}"
            if v is not None:
                sets.append(f"Impactor/Speed={v:g}")
                name = f"v{v:g}_seed{seed}"
            tasks.append((seed, v, sets, name))
    os.makedirs(a.out, exist_ok=True)
    if a.report_only:
        # A finished run has a summary; the others count as not run (-1).
        done = [(t, (None, None, 0.0 if os.path.exists(
            os.path.join(a.out, t[3], "summary.json")) else -1.0)) for t in tasks]
    else:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            done = list(pool.map(lambda t: (t, run_one(a.prm, a.out, t[2], threads,
                                                       a.binary, name=t[3])), tasks))
    rows = []
    for (seed, v, _, name), (_, _, wall) in done:
        path = os.path.join(a.out, name, "summary.json")
        if wall < 0 or not os.path.exists(path):
            continue
        s = json.load(open(path))
        rows.append(row_of(s, seed, v if v is not None else s["impact_speed_m_per_s"]))
    if not rows:
        sys.exit("orientations: no run finished")
    with open(os.path.join(a.out, "orientations.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    sphere = {}
    if a.sphere:
        for v in {r["speed_m_per_s"] for r in rows}:
            path = os.path.join(a.sphere, f"v{v:g}", "summary.json")
            if os.path.exists(path):
                sphere[v] = json.load(open(path))
    report(rows, a.out, sphere)
    failed = sum(1 for _, r in done if r[2] < 0)
    if a.report_only:
        print(f"orientations: {len(rows)} of {len(tasks)} run(s) finished")
        sys.exit(0)
    if failed:
        print(f"orientations: {failed} run(s) FAILED")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
