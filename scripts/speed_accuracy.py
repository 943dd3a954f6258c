"""Speed against accuracy for the reference impact (12.8 um, 50 m/s,
90 deg, the quickstart's 5-radii absorbing block, JH-2 glass with the flaw
model and nonlocal damage over 0.75 um, doc/jh2.md): crater depth, width,
peak force and energy loss against wall time for every model that answers
them (3D quarter, axisymmetric, rigid or deformable sphere, plane strain),
each against the finest axisymmetric run, which is converged (its depth
within 5% of a/6 to a/16: doc/validation.md). One run at a time on 2 cores
(the wall times are the figures), about 12 minutes in all.

  scripts/speed-accuracy [--out DIR] [--figure doc/figures/speed_accuracy.png]
"""

import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PRM = "prm/quickstart.prm"

# (label, geometry, impactor, particles per contact radius)
VARIANTS = [("3D quarter, deformable", "3D", "deformable", n) for n in (3, 4, 6)]
VARIANTS += [("axisymmetric, deformable", "axisymmetric", "deformable", n)
             for n in (3, 4, 6, 8, 12, 16, 24)]
VARIANTS += [("axisymmetric, rigid", "axisymmetric", "rigid", n) for n in (4, 8, 16)]
VARIANTS += [("plane strain, deformable", "plane strain", "deformable", n)
             for n in (4, 8, 16)]
# The finest run: converged in this block (doc/validation.md).
REFERENCE = ("axisymmetric, deformable", 24)
# The glass: the flaw model for cracks, JH-2's damage over 0.75 um.
MATERIAL = {"Material/Tensile failure": "flaws",
            "Material/JH-2/Damage length": "0.75e-6"}
FIGURES = [("crater_depth_m", "crater depth"), ("crater_width_m", "crater width"),
           ("max_contact_force_N", "peak contact force"),
           ("energy_loss_fraction", "energy loss")]


def run(args, label, geometry, impactor, n):
    out = os.path.join(args.out, "%s_%s_a%d" % (geometry.replace(" ", "_"), impactor, n))
    summary = os.path.join(out, "summary.json")
    if not os.path.exists(summary):
        cmd = [args.crater, os.path.join(ROOT, PRM)]
        for k, v in dict(MATERIAL, **{
                "Run/Geometry": geometry, "Impactor/Type": impactor,
                "Impact/Particles per contact radius": str(n),
                "Run/Output interval": "0", "Run/Output directory": out}).items():
            cmd += ["--set", "%s=%s" % (k, v)]
        subprocess.run(cmd, capture_output=True, text=True)
    s = json.load(open(summary))
    row = dict(model=label, spacing="a/%d" % n, n=n, particles=s["n_particles"],
               wall_time_s=s["wall_time_s"], status=s["status"])
    for key, _ in FIGURES:
        row[key] = s.get(key)
    return row


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="out/speed_accuracy_nonlocal")
    p.add_argument("--figure", default=os.path.join(ROOT, "doc/figures/speed_accuracy.png"))
    p.add_argument("--crater", default=os.path.join(ROOT, "build/crater"))
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for v in VARIANTS:
        rows.append(run(args, *v))
        r = rows[-1]
        print("%-26s %-5s %7d particles %8.1f s  depth %.3f um" % (
            r["model"], r["spacing"], r["particles"], r["wall_time_s"],
            1e6 * r["crater_depth_m"]), flush=True)
    ref = [r for r in rows if (r["model"], r["n"]) == REFERENCE][0]
    for r in rows:
        for key, _ in FIGURES:
            r[key + "_error"] = (r[key] - ref[key]) / ref[key] if ref[key] else None
    keys = list(rows[0].keys())
    with open(os.path.join(args.out, "speed_accuracy.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    style = {"3D quarter, deformable": ("tab:blue", "s"),
             "axisymmetric, deformable": ("tab:green", "o"),
             "axisymmetric, rigid": ("tab:olive", "^"),
             "plane strain, deformable": ("tab:red", "v")}
    for ax, (key, name) in zip(axes.flat, FIGURES):
        for model, (colour, marker) in style.items():
            if key == "max_contact_force_N" and model.startswith("plane"):
                continue  # N per metre of a cylinder: no comparison
            pts = [r for r in rows if r["model"] == model]
            ax.plot([r["wall_time_s"] for r in pts],
                    [100 * abs(r[key + "_error"]) for r in pts],
                    marker=marker, color=colour, label=model)
            for r in pts:
                ax.annotate(r["spacing"], (r["wall_time_s"], 100 * abs(r[key + "_error"])),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        values = [100 * abs(r[key + "_error"]) for r in rows
                  if r[key + "_error"] is not None]
        if max(values) > 1:
            ax.set_yscale("symlog", linthresh=1)  # else linear: all below 1%
        ax.set_ylim(bottom=0)
        ax.set_title("%s: |difference| from axisymmetric a/24 (%%)" % name, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("wall time on 2 cores (s)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Speed against accuracy: 12.8 um, 50 m/s, 90 deg, JH-2 glass with "
                 "nonlocal damage (0.75 um) and flaws, 5-radii block",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    os.makedirs(os.path.dirname(args.figure) or ".", exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    print("table %s, chart %s" % (os.path.join(args.out, "speed_accuracy.csv"), args.figure))


if __name__ == "__main__":
    sys.exit(main())
