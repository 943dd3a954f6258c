"""Pictures and a one-page report of one impact run.

    scripts/report DIR [--out OUT]

DIR is a run's output directory (summary.json, time_series.csv,
particles.pvd or particles.xdmf, impactor.pvd). Writes into OUT (default
DIR/report):
  crater_profile.png   the glass surface after the impact against the
                       distance from the impact point, with the crater's
                       depth and width and the paper's where the case is
                       the paper's (prm/cao2021/paper.csv)
  damage_section.png   the section through the impact point (the symmetry
                       plane), coloured by compressive damage and by tensile
                       damage apart, with the impactor's outline
  contact_energy.png   the normal contact force and the energies against time
  track.png            oblique impacts: the impactor centre's path
  report.md            the headline figures and the pictures
Needs numpy and matplotlib (Debian: python3-matplotlib); reads HDF5 frames
with h5py (python3-h5py) when the run wrote them.
"""
import argparse
import csv
import json
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crater_vtu import read_pvd, read_vtu  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def paper_case(s):
    """The paper's row of this sphere, speed and angle (within 1%), or None."""
    path = os.path.join(ROOT, "prm/cao2021/paper.csv")
    if not os.path.exists(path):
        return None
    near = lambda a, b: abs(a - b) <= 0.01 * abs(b)  # noqa: E731
    for r in csv.DictReader(open(path)):
        if (near(s["impactor_diameter_m"] * 1e6, float(r["diameter_um"]))
                and near(s["impact_speed_m_per_s"], float(r["speed_m_per_s"]))
                and near(s["impact_angle_deg"], float(r["angle_deg"]))):
            return r
    return None


def value(r, key):
    try:
        return float(r[key])
    except (TypeError, ValueError, KeyError):
        return None


def frames(run):
    """[(time, points, fields)] loader of the particle frames, first and last."""
    pvd = os.path.join(run, "particles.pvd")
    if os.path.exists(pvd):
        series = read_pvd(pvd)
        return [(t, lambda f=f: read_vtu(f)) for t, f in (series[0], series[-1])]
    xdmf = os.path.join(run, "particles.xdmf")
    if os.path.exists(xdmf):
        import h5py
        text = open(xdmf).read()
        times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', text)]
        files = sorted(set(re.findall(r"(particles_\d+\.h5):", text)),
                       key=lambda f: int(re.search(r"(\d+)", f).group(1)))

        def load(name):
            with h5py.File(os.path.join(run, name), "r") as h:
                fields = {k: np.array(h[k]) for k in h.keys()
                          if k not in ("coordinates_m", "cells")}
                for k, v in list(fields.items()):
                    if v.ndim == 2 and v.shape[1] == 1:
                        fields[k] = v[:, 0]
                return np.array(h["coordinates_m"]), fields
        return [(times[0], lambda: load(files[0])), (times[-1], lambda: load(files[-1]))]
    sys.exit(f"report: no particles.pvd or particles.xdmf in {run}")


