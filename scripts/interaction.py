"""Crater interaction: the spacing below which two impacts interact (doc/stream.md).

    scripts/crater-interaction FILE.prm --out DIR [--spacings 0,1,2,4,6,8,10]
        [--jobs N] [--set "Sub/Entry=value"]...

For each spacing s (um) runs the stream file twice: two impacts aimed at
(-s/2, 0) and (s/2, 0), and one impact at (s/2, 0) alone (Stream/Target =
points; scripts/sweep's runner, so an interrupted study resumes). Compares
the second impact of the pair with the single one from impacts.csv: its
own crater's depth, volume and width, the energy it gave the glass and its
rebound, as ratios; prints a table against s / d (d the impactor's
diameter) and writes DIR/interaction.csv and DIR/interaction.png.
"""
import argparse
import csv
import os
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from stream import read_csv as rows_of  # noqa: E402
from sweep import run_one, study_options  # noqa: E402

FIGURES = [("depth_m", "depth"), ("crater_volume_m3", "volume"),
           ("crater_width_m", "width"), ("energy_to_glass_J", "energy"),
           ("rebound_speed_m_per_s", "rebound")]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("prm")
    p.add_argument("--out", required=True)
    p.add_argument("--spacings", default="0,1,2,4,6,8,10")
    a, threads = study_options(p, "crater-interaction")
    spacings = [float(s) for s in a.spacings.split(",")]
    runs = []
    for s in spacings:
        h = 0.5 * s * 1e-6
        runs.append((f"pair_{s:g}um", ["Stream/Number of impacts=2",
                                       f"Stream/Aim points={-h:g}, 0; {h:g}, 0"]))
        runs.append((f"single_{s:g}um", ["Stream/Number of impacts=1",
                                         f"Stream/Aim points={h:g}, 0"]))

    def one(run):
        name, sets = run
        sets = a.set + ["Stream/Target=points"] + sets
        return run_one(a.prm, a.out, sets, threads, a.binary, name)

    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        list(pool.map(one, runs))
    table = []
    for s in spacings:
        try:
            second = rows_of(os.path.join(a.out, f"pair_{s:g}um", "impacts.csv"))[1]
            single = rows_of(os.path.join(a.out, f"single_{s:g}um", "impacts.csv"))[0]
        except (OSError, IndexError):
            print(f"crater-interaction: spacing {s:g} um did not finish, left out")
            continue
        d = float(single["diameter_m"]) * 1e6
        row = {"spacing_um": s, "spacing_over_diameter": s / d}
        for key, short in FIGURES:
            ref = float(single[key])
            row[short + "_ratio"] = float(second[key]) / ref if ref != 0 else float("nan")
        row["single_depth_nm"] = float(single["depth_m"]) * 1e9
        row["second_depth_nm"] = float(second["depth_m"]) * 1e9
        table.append(row)
    if not table:
        sys.exit("crater-interaction: no spacing finished")
    with open(os.path.join(a.out, "interaction.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    print("the second of two impacts s apart against one impact at its point:")
    print(f"{'s um':>6s} {'s/d':>6s} " + " ".join(f"{k:>8s}" for _, k in FIGURES)
          + f" {'depth nm (single, second)':>26s}")
    for r in table:
        print(f"{r['spacing_um']:6g} {r['spacing_over_diameter']:6.3f} "
              + " ".join(f"{r[k + '_ratio']:8.3f}" for _, k in FIGURES)
              + f" {r['single_depth_nm']:12.1f} {r['second_depth_nm']:12.1f}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("crater-interaction: no matplotlib (use /usr/bin/python3): no chart")
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    x = [r["spacing_over_diameter"] for r in table]
    for _, k in FIGURES:
        ax.plot(x, [r[k + "_ratio"] for r in table], "o-", label=k)
    ax.axhline(1, color="gray", lw=0.8)
    ax.axvline(0.6, color="gray", ls="--", lw=0.8)
    ax.text(0.61, ax.get_ylim()[1], " 0.6 d (Friction 2022)", va="top", fontsize=8)
    ax.set_xlabel("spacing of the two impacts / impactor diameter")
    ax.set_ylabel("second impact / single impact")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "interaction.png"), dpi=120)
    print(f"crater-interaction: {a.out}/interaction.csv, {a.out}/interaction.png")


if __name__ == "__main__":
    main()
