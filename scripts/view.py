"""The run's last frame in ParaView, saved as pictures (pvpython).

    scripts/view DIR [--out OUT] [--time T]

Opens DIR/particles.pvd (VTU frames) or DIR/particles.xdmf (HDF5 frames)
and DIR/impactor.pvd with ParaView's own readers, keeps the particle layer
at the symmetry plane y = 0 in 3D (the section through the impact point;
2D runs are their own section), and saves into OUT (default DIR/view):
  view_damage.png      glass coloured by compressive damage D, the
                       impactor by its von Mises stress
  view_von_mises.png   glass and impactor coloured by von Mises stress
Runs offscreen through pvbatch, or under xvfb-run (scripts/view does that).
"""
import argparse
import json
import os
import sys

from paraview.simple import (Clip, ColorBy, GetActiveViewOrCreate,  # noqa: E402
                             GetColorTransferFunction, PVDReader, Render,
                             ResetCamera, SaveScreenshot, Show, XDMFReader)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out")
    ap.add_argument("--time", type=float, help="the frame nearest this time (s); "
                    "default the last")
    args = ap.parse_args()
    run = args.run
    out = args.out or os.path.join(run, "view")
    os.makedirs(out, exist_ok=True)
    s = json.load(open(os.path.join(run, "summary.json")))
    dx = s["particle_spacing_m"]
    two_d = s["dimension"] == 2
    if os.path.exists(os.path.join(run, "particles.pvd")):
        glass = PVDReader(FileName=os.path.join(run, "particles.pvd"))
    elif os.path.exists(os.path.join(run, "particles.xdmf")):
        glass = XDMFReader(FileNames=[os.path.join(run, "particles.xdmf")])
    else:
        sys.exit(f"view: no particles.pvd or particles.xdmf in {run}")
    steps = glass.TimestepValues
    times = (list(steps) if hasattr(steps, "__len__") else [steps]) or [0.0]
    t = times[-1] if args.time is None else min(times, key=lambda x: abs(x - args.time))
    sources = [glass]
    impactor = None
    if os.path.exists(os.path.join(run, "impactor.pvd")):
        impactor = PVDReader(FileName=os.path.join(run, "impactor.pvd"))
        sources.append(impactor)
    if not two_d:
        # The slab |y| < dx through the impact point: the particle layers
        # at the plane y = 0 (one in the symmetric models, two in a full
        # one; whole vertex cells: crinkle), and the impactor cut there.
        slabs = []
        for src in sources:
            below = Clip(Input=src, ClipType="Plane", Crinkleclip=int(src is glass))
            below.ClipType.Origin = [0, dx, 0]
            below.ClipType.Normal = [0, 1, 0]
            below.Invert = 1
            above = Clip(Input=below, ClipType="Plane", Crinkleclip=int(src is glass))
            above.ClipType.Origin = [0, -dx, 0]
            above.ClipType.Normal = [0, 1, 0]
            above.Invert = 0
            slabs.append(above)
        sources = slabs

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 800]
    view.ViewTime = t
    view.OrientationAxesVisibility = 1
    shown = []
    for src in sources:
        src.UpdatePipeline(t)
        d = Show(src, view)
        if src is sources[0]:  # the glass
            d.SetRepresentationType("Points")
            d.PointSize = 6
            d.RenderPointsAsSpheres = 1
        shown.append(d)
    up = [0, 1, 0] if two_d else [0, 0, 1]
    view.CameraPosition = [0, 0, 1] if two_d else [0, -1, 0]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = up
    ResetCamera(view)
    # The crater region, not the whole block: zoom in on the impact point.
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 1.5 * max(s.get("crater_width_m") or 0,
                                         s.get("impactor_diameter_m", 0) / 2, 10 * dx)
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraPosition = [0, 0, 1] if two_d else [0, -1, 0]
    for field, name in (("damage", "view_damage.png"),
                        ("von_mises_stress_Pa", "view_von_mises.png")):
        shown[0].SetScalarBarVisibility(view, False)  # the last picture's
        ColorBy(shown[0], ("POINTS", field))
        lut = GetColorTransferFunction(field)
        if field == "damage":
            lut.RescaleTransferFunction(0.0, 1.0)
        else:
            shown[0].RescaleTransferFunctionToDataRange(False, True)
        shown[0].SetScalarBarVisibility(view, True)
        if impactor is not None:
            ColorBy(shown[1], ("POINTS", "von_mises_stress_Pa"))
        Render(view)
        SaveScreenshot(os.path.join(out, name), view, ImageResolution=[1200, 800])
    print(f"view: t = {t:.4g} s; view_damage.png and view_von_mises.png in {out}")


if __name__ == "__main__":
    main()