def series(run):
    rows = list(csv.DictReader(open(os.path.join(run, "time_series.csv"))))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out")
    args = ap.parse_args()
    run = args.run
    out = args.out or os.path.join(run, "report")
    os.makedirs(out, exist_ok=True)
    s = json.load(open(os.path.join(run, "summary.json")))
    if s.get("scene") != "impact":
        sys.exit(f"report: {run} is a {s.get('scene')} run; the report is of impacts")
    if s.get("status") == "failed" or "crater_found" not in s:
        sys.exit(f"report: the run in {run} did not finish its analysis (status "
                 f"{s.get('status')}: {s.get('status_reason', '')}); nothing to draw")
    dx = s["particle_spacing_m"]
    two_d = s["dimension"] == 2
    up = 1 if two_d else 2           # the axis normal to the glass surface
    axisym = s["geometry"] == "axisymmetric"
    paper = paper_case(s)
    um = 1e6
    (t0, first), (t1, last) = frames(run)
    p0, a0 = first()
    p1, a1 = last()
    glass0 = a0["body"] == 0 if "body" in a0 else np.ones(len(p0), bool)
    # Particles by their stable number: the first frame gives where each was.
    order0 = np.argsort(a0["id"])
    x0 = p0[order0]
    by_id = np.empty(len(p1), int)
    by_id[np.searchsorted(a0["id"][order0], a1["id"])] = np.arange(len(p1))
    x1 = p1[by_id]
    f1 = {k: (v[by_id] if len(v) == len(p1) else v) for k, v in a1.items()}
    glass = glass0[order0] & (f1["fixed"] == 0 if "fixed" in f1 else True)
    # The impact point: at the origin of the surface; oblique runs keep it.
    lateral = [0] if two_d else [0, 1]
    r0 = np.sqrt(np.sum(x0[:, lateral] ** 2, axis=1))
    top = glass & (x0[:, up] > x0[glass, up].max() - 0.5 * dx)
    pictures = []

    # 1. Crater profile.
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    sel = top & (r0 < 4 * max(s.get("crater_width_m", 0), 4 * dx))
    if s["impact_angle_deg"] >= 90 or two_d:
        xs = r0[sel] * um
        ax.set_xlabel("distance from the impact point r (um)")
    else:
        xs = x0[sel, 0] * um
        ax.set_xlabel("x along the track (um), the row nearest the plane y = 0")
        sel = sel & (np.abs(x0[:, 1]) < dx)
        xs = x0[sel, 0] * um
    dz = (x1[sel, up] - x0[sel, up]) * um
    ax.plot(xs, dz, ".", ms=4, color="0.3", label="surface particles after the impact")
    normal = s["impact_angle_deg"] >= 90 or two_d
    if s.get("crater_found"):
        d, w = s["crater_depth_m"] * um, s["crater_width_m"] * um
        ax.axhline(-d, color="C0", ls="--", lw=1,
                   label=f"crater depth {d:.3g} um (width {w:.3g} um)")
        if normal:
            ax.axvline(w / 2, color="C0", ls=":", lw=1, label=f"half width {w / 2:.3g} um")
    pd, pw = value(paper or {}, "depth_simulation_um"), value(paper or {}, "width_simulation_um")
    if pd:
        ax.axhline(-pd, color="C3", ls="--", lw=1,
                   label=f"paper's simulation {pd} um deep ({pw} um wide)")
        if normal:
            ax.axvline(pw / 2, color="C3", ls=":", lw=1, label=f"paper's half width {pw / 2} um")
    ed = value(paper or {}, "depth_experiment_um")
    if ed:
        ax.axhline(-ed, color="C2", ls="-.", lw=1, label=f"paper's experiment {ed} um deep")
    ax.set_ylabel("surface displacement (um)")
    ax.set_title(f"{s['impactor_diameter_m'] * um:.3g} um at {s['impact_speed_m_per_s']:.3g} "
                 f"m/s, {s['impact_angle_deg']:.3g} deg, {s['material']} glass, "
                 f"dx {dx * um:.2g} um", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crater_profile.png"), dpi=110)
    plt.close(fig)
    pictures.append(("Crater profile", "crater_profile.png"))

    # 2. Damage in the section through the impact point.
    if two_d:
        layer = glass
        hx, hz = x1[layer, 0], x1[layer, 1]
    else:
        # The row of particles nearest the plane y = 0 (the symmetry plane
        # of the quarter and half models).
        ymin = np.min(np.abs(x0[glass, 1]))
        layer = glass & (np.abs(x0[:, 1]) < ymin + 0.5 * dx)
        hx, hz = x1[layer, 0], x1[layer, 2]
    # A polyhedron's contact is far smaller than its size: frame the block.
    shape = "impactor_volume_m3" in s
    reach = (min(np.abs(x0[glass, 0]).max(), 2.5 * max(s.get("crater_width_m") or 0, 10 * dx))
             if shape else
             2.5 * max(s.get("crater_width_m") or 0, s["impactor_diameter_m"] / 2))
    depth = min(reach, 1.1 * s.get("subsurface_damage_depth_m", reach) + 2 * dx)
    if shape:
        depth = max(depth, 0.5 * reach)
    # Mirrored only where x = 0 is a symmetry plane (normal impacts on the
    # quarter or half model, rings); an oblique run's half spans both x.
    mirror = bool(x0[glass, 0].min() >= 0)
    fig, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    # Squares about one spacing wide (an axis spans about 260 points).
    size = max(1.0, (260 * dx / (2 * reach)) ** 2)
    for ax, key, name in ((axs[0], "damage", "compressive damage D"),
                          (axs[1], "tensile_damage", "tensile damage")):
        c = f1[key][layer] if key in f1 else np.zeros(layer.sum())
        sc = ax.scatter(hx * um, hz * um, c=c, s=size, marker="s", cmap="inferno_r",
                        vmin=0, vmax=1, linewidths=0)
        if mirror:
            ax.scatter(-hx * um, hz * um, c=c, s=size, marker="s", cmap="inferno_r",
                       vmin=0, vmax=1, linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlim(-reach * um, reach * um)
        ax.set_ylim(-depth * um, (0.5 * depth if shape else 0.6 * s["impactor_diameter_m"]) * um)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("r (um)" if axisym else "x (um)")
    axs[0].set_ylabel(("y" if two_d else "z") + " (um)")
    fig.colorbar(sc, ax=list(axs), shrink=0.8)
    ipvd = os.path.join(run, "impactor.pvd")
    if os.path.exists(ipvd) and not shape:
        # The sphere at the end: its centre from its mesh (on the axis or
        # the plane x = 0 where that is a symmetry plane) and its radius.
        pi, _ = read_vtu(read_pvd(ipvd)[-1][1])
        # The cut planes are vertical: the vertical extent's middle is the
        # centre, and across the middle of x unless x = 0 is a symmetry plane.
        cu = 0.0 if mirror else 0.5 * (pi[:, 0].max() + pi[:, 0].min())
        cv = 0.5 * (pi[:, up].max() + pi[:, up].min())
        R = s["impactor_diameter_m"] / 2
        a_ = np.linspace(0, 2 * np.pi, 181)
        for ax in axs:
            ax.plot((cu + R * np.cos(a_)) * um, (cv + R * np.sin(a_)) * um, "-",
                    lw=1.2, color="C0")
    fig.suptitle(f"{s['removal_mode']} ({s.get('crack_kind', '')})"
                 + ("; the impactor (blue) at the end" if not shape else
                    f"; the {s['impactor_geometry']}'s outline is not drawn")
                 + (", the section mirrored" if mirror else ""),
                 fontsize=9)
    fig.savefig(os.path.join(out, "damage_section.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    pictures.append(("Damage in the section through the impact point", "damage_section.png"))

    # 3. Contact force and energies against time.
    ts = series(run)
    t = ts["time_s"] * 1e9
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.6))
    axs[0].plot(t, ts["normal_contact_force_N"] * 1e3, color="k")
    if "theory_hertz_max_force_N" in s:
        axs[0].axhline(s["theory_hertz_max_force_N"] * 1e3, color="C3", ls="--", lw=1,
                       label="elastic Hertz, peak")
        axs[0].legend(fontsize=7)
    axs[0].set_xlabel("t (ns)")
    axs[0].set_ylabel("normal contact force (mN)")
    for key, name in (("impactor_kinetic_energy_J", "impactor kinetic"),
                      ("impactor_strain_energy_J", "impactor strain"),
                      ("kinetic_energy_J", "glass kinetic"),
                      ("internal_energy_J", "glass internal"),
                      ("contact_energy_J", "contact springs"),
                      ("absorbed_energy_J", "absorbed by the faces"),
                      ("system_total_energy_J", "total")):
        if key in ts:
            # The series holds the modelled part (a quarter or half in 3D);
            # the force column is already the whole sphere's.
            axs[1].plot(t, ts[key] / s.get("symmetry_fraction", 1) * 1e9, label=name,
                        lw=1.2 if key != "system_total_energy_J" else 2)
    axs[1].set_xlabel("t (ns)")
    axs[1].set_ylabel("energy of the whole sphere and glass (nJ)")
    axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "contact_energy.png"), dpi=110)
    plt.close(fig)
    pictures.append(("Contact force and energies", "contact_energy.png"))

    # 4. The track of an oblique impact.
    if s["impact_angle_deg"] < 90 and not two_d:
        vx, vz = ts["impactor_velocity_x_m_per_s"], ts["impactor_velocity_z_m_per_s"]
        tt = ts["time_s"]
        xs = np.concatenate(([0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * np.diff(tt))))
        zs = np.concatenate(([0], np.cumsum(0.5 * (vz[1:] + vz[:-1]) * np.diff(tt))))
        fig, ax = plt.subplots(figsize=(6.4, 3.2))
        # The sphere's lowest point starts at the glass surface (the initial
        # gap is a few nm); below zero it is inside the original surface.
        ax.plot(xs * um, zs * um, color="k")
        ax.axhline(0, color="0.5", lw=0.8)
        if s.get("crater_found"):
            ax.axhline(-s["crater_depth_m"] * um, color="C0", ls="--", lw=1,
                       label=f"crater depth {s['crater_depth_m'] * um:.3g} um")
            ax.legend(fontsize=7)
        ax.set_xlabel("x travelled by the centre (um)")
        ax.set_ylabel("lowest point of the sphere (um)")
        ax.set_title(f"track at {s['impact_angle_deg']:.3g} deg; rebound at "
                     f"{s.get('rebound_angle_deg', float('nan')):.3g} deg", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "track.png"), dpi=110)
        plt.close(fig)
        pictures.append(("Track of the impactor", "track.png"))

    # 5. report.md
    lines = [f"# Impact: {s['impactor_diameter_m'] * um:.3g} um {s['impactor_type']} "
             f"{s['impactor_geometry'] if 'impactor_volume_m3' in s else 'sphere'} at "
             f"{s['impact_speed_m_per_s']:.3g} m/s, {s['impact_angle_deg']:.3g} deg, "
             f"{s['material']} glass", "",
             f"Run: `{os.path.abspath(run)}`; {s['geometry']}, {s['n_particles']} particles, "
             f"spacing {dx * um:.3g} um, {s['n_steps']} steps in {s['wall_time_s']:.3g} s; "
             f"status {s['status']}.", "",
             "| figure | this run | paper's simulation | paper's experiment |",
             "|---|---|---|---|"]

    def cell(x):
        return "" if x is None else f"{x:.3g}"
    d = s["crater_depth_m"] * um if s.get("crater_found") else None
    w = s["crater_width_m"] * um if s.get("crater_found") else None
    lines.append(f"| crater depth (um) | {cell(d) or 'no crater'} | {cell(pd)} | {cell(ed)} |")
    lines.append(f"| crater width (um) | {cell(w) or 'no crater'} | {cell(pw)} | "
                 f"{cell(value(paper or {}, 'width_experiment_um'))} |")
    lines.append(f"| removal mode | {s['removal_mode']} ({s.get('crack_kind', '')}) | "
                 f"{(paper or {}).get('removal_mode', '')} | |")
    lines.append(f"| peak contact force (mN) | {s['max_contact_force_N'] * 1e3:.3g} "
                 f"(elastic Hertz {s.get('theory_hertz_max_force_N', 0) * 1e3:.3g}) | | |")
    lines.append(f"| energy loss | {100 * s['energy_loss_fraction']:.3g}% | | |")
    lines.append(f"| rebound speed (m/s) | {s.get('rebound_speed_m_per_s', 0):.3g} | | |")
    lines.append("")
    for title, f in pictures:
        lines += [f"## {title}", "", f"![{title}]({f})", ""]
    lines.append("Every figure of the run is in summary.json (doc/erosion.md defines "
                 "each key).")
    open(os.path.join(out, "report.md"), "w").write("\n".join(lines) + "\n")
    print(f"report: {len(pictures)} pictures and report.md in {out}")


if __name__ == "__main__":
    main()
