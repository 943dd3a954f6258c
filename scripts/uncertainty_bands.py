"""The paper's Figs. 7, 12 and 13 with uncertainty bands: crater depth, width
and energy loss against impact speed (12.8 um sphere, 30-55 m/s) and sphere
diameter (6, 9, 12.8 um at 50 m/s), normal impacts, for both glasses, each
point the median and 5-95% band of scripts/uncertainty's bands (its table of
uncertain inputs: prm/uncertainty/k9.csv and paper_glass.csv), beside the
paper's simulation and experiment. Axisymmetric, the quickstart's 5-radii
block; the validation cases (12.8 um at 35 and 50 m/s) draw 2 x 16 points
(the other cases 2 x 8). Resumable (every run is kept in out/uq_<glass>_<case>;
the reference case's folder is the one the Sobol study of doc/uncertainty.md
fills, so its runs serve both). About 1.5 hours on 2 cores for both glasses.

  scripts/uncertainty-bands [--glass k9 paper] [--figure FILE.png] [--jobs N]
  scripts/uncertainty-bands --process-map [--figure FILE.png]

--process-map: the K9 glass's P(brittle) over sphere diameter (12.8 and
20 um) and speed (70, 100, 140 m/s), 2 x 4 draws a point, contoured over the
deterministic process map's range (scripts/process-map), about 4 minutes.
"""

import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PRM = os.path.join(ROOT, "prm/quickstart.prm")
GLASSES = {"k9": ("measured K9 glass", "prm/uncertainty/k9.csv",
                  ["Run/Geometry=axisymmetric", "Material/Model=K9"]),
           "paper": ("paper's glass (JH-2, flaws, nonlocal)",
                     "prm/uncertainty/paper_glass.csv",
                     ["Run/Geometry=axisymmetric", "Material/Tensile failure=flaws",
                      "Material/JH-2/Damage length=0.75e-6"])}
# (diameter um, speed m/s, N): the quickstart is 12.8 um at 50 m/s.
CASES = [(12.8, 30, 8), (12.8, 35, 16), (12.8, 40, 8), (12.8, 45, 8),
         (12.8, 50, 16), (12.8, 55, 8), (6.0, 50, 8), (9.0, 50, 8)]
FIGURES = [("depth", "crater depth (um)", "depth_simulation_um", "depth_experiment_um"),
           ("width", "crater width (um)", "width_simulation_um", "width_experiment_um"),
           ("energy_loss", "energy loss (%)", None, None)]
COLOURS = {"k9": "tab:blue", "paper": "tab:red"}


def case_dir(glass, d, v):
    return os.path.join(ROOT, "out", "uq_%s_d%g_v%g" % (glass, d, v))


# The reference case's Sobol study, N = 16 for either glass (N = 32 for the
# K9 glass is one more command: doc/uncertainty.md).
REFERENCE_N = {"k9": 16, "paper": 16}


def run_case(glass, d, v, n, jobs):
    _, table, sets = GLASSES[glass]
    if (d, v) == (12.8, 50):
        n = REFERENCE_N[glass]
    extra = []
    if d != 12.8:
        extra += ["Impactor/Diameter=%ge-6" % d]
    if v != 50:
        extra += ["Impactor/Speed=%g" % v]
    out = case_dir(glass, d, v)
    # The reference case is the Sobol study's folder: its A and B points are
    # the bands' (the first N of the same sequence), run once.
    method = "sobol" if (d, v) == (12.8, 50) else "bands"
    cmd = [sys.executable, os.path.join(HERE, "uncertainty.py"), PRM, "--table",
           os.path.join(ROOT, table), "--out", out, "--samples", str(n),
           "--method", method, "--jobs", str(jobs)]
    for s in sets + extra:
        cmd += ["--set", s]
    print("uncertainty-bands: %s, %g um at %g m/s (%s, N = %d)" % (glass, d, v, method, n),
          flush=True)
    rc = subprocess.call(cmd)
    if rc != 0:
        sys.exit("uncertainty-bands: the study of %s failed" % out)
    return json.load(open(os.path.join(out, "uncertainty.json")))


