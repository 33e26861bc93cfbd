#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Reads a demcal XDMF sidecar with ParaView's own XDMF reader and checks it against the HDF5.

Usage: pvbatch scripts/check_xdmf.py run.xdmf [picture.png]   (or pvpython)
(or /usr/bin/python3 with Debian's python3-paraview and python3-h5py)

For every grid of the file (particles, bonds, breaks and, with --snapshots, each state of the two
temporal collections) it checks the reader's point and cell counts and the array names and sizes
against the datasets of run.h5, read with h5py. With a second argument it renders the final state
(particles coloured by broken-bond count, broken bonds as red lines) off screen into that PNG.
Exit 0 when everything matches, 1 with the mismatches listed.
"""
import os
import sys

import h5py
from paraview import servermanager
from paraview import simple as pv

xdmf = os.path.abspath(sys.argv[1])  # Xdmf3 readers resolve the HDF5 name against the full path
picture = sys.argv[2] if len(sys.argv) > 2 else None
h5 = h5py.File(os.path.splitext(xdmf)[0] + ".h5", "r")
problems = []


def expect(what, got, want):
    if got != want:
        problems.append(f"{what}: reader {got}, HDF5 {want}")


def blocks(mb, path=""):
    """(name, dataset) of every leaf block of a multiblock dataset."""
    out = []
    for i in range(mb.GetNumberOfBlocks()):
        b = mb.GetBlock(i)
        name = mb.GetMetaData(i).Get(mb.NAME()) if mb.HasMetaData(i) else str(i)
        if b is None:
            continue
        if b.IsA("vtkMultiBlockDataSet"):
            out += blocks(b, path + name + "/")
        else:
            out.append((path + name, b))
    return out


def check_particles(ds, group, label):
    n = h5[group + "/position_m"].shape[0]
    expect(label + " points", ds.GetNumberOfPoints(), n)
    expect(label + " cells (one vertex per particle)", ds.GetNumberOfCells(), n)
    pd = ds.GetPointData()
    for name, width in (("radius_m", 1), ("velocity_mps", 3), ("displacement_m", 3), ("broken_bonds", 1)):
        a = pd.GetArray(name)
        if a is None:
            problems.append(f"{label}: no point array {name}")
            continue
        expect(f"{label} {name} components", a.GetNumberOfComponents(), width)
        expect(f"{label} {name} tuples", a.GetNumberOfTuples(), n)
    bb = pd.GetArray("broken_bonds")
    if bb is not None:
        expect(label + " sum of broken_bonds", int(sum(bb.GetValue(i) for i in range(n))),
               int(h5[group + "/broken_bonds"][()].sum()))


def check_bonds(ds, status_path, label):
    nb = h5["/bonds/ends"].shape[0]
    expect(label + " shape of /bonds/ends", h5["/bonds/ends"].shape, (nb, 2))
    expect(label + " lines", ds.GetNumberOfCells(), nb)
    st = ds.GetCellData().GetArray("status")
    if st is None:
        problems.append(label + ": no cell array status")
        return
    expect(label + " status tuples", st.GetNumberOfTuples(), nb)
    broken = sum(1 for i in range(nb) if st.GetValue(i) != 0)
    expect(label + " broken bonds", broken, int((h5[status_path][()] != 0).sum()))


reader = pv.XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if reader.TimestepValues else []
snapshots = sorted(h5["/snapshots"].keys()) if "snapshots" in h5 else []
expect("time steps", len(times), len(snapshots))
for k, t in enumerate(times):
    expect(f"time of state {k}", t, float(h5[f"/snapshots/{snapshots[k]}"].attrs["time_s"]))

steps = list(enumerate(times)) if times else [(None, None)]
for k, t in steps:
    reader.UpdatePipeline(t) if t is not None else reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    found = dict(blocks(data))
    if k in (None, 0):
        print("blocks:", ", ".join(f"{n} ({d.GetNumberOfPoints()} points, {d.GetNumberOfCells()} cells)"
                                   for n, d in found.items()))
    for name, ds in found.items():
        leaf = name.split("/")[-1]
        if leaf == "particles":
            check_particles(ds, "/particles", "particles")
        elif leaf == "bonds":
            check_bonds(ds, "/bonds/status", "bonds")
        elif leaf == "breaks":
            expect("breaks points", ds.GetNumberOfPoints(), h5["/breaks/position_m"].shape[0])
            for a in ("mode", "time_s"):
                if ds.GetPointData().GetArray(a) is None:
                    problems.append(f"breaks: no point array {a}")
        elif leaf.startswith("particles "):
            check_particles(ds, "/snapshots/" + leaf.split()[-1], leaf)
        elif leaf.startswith("bonds "):
            check_bonds(ds, "/snapshots/" + leaf.split()[-1] + "/status", leaf)
        else:
            problems.append(f"unexpected block {name}")
    if k is not None:
        want = {"particles", "bonds", "particles " + snapshots[k], "bonds " + snapshots[k]}
        if "breaks" in h5 and h5["/breaks/position_m"].shape[0] > 0:
            want.add("breaks")
        expect(f"blocks at state {k}", sorted(n.split("/")[-1] for n in found), sorted(want))

if picture:
    # The final state: particles as spheres-ish points coloured by broken bonds, broken bonds red.
    view = pv.CreateView("RenderView")
    view.ViewSize = [1000, 800]
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    last = times[-1] if times else None
    parts = pv.ExtractBlock(Input=reader)
    parts.Selectors = ["/Root/particles"]
    bonds = pv.ExtractBlock(Input=reader)
    bonds.Selectors = ["/Root/bonds"]
    broken = pv.Threshold(Input=bonds, Scalars=["CELLS", "status"])
    try:
        broken.LowerThreshold, broken.UpperThreshold = 0.5, 2.5
    except AttributeError:
        broken.ThresholdRange = [0.5, 2.5]
    glyph = pv.Glyph(Input=parts, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius_m"]
    glyph.ScaleFactor = 2.0
    glyph.GlyphMode = "All Points"
    gd = pv.Show(glyph, view)
    pv.ColorBy(gd, ("POINTS", "broken_bonds"))
    lut = pv.GetColorTransferFunction("broken_bonds")
    lut.ApplyPreset("Blues", True)
    lut.RescaleTransferFunction(0.0, 4.0)
    gd.Opacity = 0.35
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "broken bonds of the particle"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    gd.SetScalarBarVisibility(view, True)
    bd = pv.Show(broken, view)
    pv.ColorBy(bd, None)
    bd.AmbientColor = bd.DiffuseColor = [0.84, 0.37, 0.0]
    bd.LineWidth = 3.0
    view.CameraPosition = [0.12, -0.2, 0.1]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0, 0, 1]
    pv.ResetCamera(view)
    pv.SaveScreenshot(picture, view, ImageResolution=[1000, 800])
    print("picture:", picture)

if problems:
    print("MISMATCH:\n  " + "\n  ".join(problems))
    sys.exit(1)
print(f"ok: {xdmf} matches its HDF5 ({len(times)} time steps)")
