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


# JH-2 material point (tests/material/jh2_paths): the driver files of
# prm/verification/jh2/.
base = f"{T}/material/jh2_paths.release"
if os.path.isdir(base):
    GPa = 1e9
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    for name, label in (("uniaxial_strain", "1 /s (rate factor 1)"),
                        ("uniaxial_strain_high_rate", "1e5 /s")):
        s = series(f"{base}/{name}/point.csv")
        load = np.arange(len(s["mu"])) <= np.argmax(s["mu"])
        ax.plot(s["mu"][load], s["axial_stress_Pa"][load] / GPa, label=label)
        j = summary(f"{base}/{name}/summary.json")
        ax.plot(j["yield_onset_mu"], j["yield_onset_axial_stress_Pa"] / GPa,
                "ko", ms=4)
    ax.axhline(5.95, color="gray", ls=":", label="HEL 5.95 GPa")
    ax.axhline(5.459, color="gray", ls="--", lw=0.8,
               label="onset at rate factor 1: 5.459 GPa")
    ax.set(xlabel="mu = rho/rho0 - 1", ylabel="axial stress (GPa)",
           title="uniaxial strain (loading)", xlim=(0, 0.12))
    ax.legend(fontsize=8)

    ax = axes[0, 1]
    s = series(f"{base}/hydrostatic/point.csv")
    mu = np.linspace(0, s["mu"].max(), 100)
    eos = 45.4 * mu - 138 * mu**2 + 290 * mu**3
    ax.plot(s["mu"], s["pressure_Pa"] / GPa, label="point, load and unload")
    ax.plot(mu, eos, "k:", label="EOS K1 mu + K2 mu^2 + K3 mu^3")
    ax.set(xlabel="mu", ylabel="pressure (GPa)", title="hydrostatic")
    ax.legend(fontsize=8)

    ax = axes[1, 0]
    s = series(f"{base}/pure_shear/point.csv")
    ax.plot(s["strain_xx"], s["equivalent_stress_Pa"] / GPa, label="sigma_eq")
    ax.axhline(0.430, color="gray", ls=":", label="intact strength at p = 0")
    ax2 = ax.twinx()
    ax2.plot(s["strain_xx"], s["damage"], "r--", label="damage")
    ax2.set_ylabel("damage D", color="r")
    ax.set(xlabel="F_xx - 1", ylabel="equivalent stress (GPa)",
           title="isochoric pure shear at p = 0")
    ax.legend(fontsize=8, loc="center right")

    ax = axes[1, 1]
    s = series(f"{base}/compression_then_shear/point.csv")
    ax.plot(s["pressure_Pa"] / GPa, s["equivalent_stress_Pa"] / GPa,
            label="point path")
    p = np.linspace(0, 5, 100)
    T_, PHEL, SH = 0.15, 2.92, 1.5 * (5.95 - 2.92)
    ax.plot(p, 0.93 * ((p + T_) / PHEL) ** 0.77 * SH, "k:", label="intact")
    ax.plot(p, np.minimum(0.088 * (p / PHEL) ** 0.35, 0.5) * SH, "k--",
            label="fractured")
    ax.set(xlabel="pressure (GPa)", ylabel="equivalent stress (GPa)",
           title="compression, then shear: damage and bulking")
    ax.legend(fontsize=8)
    fig.suptitle("JH-2 K9 glass (Table 1), crater --material-point")
    fig.tight_layout()
    fig.savefig(f"{OUT}/jh2_material_point.png", dpi=110)

# Plate impact (tests/scenes/plate_impact): axial stress profiles.
base = f"{T}/scenes/plate_impact.release"
if os.path.isdir(f"{base}/jh2"):
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for name, label in (("jh2", "JH-2, 1200 m/s"),
                        ("elastic", "elastic, 200 m/s"),
                        ("jh2_rate_off", "JH-2, C = 0, 1200 m/s")):
        if not os.path.isfile(f"{base}/{name}/stress_profile.csv"):
            continue
        s = series(f"{base}/{name}/stress_profile.csv")
        ax.plot(s["x_initial_m"] * 1e6, s["axial_stress_Pa"] / 1e9, label=label)
    j = summary(f"{base}/jh2/summary.json")
    ax.axhline(5.95, color="gray", ls=":", label="HEL 5.95 GPa")
    ax.axhline(j["precursor_axial_stress_Pa"] / 1e9, color="C0", ls="--",
               lw=0.8, label="measured precursor %.2f GPa"
               % (j["precursor_axial_stress_Pa"] / 1e9))
    if os.path.isfile(f"{base}/jh2_rate_off/summary.json"):
        j0 = summary(f"{base}/jh2_rate_off/summary.json")
        ax.axhline(5.459, color="C2", ls=":", lw=0.8,
                   label="onset at rate factor 1, 5.459 GPa")
        ax.axhline(j0["precursor_axial_stress_Pa"] / 1e9, color="C2", ls="--",
                   lw=0.8, label="C = 0 precursor %.2f GPa"
                   % (j0["precursor_axial_stress_Pa"] / 1e9))
    ax.axhline(j["theory_elastic_impact_stress_Pa"] / 1e9, color="gray",
               ls="-.", lw=0.8, label="elastic impact stress at 1200 m/s")
    ax.set(xlabel="initial distance from the impact plane (um)",
           ylabel="axial stress (GPa, compression +)",
           title="symmetric plate impact, t = %.3g ns" % (j["simulated_time_s"] * 1e9))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{OUT}/plate_impact.png", dpi=110)


