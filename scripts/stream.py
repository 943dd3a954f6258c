"""Charts of a stream run (Run/Scene = stream, doc/stream.md).

    scripts/stream DIR [--out FILE.png]

From DIR/impacts.csv and the last DIR/heightmap_K.csv: the cumulative
removed volume against the cumulative kinetic energy of the abrasive (the
slope is the erosion rate), the roughness Sa, Sq, Sz and the subsurface
damage depth after each impact, and the last height map (a profile in
plane strain). Writes DIR/stream.png (or FILE.png) and prints the totals.
"""

import argparse
import csv
import glob
import json
import os
import sys


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dir")
    p.add_argument("--out", default="")
    a = p.parse_args()
    path = os.path.join(a.dir, "impacts.csv")
    if not os.path.exists(path):
        sys.exit(f"stream: {path} not found (a Run/Scene = stream run writes it)")
    rows = [r for r in read_csv(path) if r.get("completed", "1") == "1"]
    if not rows:
        sys.exit("stream: no completed impact in " + path)
    summary = json.load(open(os.path.join(a.dir, "summary.json")))
    plane = summary.get("dimension") == 2
    unit_v = "um^3 per um" if plane else "um^3"
    e_cum, v_cum, e, v = [0.0], [0.0], 0.0, 0.0
    for r in rows:
        e += float(r["kinetic_energy_J"])
        v += float(r["removed_volume_m3"])
        e_cum.append(e)
        v_cum.append(v)
    k = list(range(1, len(rows) + 1))
    print(f"stream: {len(rows)} impacts, removed {v * 1e18 if not plane else v * 1e12:.4g} "
          f"{unit_v}, erosion rate {summary.get('erosion_rate_mm3_per_J', 0):.4g} mm^3/J, "
          f"{summary.get('erosion_rate_mg_per_kg', 0):.4g} mg/kg"
          + (" (per metre)" if plane else ""))
    maps = sorted(glob.glob(os.path.join(a.dir, "heightmap_*.csv")))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 3, figsize=(13, 3.8))
    scale_v = 1e12 if plane else 1e18
    axs[0].plot([x * (1e3 if plane else 1e9) for x in e_cum], [x * scale_v for x in v_cum], "o-", ms=3)
    axs[0].set_xlabel("abrasive kinetic energy, cumulative (" + ("mJ per m" if plane else "nJ") + ")")
    axs[0].set_ylabel("removed glass, cumulative (" + unit_v + ")")
    axs[0].set_title("removal (slope: erosion rate)", fontsize=9)
    for key, name in (("Sa_m", "Sa"), ("Sq_m", "Sq"), ("Sz_m", "Sz")):
        axs[1].plot(k, [float(r[key]) * 1e9 for r in rows], "o-", ms=3, label=name)
    axs[1].plot(k, [float(r["damage_depth_p95_m"]) * 1e9 for r in rows], "s--", ms=3,
                label="damage depth, 95%")
    axs[1].set_yscale("log")
    axs[1].set_xlabel("impacts")
    axs[1].set_ylabel("nm")
    axs[1].legend(fontsize=7)
    axs[1].set_title("roughness (ISO 25178) and subsurface damage", fontsize=9)
    if maps:
        m = read_csv(maps[-1])
        x = [float(r["x_m"]) * 1e6 for r in m]
        y = [float(r["y_m"]) * 1e6 for r in m]
        z = [float(r["z_m"]) * 1e9 for r in m]
        if plane:
            axs[2].plot(x, z, "-")
            axs[2].set_xlabel("x (um)")
            axs[2].set_ylabel("surface height (nm)")
        else:
            # The cells on their grid (NaN where no glass is).
            import numpy as np
            xs, ys = sorted(set(x)), sorted(set(y))
            Z = np.full((len(ys), len(xs)), np.nan)
            ix = {v: i for i, v in enumerate(xs)}
            iy = {v: i for i, v in enumerate(ys)}
            for xi, yi, zi in zip(x, y, z):
                Z[iy[yi], ix[xi]] = zi
            h = (xs[1] - xs[0]) if len(xs) > 1 else 1.0
            sc = axs[2].imshow(Z, origin="lower", cmap="viridis",
                               extent=[xs[0] - h / 2, xs[-1] + h / 2,
                                       ys[0] - h / 2, ys[-1] + h / 2])
            fig.colorbar(sc, ax=axs[2], label="height (nm)")
            axs[2].set_xlabel("x (um)")
            axs[2].set_ylabel("y (um)")
            axs[2].set_aspect("equal")
        axs[2].set_title(os.path.basename(maps[-1]), fontsize=9)
    fig.tight_layout()
    out = a.out or os.path.join(a.dir, "stream.png")
    fig.savefig(out, dpi=110)
    print("stream: " + out)


if __name__ == "__main__":
    main()
