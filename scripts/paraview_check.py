"""Check that ParaView itself reads every output kind of crater (pvpython).

    scripts/paraview-check DIR [DIR ...]

For each run directory: opens particles.pvd (VTU frames) or particles.xdmf
(HDF5 frames) and impactor.pvd with ParaView's readers and checks
  - the number of frames and the last frame's time against the series file
    and summary.json (simulated_time_s);
  - the point count against summary.json (n_particles);
  - every array doc/ lists, with its number of components;
  - the last frame's values as ParaView reads them against the file's bytes
    decoded without ParaView (scripts/crater_vtu.py, or h5py for HDF5):
    positions and every array, to the last bit (VTU is Float32, HDF5 double).
  - a stream's heightmaps.xdmf: every height map, and the last one's
    points and heights against its heightmap_K.csv.
Prints one PASS or FAIL line per check and exits 1 on any FAIL.
"""
import json
import os
import re
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import PVDReader, XDMFReader
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crater_vtu import read_pvd, read_vtu  # noqa: E402

# The arrays doc/ lists (README, doc/robustness.md), with their components.
PARTICLE_ARRAYS = {"velocity_m_per_s": 3, "stress_Pa": 9, "von_mises_stress_Pa": 1,
                   "pressure_Pa": 1, "density_kg_per_m3": 1,
                   "internal_energy_J_per_kg": 1, "damage": 1, "tensile_damage": 1,
                   "plastic_strain": 1, "bulking_pressure_Pa": 1, "body": 1,
                   "fixed": 1, "id": 1}
IMPACTOR_ARRAYS = {"displacement_m": 3, "velocity_m_per_s": 3,
                   "contact_traction_Pa": 3, "von_mises_stress_Pa": 1, "pressure_Pa": 1}
failures = 0


def check(what, ok, detail=""):
    global failures
    print(("PASS " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    failures += not ok


def fetch(reader, t):
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


def arrays_of(data):
    pd = data.GetPointData()
    return {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k))
            for k in range(pd.GetNumberOfArrays())}