def hertz_curves(j):
    """Hertz's impact history: m d'' = -4/3 E* sqrt(R) d^(3/2), d(0) = 0,
    d'(0) = V (full sphere), integrated with a fine RK4."""
    R = 0.5 * j["impactor_diameter_m"]
    V = j["impact_speed_m_per_s"]
    m = j["impactor_density_kg_per_m3"] * 4 / 3 * np.pi * R**3
    k = 4 / 3 * j["theory_hertz_effective_modulus_Pa"] * np.sqrt(R)
    tc = j["theory_hertz_contact_time_s"]
    n = 4000
    dt = 1.05 * tc / n
    d, v = 0.0, V
    t, D, F = [0.0], [0.0], [0.0]
    acc = lambda x: -k * max(x, 0.0) ** 1.5 / m  # noqa: E731
    for _ in range(n):
        k1v, k1x = acc(d), v
        k2v, k2x = acc(d + 0.5 * dt * k1x), v + 0.5 * dt * k1v
        k3v, k3x = acc(d + 0.5 * dt * k2x), v + 0.5 * dt * k2v
        k4v, k4x = acc(d + dt * k3x), v + dt * k3v
        d += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if d < 0:
            break
        t.append(t[-1] + dt)
        D.append(d)
        F.append(k * d**1.5)
    return np.array(t), np.array(D), np.array(F)


# Hertz impact: force and approach against time, rigid and deformable.
base = f"{T}/contact/hertz.release"
if os.path.isdir(base):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    colours = {"rigid": "C0", "deformable": "C3"}
    for name in ("rigid", "deformable"):
        s = series(f"{base}/{name}/time_series.csv")
        j = summary(f"{base}/{name}/summary.json")
        t0 = j["first_contact_time_s"]
        th, dh, fh = hertz_curves(j)
        lab = (f"{name}: {j['n_particles']} particles, dx "
               f"{j['particle_spacing_m'] * 1e9:.0f} nm, "
               f"{j['wall_time_s']:.0f} s wall")
        c = colours[name]
        axes[0].plot((s["time_s"] - t0) * 1e9,
                     s["normal_contact_force_N"] * 1e3, c, label=lab)
        axes[0].plot(th * 1e9, fh * 1e3, c + "--", lw=1,
                     label=f"Hertz, E* = "
                     f"{j['theory_hertz_effective_modulus_Pa'] / 1e9:.1f} GPa")
        axes[1].plot((s["time_s"] - t0) * 1e9, s["approach_m"] * 1e9, c,
                     label=f"{name}: max {j['max_approach_m'] * 1e9:.1f} nm")
        axes[1].plot(th * 1e9, dh * 1e9, c + "--", lw=1,
                     label=f"Hertz: {j['theory_hertz_max_approach_m'] * 1e9:.1f}"
                     " nm")
    axes[0].set_xlabel("time since first contact (ns)")
    axes[0].set_ylabel("contact force (mN, whole sphere)")
    axes[0].set_title("12.8 um sphere on elastic K9 glass, 5 m/s")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("time since first contact (ns)")
    axes[1].set_ylabel("approach (nm)")
    axes[1].set_title("approach of the sphere's centre of mass")
    axes[1].legend(fontsize=7)
    for ax in axes:
        ax.set_xlim(left=-1)
        ax.axhline(0, color="k", lw=0.5)
    fig.tight_layout()
    fig.savefig(f"{OUT}/hertz.png", dpi=110)
    print(f"wrote {OUT}/hertz.png")