MAP_DIAMETERS = (12.8, 20.0)
MAP_SPEEDS = (70, 100, 140)
MAP_N = 4


def process_map(a):
    """P(brittle) of the K9 glass over diameter and speed, contoured."""
    grid = {}
    for d in MAP_DIAMETERS:
        for v in MAP_SPEEDS:
            # 12.8 um at 100 m/s is the transition study (N = 16) of doc/uncertainty.md.
            n = 16 if (d, v) == (12.8, 100) else MAP_N
            o = run_case("k9", d, v, n, a.jobs)["outputs"]["brittle"]
            grid[(d, v)] = o
    print("\n| diameter | " + " | ".join("%g m/s" % v for v in MAP_SPEEDS) + " |")
    print("|---|" + "---|" * len(MAP_SPEEDS))
    for d in MAP_DIAMETERS:
        print("| %g um | " % d + " | ".join(
            "%.2f" % grid[(d, v)]["probability"] if "probability" in grid[(d, v)] else "-"
            for v in MAP_SPEEDS) + " |")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    P = np.array([[grid[(d, v)].get("probability", np.nan) for d in MAP_DIAMETERS]
                  for v in MAP_SPEEDS])
    fig, ax = plt.subplots(figsize=(7, 5.6))
    mesh = ax.pcolormesh(MAP_DIAMETERS, MAP_SPEEDS, P, shading="nearest", cmap="Reds",
                         vmin=0, vmax=1, alpha=0.8)
    cs = ax.contour(MAP_DIAMETERS, MAP_SPEEDS, P, levels=[0.1, 0.5, 0.9], colors="k",
                    linewidths=1)
    ax.clabel(cs, fmt="P = %.1f", fontsize=8)
    for d in MAP_DIAMETERS:
        for v in MAP_SPEEDS:
            if not np.isnan(P[MAP_SPEEDS.index(v)][MAP_DIAMETERS.index(d)]):
                ax.text(d, v, "%.2f" % P[MAP_SPEEDS.index(v)][MAP_DIAMETERS.index(d)],
                        ha="center", va="center", fontsize=7)
    paper = [(12.8, 30, False), (12.8, 35, False), (12.8, 40, False), (12.8, 45, True),
             (12.8, 50, True), (12.8, 55, True), (9.0, 50, True)]
    for d, v, brittle in paper:
        ax.scatter([d * 1.05], [v], marker="*", s=90, zorder=4,
                   facecolors="k" if brittle else "white", edgecolors="k")
    fig.colorbar(mesh, ax=ax, label="P(brittle), %d draws a point (32 at 12.8 um, 100 m/s)"
                 % (2 * MAP_N))
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())
    ax.set_xticks(list(MAP_DIAMETERS))
    ax.set_yticks([30, 40, 50, 70, 100, 140, 200])
    ax.set_ylim(28, 230)
    ax.set_xlabel("sphere diameter (um)")
    ax.set_ylabel("impact speed (m/s)")
    ax.set_title("K9 glass: probability of a brittle impact over prm/uncertainty/k9.csv\n"
                 "(axisymmetric, a/12-a/16; stars: the paper's modes, black brittle)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(a.figure, dpi=100)
    print("chart %s" % a.figure)


def paper_rows():
    rows = {}
    with open(os.path.join(ROOT, "prm/cao2021/paper.csv")) as f:
        for r in csv.DictReader(f):
            if r["angle_deg"] == "90":
                rows[(float(r["diameter_um"]), float(r["speed_m_per_s"]))] = r
    return rows


def print_table(a, results, paper):
    """The bands of every case beside the paper's figures (markdown)."""
    print("\n| case | glass | depth (um) median [5-95%] | width (um) | energy loss (%) "
          "| P(brittle) [95%] | paper sim / exp depth, width; mode |")
    print("|---|---|---|---|---|---|---|")
    for d, v, _ in CASES:
        for g in a.glass:
            o = results[g][(d, v)]["outputs"]
            cells = []
            for key in ("depth", "width", "energy_loss"):
                b = o[key]["bands"]
                cells.append("-" if not b else "%.3g [%.3g-%.3g]" % (b["p50"], b["p05"], b["p95"]))
            pb = o["brittle"]
            if "probability" not in pb:
                pb = {"probability": float("nan"), "probability_interval": [float("nan")] * 2,
                      "bands": {"n": 0}}
            pr = paper.get((d, v), {})
            ref = "%s / %s, %s / %s; %s" % (pr.get("depth_simulation_um") or "-",
                                            pr.get("depth_experiment_um") or "-",
                                            pr.get("width_simulation_um") or "-",
                                            pr.get("width_experiment_um") or "-",
                                            pr.get("removal_mode") or "-")
            print("| %g um, %g m/s | %s | %s | %s | %s | %.2f [%.2f-%.2f] (%d runs) | %s |"
                  % (d, v, g, *cells, pb["probability"], *pb["probability_interval"],
                     pb["bands"]["n"], ref))



def draw_chart(a, results, paper):
    """Depth, width and energy loss against speed and diameter, both glasses."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    for row, (series, xkey) in enumerate((("speed", 1), ("diameter", 0))):
        cases = [(d, v) for d, v, _ in CASES if (d == 12.8 if series == "speed" else v == 50)]
        cases.sort(key=lambda c: c[xkey])
        for col, (key, label, sim, exp) in enumerate(FIGURES):
            ax = axes[row][col]
            for g in a.glass:
                pairs = [(c[xkey], results[g][c]["outputs"][key]["bands"]) for c in cases]
                pairs = [(x, b) for x, b in pairs if b]
                if not pairs:
                    continue
                xs_g, bands = [x for x, _ in pairs], [b for _, b in pairs]
                ax.fill_between(xs_g, [b["p05"] for b in bands], [b["p95"] for b in bands],
                                color=COLOURS[g], alpha=0.2)
                ax.plot(xs_g, [b["p50"] for b in bands], "o-", color=COLOURS[g], ms=4,
                        label=GLASSES[g][0] + ": median, 5-95%")
            for field, marker, name in ((sim, "s", "paper: simulation"),
                                        (exp, "*", "paper: experiment")):
                if not field:
                    continue
                pts = [(c[xkey], float(paper[c][field])) for c in cases
                       if c in paper and paper[c][field]]
                if pts:
                    ax.scatter(*zip(*pts), marker=marker, s=60, color="k",
                               facecolors="none" if marker == "s" else "k", label=name,
                               zorder=3)
            ax.set_xlabel("impact speed (m/s), 12.8 um" if series == "speed"
                          else "sphere diameter (um), 50 m/s")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if row == 0 and col == 0:
                ax.legend(fontsize=7)
    fig.suptitle("Normal impacts with uncertainty bands (axisymmetric; K9 a/12-a/16, paper glass a/8-a/12; "
                 "inputs: prm/uncertainty/*.csv)", fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.figure), exist_ok=True)
    fig.savefig(a.figure, dpi=100)
    print("chart %s" % a.figure)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--glass", nargs="+", choices=sorted(GLASSES), default=["k9", "paper"])
    p.add_argument("--figure", default=os.path.join(ROOT, "doc/figures/uncertainty_bands.png"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--process-map", action="store_true",
                   help="the K9 glass's P(brittle) over diameter and speed instead")
    a = p.parse_args()
    if a.process_map:
        if a.figure == p.get_default("figure"):
            a.figure = os.path.join(ROOT, "doc/figures/process_map_k9_probability.png")
        return process_map(a)
    # The validation cases (N = 16) first for every glass, then the others.
    results = {g: {} for g in a.glass}
    for d, v, n in sorted(CASES, key=lambda c: -c[2]):
        for g in a.glass:
            results[g][(d, v)] = run_case(g, d, v, n, a.jobs)
    paper = paper_rows()
    print_table(a, results, paper)
    draw_chart(a, results, paper)


if __name__ == "__main__":
    sys.exit(main())
