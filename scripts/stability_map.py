"""Where the explicit step fails: a grid of runs over the SPH time-step
safety factor (SPH/CFL number), the penalty scale (with the penalty's own
step limit ignored), the artificial viscosity (alpha = beta) and the
artificial stress, each marked stable, energy gained or blew up; one chart.

The runs are the reference impact (12.8 um, 50 m/s, 90 deg, JH-2 glass)
in the axisymmetric model with a rigid sphere at dx = a/4 in a 5-radii
block: about a second each, so the whole map (144 runs) takes a few
minutes on 2 cores. doc/contact.md shows the chart and says what it means.

  scripts/stability-map [--out DIR] [--figure doc/figures/stability_map.png]
"""

import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

CFL = [0.1, 0.3, 0.5, 0.7, 0.9, 1.1]
PENALTY = [1, 5, 25, 125]
ALPHA = [0.0, 0.1, 1.0]
STRESS = ["true", "false"]
GAINED = 0.01  # energy error above this: "energy gained"


def run_one(args, cfl, penalty, alpha, stress):
    name = "cfl%g_k%g_a%g_as%s" % (cfl, penalty, alpha, stress[0])
    out = os.path.join(args.out, name)
    sets = {
        "Run/Geometry": "axisymmetric",
        "Run/Output directory": out,
        "Run/Output interval": "0",
        "Run/Threads": "1",
        "Impactor/Type": "rigid",
        "Impact/Particles per contact radius": "4",
        "Impact/Automatic size": "5",
        "SPH/CFL number": str(cfl),
        "SPH/Artificial viscosity alpha": str(alpha),
        "SPH/Artificial viscosity beta": str(alpha),
        "SPH/Artificial stress": stress,
        "Contact/Penalty scale": str(penalty),
        "Contact/Stiffness above the step limit": "ignore",
    }
    cmd = [args.crater, os.path.join(ROOT, "prm/cao2021/impact_12.8um_50ms_90deg.prm")]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, v)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    row = dict(cfl=cfl, penalty_scale=penalty, alpha_beta=alpha,
               artificial_stress=stress, exit_code=proc.returncode)
    try:
        s = json.load(open(os.path.join(out, "summary.json")))
    except (OSError, ValueError):
        row.update(verdict="blew up", energy_error="", reason=proc.stderr.strip()[-200:])
        return row
    err = s.get("energy_error_relative")
    row["energy_error"] = err
    row["status"] = s.get("status")
    row["reason"] = s.get("status_reason", "")
    if s.get("status") != "completed" or err is None:
        row["verdict"] = "blew up"
    elif err > GAINED:
        row["verdict"] = "energy gained"
    else:
        row["verdict"] = "stable"
    return row


def plot(rows, figure):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colour = {"stable": "tab:green", "energy gained": "tab:orange", "blew up": "tab:red"}
    fig, axes = plt.subplots(len(STRESS), len(ALPHA), figsize=(11, 6.5),
                             sharex=True, sharey=True)
    for r, stress in enumerate(STRESS):
        for c, alpha in enumerate(ALPHA):
            ax = axes[r][c]
            for row in rows:
                if row["artificial_stress"] != stress or row["alpha_beta"] != alpha:
                    continue
                ax.scatter(row["cfl"], row["penalty_scale"], s=140, marker="s",
                           color=colour[row["verdict"]], edgecolor="k")
            ax.set_yscale("log")
            ax.set_title("alpha = beta = %g, artificial stress %s"
                         % (alpha, "on" if stress == "true" else "off"), fontsize=9)
            if r == len(STRESS) - 1:
                ax.set_xlabel("SPH/CFL number")
            if c == 0:
                ax.set_ylabel("Contact/Penalty scale\n(step limit ignored)")
            ax.grid(True, which="both", alpha=0.3)
    handles = [plt.Line2D([], [], marker="s", ls="", color=v, markeredgecolor="k",
                          markersize=10, label=k) for k, v in colour.items()]
    fig.legend(handles=handles, loc="upper center", ncol=3)
    fig.suptitle("Where the step fails: 12.8 um, 50 m/s, JH-2, axisymmetric, "
                 "rigid sphere, dx = a/4", y=0.93, fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    os.makedirs(os.path.dirname(figure) or ".", exist_ok=True)
    fig.savefig(figure, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="out/stability_map")
    p.add_argument("--figure", default=os.path.join(ROOT, "doc/figures/stability_map.png"))
    p.add_argument("--crater", default=os.path.join(ROOT, "build/crater"))
    p.add_argument("--jobs", type=int, default=2)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    grid = [(c, k, a, s) for s in STRESS for a in ALPHA for k in PENALTY for c in CFL]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for row in pool.map(lambda g: run_one(args, *g), grid):
            rows.append(row)
            print("CFL %-4g penalty %-4g alpha=beta %-4g stress %-5s -> %s (energy %s)"
                  % (row["cfl"], row["penalty_scale"], row["alpha_beta"],
                     row["artificial_stress"], row["verdict"], row.get("energy_error")),
                  flush=True)
    keys = ["cfl", "penalty_scale", "alpha_beta", "artificial_stress", "verdict",
            "energy_error", "status", "exit_code", "reason"]
    with open(os.path.join(args.out, "stability_map.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    plot(rows, args.figure)
    counts = {}
    for row in rows:
        counts[row["verdict"]] = counts.get(row["verdict"], 0) + 1
    print("%d runs: %s; table %s, chart %s"
          % (len(rows), counts, os.path.join(args.out, "stability_map.csv"), args.figure))


if __name__ == "__main__":
    sys.exit(main())
