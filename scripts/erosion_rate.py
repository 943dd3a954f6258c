"""Erosion rate of a stream against impact speed and angle (doc/stream.md).

    scripts/erosion-rate prm/stream/rate_3d.prm --out DIR \\
        [--speeds 20,35,50,65,80] [--angles 90,45] [--models JH-2,K9] [--jobs N]
        [--collect]

Runs the stream file once for every glass model, angle and speed
(--set Material/Model, Impactor/Angle, Impactor/Speed; scripts/sweep's
runner, so an interrupted study resumes; --collect runs nothing and reads
the runs already in DIR), then from each summary.json the
erosion E (removed glass mass per abrasive mass, mg/kg) and the removed
volume per kinetic energy (mm^3/J). Prints a table, the exponent k of
E ~ v^k (least squares in log-log over the speeds that removed glass, at
the first angle), the erosion classification value ECV = E(45)/E(90) at the
speeds run at both, and writes DIR/erosion_rate.csv and DIR/erosion_rate.png
(E against v with the fit and the published slopes 7/3 and 19/6).
"""
import argparse
import csv
import json
import math
import os
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep import run_one, study_options  # noqa: E402


def fit_exponent(points):
    """k and ln A of E = A v^k by least squares in log-log."""
    xs = [math.log(v) for v, _ in points]
    ys = [math.log(e) for _, e in points]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return k, my - k * mx


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("prm")
    p.add_argument("--out", required=True)
    p.add_argument("--speeds", default="20,35,50,65,80")
    p.add_argument("--angles", default="90")
    p.add_argument("--models", default="JH-2")
    p.add_argument("--collect", action="store_true",
                   help="run nothing: table, fit and chart of the runs in --out")
    a, threads = study_options(p, "erosion-rate")
    speeds = [float(s) for s in a.speeds.split(",")]
    angles = [float(s) for s in a.angles.split(",")]
    models = a.models.split(",")
    runs = [(m, th, v) for m in models for th in angles for v in speeds]

    def name(m, th, v):
        return f"{m}_{th:g}deg_{v:g}ms"

    def one(run):
        m, th, v = run
        sets = a.set + [f"Material/Model={m}", f"Impactor/Angle={th:g}",
                        f"Impactor/Speed={v:g}"]
        return run_one(a.prm, a.out, sets, threads, a.binary, name(m, th, v))

    if a.collect:
        results = [(name(*r), None, 0.0) for r in runs]
    else:
        with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            results = list(pool.map(one, runs))
    rows = []
    for (m, th, v), (_, _, wall) in zip(runs, results):
        f = os.path.join(a.out, name(m, th, v), "summary.json")
        if wall < 0 or not os.path.exists(f):
            print(f"erosion-rate: {name(m, th, v)} failed or not run, left out")
            continue
        s = json.load(open(f))
        rows.append({
            "model": m, "angle_deg": th, "speed_m_per_s": v,
            "impacts": s.get("stream_impacts", 0),
            "brittle": s.get("stream_brittle_impacts", 0),
            "stuck": s.get("stream_stuck_impacts", 0),
            "removed_volume_um3": s.get("stream_removed_volume_m3", 0) * 1e18,
            "kinetic_energy_J": s.get("stream_kinetic_energy_J", 0),
            "erosion_mm3_per_J": s.get("erosion_rate_mm3_per_J", 0),
            "erosion_mg_per_kg": s.get("erosion_rate_mg_per_kg", 0),
            "Sa_nm": s.get("surface_Sa_m", 0) * 1e9,
            "damage_depth_p95_um": s.get("stream_damage_depth_p95_m", 0) * 1e6,
            "energy_error": s.get("energy_error_relative", 0),
            "wall_time_s": s.get("wall_time_s", 0),
        })
    if not rows:
        sys.exit("erosion-rate: no run finished")
    with open(os.path.join(a.out, "erosion_rate.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"{'model':6s} {'angle':>5s} {'v m/s':>6s} {'imp':>4s} {'brit':>4s} "
          f"{'stuck':>5s} {'removed um3':>11s} {'mm3/J':>9s} {'mg/kg':>9s} "
          f"{'Sa nm':>7s} {'dmg95 um':>8s} {'min':>5s}")
    for r in rows:
        print(f"{r['model']:6s} {r['angle_deg']:5g} {r['speed_m_per_s']:6g} "
              f"{r['impacts']:4d} {r['brittle']:4d} {r['stuck']:5d} "
              f"{r['removed_volume_um3']:11.3f} {r['erosion_mm3_per_J']:9.3g} "
              f"{r['erosion_mg_per_kg']:9.3g} {r['Sa_nm']:7.1f} "
              f"{r['damage_depth_p95_um']:8.2f} {r['wall_time_s'] / 60:5.1f}")
    fits = {}
    for m in models:
        pts = [(r["speed_m_per_s"], r["erosion_mg_per_kg"]) for r in rows
               if r["model"] == m and r["angle_deg"] == angles[0]
               and r["erosion_mg_per_kg"] > 0]
        if len(pts) >= 2:
            fits[m] = fit_exponent(pts)
            print(f"{m}: E ~ v^k at {angles[0]:g} deg: k = {fits[m][0]:.2f} "
                  f"over {len(pts)} speeds that removed glass "
                  f"({min(v for v, _ in pts):g}-{max(v for v, _ in pts):g} m/s); "
                  "published 7/3 = 2.33 (Buijs & Pasmans), 19/6 = 3.17 (Evans)")
        else:
            print(f"{m}: fewer than two speeds removed glass: no exponent")
        for v in speeds:
            e = {r["angle_deg"]: r["erosion_mg_per_kg"] for r in rows
                 if r["model"] == m and r["speed_m_per_s"] == v}
            if 45 in e and 90 in e:
                print(f"{m}: ECV = E(45)/E(90) at {v:g} m/s = "
                      + (f"{e[45] / e[90]:.2f}" if e[90] > 0 else
                         "undefined (nothing removed at 90 deg)")
                      + " (Wensink & Elwenspoek: about 0.45 brittle, above 1 ductile)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("erosion-rate: no matplotlib (use /usr/bin/python3): no chart")
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    marks = "os^vD"
    for i, m in enumerate(models):
        for j, th in enumerate(angles):
            pts = [(r["speed_m_per_s"], r["erosion_mg_per_kg"]) for r in rows
                   if r["model"] == m and r["angle_deg"] == th
                   and r["erosion_mg_per_kg"] > 0]
            if pts:
                ax.loglog(*zip(*pts), marks[(i + j) % 5],
                          label=f"{m}, {th:g} deg")
        if m in fits:
            k, ln_a = fits[m]
            vs = [min(speeds), max(speeds)]
            ax.loglog(vs, [math.exp(ln_a) * v ** k for v in vs], "-", lw=1,
                      label=f"{m} fit: k = {k:.2f}")
            v0 = max(speeds)
            e0 = math.exp(ln_a) * v0 ** k
            for slope, style in ((7 / 3, ":"), (19 / 6, "--")):
                ax.loglog(vs, [e0 * (v / v0) ** slope for v in vs], style,
                          color="gray", lw=1)
    ax.plot([], [], ":", color="gray", label="slope 7/3 (Buijs & Pasmans)")
    ax.plot([], [], "--", color="gray", label="slope 19/6 (Evans et al.)")
    ax.set_xlabel("impact speed (m/s)")
    ax.set_ylabel("erosion E (mg of glass per kg of abrasive)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "erosion_rate.png"), dpi=120)
    print(f"erosion-rate: {a.out}/erosion_rate.csv, {a.out}/erosion_rate.png")


if __name__ == "__main__":
    main()
