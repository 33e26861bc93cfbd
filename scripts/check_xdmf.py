#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Reads a demcal XDMF sidecar with ParaView's own XDMF reader and checks it against the HDF5.

Usage: pvbatch scripts/check_xdmf.py run.xdmf [picture.png]   (or pvpython)
(or /usr/bin/python3 with Debian's python3-paraview and python3-h5py)

For every grid of the file (particles, bonds, breaks and, with --snapshots, each state of the two
temporal collections) it checks the reader's point and cell counts and the array names and sizes
against the datasets of run.h5, read with h5py. With a second argument it renders the final state
(particles shaded by broken-bond count, broken bonds as dark blue lines) off screen into that PNG.
Exit 0 when everything matches, 1 with the mismatches listed.
"""
import json
import os
import shutil
import subprocess
import sys

# h5py and ParaView link different HDF5 builds (serial, openmpi): one process cannot load both, so
# the HDF5 side is read by a child process (this script with --facts) and handed over as JSON.
FACTS = r"""
import json, sys, h5py
f = h5py.File(sys.argv[1], "r")
out = {}
def visit(name, obj):
    if isinstance(obj, h5py.Dataset):
        v = obj[()]
        entry = {"shape": list(obj.shape)}
        if obj.dtype.kind in "iu":
            entry["sum"] = int(v.sum()) if v.size else 0
            entry["nonzero"] = int((v != 0).sum()) if v.size else 0
        out["/" + name] = entry
    elif "time_s" in obj.attrs:
        out["/" + name + "@time_s"] = float(obj.attrs["time_s"])
f.visititems(visit)
print(json.dumps(out))
"""


class H5Facts:
    def __init__(self, path):
        py = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else shutil.which("python3")  # Debian python3-h5py
        self.d = json.loads(subprocess.run([py, "-c", FACTS, path], check=True, capture_output=True,
                                           text=True).stdout)

    def __contains__(self, name):
        return any(k == name or k.startswith(name + "/") for k in self.d)

    def shape(self, path):
        return tuple(self.d[path]["shape"])

    def sum(self, path):
        return self.d[path]["sum"]

    def nonzero(self, path):
        return self.d[path]["nonzero"]

    def snapshots(self):
        return sorted({k.split("/")[2] for k in self.d if k.startswith("/snapshots/") and "@" not in k})

    def time(self, group):
        return self.d[group + "@time_s"]


from paraview import servermanager  # noqa: E402
from paraview import simple as pv  # noqa: E402

xdmf = os.path.abspath(sys.argv[1])  # Xdmf3 readers resolve the HDF5 name against the full path
picture = sys.argv[2] if len(sys.argv) > 2 else None
h5 = H5Facts(os.path.splitext(xdmf)[0] + ".h5")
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
    n = h5.shape(group + "/position_m")[0]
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
               h5.sum(group + "/broken_bonds"))


def check_bonds(ds, status_path, label):
    nb = h5.shape("/bonds/ends")[0]
    expect(label + " shape of /bonds/ends", h5.shape("/bonds/ends"), (nb, 2))
    expect(label + " lines", ds.GetNumberOfCells(), nb)
    st = ds.GetCellData().GetArray("status")
    if st is None:
        problems.append(label + ": no cell array status")
        return
    expect(label + " status tuples", st.GetNumberOfTuples(), nb)
    broken = sum(1 for i in range(nb) if st.GetValue(i) != 0)
    expect(label + " broken bonds", broken, h5.nonzero(status_path))


reader = pv.XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if reader.TimestepValues else []
snapshots = h5.snapshots()
expect("time steps", len(times), len(snapshots))
for k, t in enumerate(times):
    expect(f"time of state {k}", t, h5.time(f"/snapshots/{snapshots[k]}"))

steps = list(enumerate(times)) if times else [(None, None)]
for k, t in steps:
    # Always at a stored time: ParaView 5.11's XDMF reader crashes when asked for a time before the
    # first state of a temporal collection (t = 0 for UpdatePipeline()).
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
            expect("breaks points", ds.GetNumberOfPoints(), h5.shape("/breaks/position_m")[0])
            for a in ("mode", "time_s"):
                if ds.GetPointData().GetArray(a) is None:
                    problems.append(f"breaks: no point array {a}")
        elif leaf == "particles over time" and k is not None:  # the reader names the collection
            check_particles(ds, "/snapshots/" + snapshots[k], f"particles at state {k}")
        elif leaf == "bonds over time" and k is not None:
            check_bonds(ds, "/snapshots/" + snapshots[k] + "/status", f"bonds at state {k}")
        else:
            problems.append(f"unexpected block {name}")
    if k is not None:
        want = {"particles", "bonds", "particles over time", "bonds over time"}
        if h5.shape("/breaks/position_m")[0] > 0:
            want.add("breaks")
        expect(f"blocks at state {k}", sorted(n.split("/")[-1] for n in found), sorted(want))

if picture:
    # The final state: particles as translucent spheres shaded by broken-bond count, broken bonds as dark blue lines.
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
    lut.ApplyPreset("Reds", True)
    lut.InvertTransferFunction()  # the preset runs dark to light: intact particles pale, broken ones red
    lut.RescaleTransferFunction(0.0, 4.0)
    gd.Opacity = 0.3
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "broken bonds of the particle"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    gd.SetScalarBarVisibility(view, True)
    bd = pv.Show(broken, view)
    pv.ColorBy(bd, None)
    bd.AmbientColor = bd.DiffuseColor = [0.0, 0.2, 0.55]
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
