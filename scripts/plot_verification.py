"""Charts of the verification scenes, from the test outputs in build/tests/."""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from crater_vtu import read_pvd, read_vtu  # noqa: E402

T = os.environ.get("CRATER_TEST_OUTPUT", "build/tests")
OUT = "doc/figures"
os.makedirs(OUT, exist_ok=True)


def series(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def summary(path):
    return json.load(open(path))


# Clamped plate: tip deflection against time for each run.
base = f"{T}/scenes/oscillating_plate.release"
if os.path.isdir(base):
    fig, ax = plt.subplots(figsize=(8, 4))
    for name, label in (("coarse", "cell centred, dx = 0.002"),
                        ("fine", "cell centred, dx = 0.001"),
                        ("pysph_lattice", "PySPH lattice, dx = 0.002")):
        s = series(f"{base}/{name}/time_series.csv")
        j = summary(f"{base}/{name}/summary.json")
        ax.plot(s["time_s"], s["tip_deflection_m"] * 1e3,
                label=f"{label}: T = {j['period_s']:.4f} s")
    Tth = j["theory_period_s"]
    t = np.linspace(0, s["time_s"][-1], 400)
    amp = summary(f"{base}/fine/summary.json")["tip_amplitude_m"] * 1e3
    ax.plot(t, amp * np.sin(2 * np.pi * t / Tth), "k--", lw=1,
            label=f"thin-plate period {Tth:.4f} s (amplitude of the fine run)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("tip deflection (mm)")
    ax.set_title("Clamped plate, Vf = 0.01 (PySPH's example: T = 0.2954 s)")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(f"{OUT}/oscillating_plate.png", dpi=110)
    print(f"wrote {OUT}/oscillating_plate.png")

# Wave speed: probe velocities.
base = f"{T}/scenes/wave_speed.release"
if os.path.isdir(base):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, name in zip(axes, ("uniaxial", "thin_bar")):
        s = series(f"{base}/{name}/time_series.csv")
        j = summary(f"{base}/{name}/summary.json")
        ax.plot(s["time_s"] * 1e9, s["probe1_velocity_m_per_s"], label="station 1")
        ax.plot(s["time_s"] * 1e9, s["probe2_velocity_m_per_s"], label="station 2")
        ax.set_title(f"{j['wave_mode']}: {j['wave_speed_m_per_s']:.0f} m/s "
                     f"(theory {j['theory_wave_speed_m_per_s']:.0f})", fontsize=10)
        ax.set_xlabel("time (ns)")
        ax.set_ylabel("v_x at station (m/s)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{OUT}/wave_speed.png", dpi=110)
    print(f"wrote {OUT}/wave_speed.png")

# Rings: final state with and without artificial stress, and energies.
base = f"{T}/scenes/rings.release"
if os.path.isdir(base):
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, name, title in ((axes[0], "with", "with artificial stress"),
                            (axes[1], "without", "without artificial stress")):
        frames = read_pvd(f"{base}/{name}/particles.pvd")
        t, f = frames[-1]
        p, d = read_vtu(f)
        ax.scatter(p[:, 0], p[:, 1], s=0.15, c=d["body"], cmap="coolwarm")
        j = summary(f"{base}/{name}/summary.json")
        ax.set_title(f"{title}, t = {t:.2e} s\nintact: {j['intact']}, "
                     f"largest piece {100 * j['largest_piece_fraction']:.1f}%",
                     fontsize=10)
        ax.set_aspect("equal")
    for name, ls in (("with", "-"), ("without", "--")):
        s = series(f"{base}/{name}/time_series.csv")
        axes[2].plot(s["time_s"], s["kinetic_energy_J"], ls, color="C0",
                     label=f"kinetic ({name})")
        axes[2].plot(s["time_s"], s["total_energy_J"], ls, color="k",
                     label=f"total ({name})")
    axes[2].set_xlabel("time (s)")
    axes[2].set_ylabel("energy (J per m of thickness)")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{OUT}/rings.png", dpi=110)
    print(f"wrote {OUT}/rings.png")