def check_run(run):
    s = json.load(open(os.path.join(run, "summary.json")))
    name = os.path.basename(os.path.normpath(run))
    plane_strain = s["geometry"] == "plane strain"
    hdf5 = os.path.exists(os.path.join(run, "particles.xdmf"))
    kind = ("HDF5/XDMF" if hdf5 else "VTU/PVD") + f", {s['geometry']}, " \
        f"{s.get('mpi_ranks', 1)} rank(s)"
    if hdf5:
        xdmf = os.path.join(run, "particles.xdmf")
        reader = XDMFReader(FileNames=[xdmf])
        text = open(xdmf).read()
        files = re.findall(r"(particles_\d+\.h5):/coordinates_m", text)
        times = [float(x) for x in re.findall(r'<Time Value="([^"]+)"', text)]
    else:
        pvd = os.path.join(run, "particles.pvd")
        reader = PVDReader(FileName=pvd)
        series = read_pvd(pvd)
        files = [f for _, f in series]
        times = [t for t, _ in series]
    raw = reader.TimestepValues
    steps = list(raw) if hasattr(raw, "__len__") else [raw]
    check(f"{name} ({kind}): ParaView sees the {len(times)} frames at their times",
          len(steps) == len(times) and np.allclose(steps, times, rtol=1e-9, atol=0),
          f"{len(steps)} against {len(times)}")
    # Frames come on Run/Output interval: the last within one interval of
    # the run's end.
    interval = steps[-1] - steps[-2] if len(steps) > 1 else 0
    check(f"{name}: the last frame within one output interval of the end (t = "
          f"{s['simulated_time_s']:.4g} s)",
          steps[-1] <= s["simulated_time_s"] * (1 + 1e-9)
          and steps[-1] >= s["simulated_time_s"] - interval * (1 + 1e-9),
          f"last frame at {steps[-1]:.4g} s")
    data = fetch(reader, steps[-1])
    check(f"{name}: {s['n_particles']} points", data.GetNumberOfPoints() == s["n_particles"],
          str(data.GetNumberOfPoints()))
    got = arrays_of(data)
    want = dict(PARTICLE_ARRAYS)
    if plane_strain and not hdf5:
        want["stress_zz_Pa"] = 1
    missing = [k for k, c in want.items()
               if k not in got or (got[k].shape[1] if got[k].ndim > 1 else 1) != c]
    check(f"{name}: the particle arrays doc/ lists, with their components",
          not missing, f"missing or other shape: {missing}; has {sorted(got)}")
    # The values: ParaView's reading against the bytes decoded without it.
    points = vtk_to_numpy(data.GetPoints().GetData())
    if hdf5:
        import h5py
        with h5py.File(os.path.join(run, files[-1]), "r") as h:
            ref_points = np.array(h["coordinates_m"])
            ref = {k: np.array(h[k]) for k in h.keys()}
    else:
        ref_points, ref = read_vtu(files[-1])
    same = np.array_equal(points, ref_points)
    differ = []
    for k, v in got.items():
        r = ref.get(k)
        if r is None or not np.array_equal(v.reshape(r.shape) if v.size == r.size else v, r):
            differ.append(k)
    check(f"{name}: positions and every array as ParaView reads them equal the "
          "file's bytes", same and not differ, f"positions {same}, arrays {differ}")
    ipvd = os.path.join(run, "impactor.pvd")
    if os.path.exists(ipvd):
        imp = PVDReader(FileName=ipvd)
        iseries = read_pvd(ipvd)
        raw = imp.TimestepValues
        isteps = list(raw) if hasattr(raw, "__len__") else [raw]
        check(f"{name}: the impactor's {len(iseries)} frames",
              len(isteps) == len(iseries))
        idata = fetch(imp, isteps[-1])
        igot = arrays_of(idata)
        imissing = [k for k, c in IMPACTOR_ARRAYS.items()
                    if k not in igot or (igot[k].shape[1] if igot[k].ndim > 1 else 1) != c]
        check(f"{name}: the impactor's arrays ({idata.GetNumberOfPoints()} points, "
              f"{idata.GetNumberOfCells()} cells)",
              not imissing and idata.GetNumberOfCells() > 0, f"missing {imissing}")

    check_height_maps(run, name)


def check_height_maps(run, name):
    """A stream's heightmaps.xdmf: ParaView sees every map, each a surface
    of the map's cells, and the last one's heights are heightmap_K.csv's."""
    hx = os.path.join(run, "heightmaps.xdmf")
    if not os.path.exists(hx):
        return
    text = open(hx).read()
    files = re.findall(r"(heightmap_\d+)\.h5:/points_m", text)
    reader = XDMFReader(FileNames=[hx])
    raw = reader.TimestepValues
    steps = list(raw) if hasattr(raw, "__len__") else [raw]
    check(f"{name}: ParaView sees the {len(files)} height map(s)",
          len(steps) == len(files), f"{len(steps)} time steps")
    data = fetch(reader, steps[-1])
    z = vtk_to_numpy(data.GetPointData().GetArray("height_m")).ravel()
    xyz = vtk_to_numpy(data.GetPoints().GetData())
    import csv
    with open(os.path.join(run, files[-1] + ".csv")) as f:
        rows = list(csv.DictReader(f))
    ref = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["z_m"])] for r in rows])
    kept = ~np.isnan(z)
    # A profile (plane strain) has its height as y, a surface as z.
    profile = np.all(ref[:, 1] == 0) and np.allclose(xyz[kept, 1], z[kept])
    y = ref[:, 1] if profile else xyz[kept, 1]
    same = ref.shape[0] == kept.sum() and np.allclose(
        np.column_stack([xyz[kept, 0], y, z[kept]]), ref, rtol=1e-9, atol=1e-15) \
        and (profile or np.allclose(xyz[kept, 2], z[kept]))
    check(f"{name}: the last height map's {data.GetNumberOfPoints()} points "
          f"({data.GetNumberOfCells()} cells) as ParaView reads them equal "
          f"{files[-1]}.csv", same and data.GetNumberOfCells() > 0,
          f"{kept.sum()} heights against {ref.shape[0]} rows")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        check_run(run)
    print(f"paraview-check: {failures} failure(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
