#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Renders where the bonds of a lab test broke: a front view (along y, x across, z up, parallel
projection) of the `breaks` block of a demcal XDMF sidecar in a slab through the middle of the
specimen (SLAB_MM thick, default 30), each break a small sphere coloured by when it broke (`time`,
default: pale early, dark late) or by its mode (`mode`: tension red, shear blue), over the slab's
particles as faint grey spheres. Shear bands show as inclined bands of late breaks, axial splitting
as vertical ones.

Environment: SLAB_MM (slab thickness; 0 = the whole specimen), AFTER_S (only the breaks after this
time, e.g. after the peak: where the damage localises), VIEW=z (look along the z axis: a Brazilian
disc's face; default y).

Usage: pvbatch scripts/render_cracks.py run.xdmf picture.png ["title"] [time|mode]
(needs an X display for pvbatch, e.g. `Xvfb :57 & DISPLAY=:57`; docs/visualisation.md)
"""
import os
import sys

import paraview.simple as pv

xdmf, picture = sys.argv[1], sys.argv[2]
title = sys.argv[3] if len(sys.argv) > 3 else ""
colour = sys.argv[4] if len(sys.argv) > 4 else "time"
slab = float(os.environ.get("SLAB_MM", "30")) * 1e-3
after = os.environ.get("AFTER_S")
axis = 2 if os.environ.get("VIEW", "y") == "z" else 1
reader = pv.XDMFReader(FileNames=[xdmf])
reader.UpdatePipeline()
bounds = reader.GetDataInformation().GetBounds()
lo, hi = bounds[2 * axis], bounds[2 * axis + 1]
mid = 0.5 * (lo + hi)
centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])]


def in_slab(source):
    """The part of `source` within slab / 2 of the middle along the view axis (two plane clips)."""
    if slab <= 0.0:
        return source
    normal = [0.0, 0.0, 0.0]
    normal[axis] = 1.0
    a = pv.Clip(Input=source, ClipType="Plane")
    a.ClipType.Origin = [mid - 0.5 * slab if k == axis else 0.0 for k in range(3)]
    a.ClipType.Normal = normal
    a.Invert = 0
    b = pv.Clip(Input=a, ClipType="Plane")
    b.ClipType.Origin = [mid + 0.5 * slab if k == axis else 0.0 for k in range(3)]
    b.ClipType.Normal = normal
    b.Invert = 1
    return b


view = pv.CreateView("RenderView")
view.ViewSize = [900, 900]
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

parts = pv.ExtractBlock(Input=reader)
parts.Selectors = ["/Root/particles"]
pg = pv.Glyph(Input=in_slab(parts), GlyphType="Sphere")
pg.ScaleArray = ["POINTS", "radius_m"]
pg.ScaleFactor = 2.0
pg.GlyphMode = "All Points"
pd = pv.Show(pg, view)
pv.ColorBy(pd, None)
pd.AmbientColor = pd.DiffuseColor = [0.75, 0.75, 0.75]
pd.Opacity = 0.15

breaks = pv.ExtractBlock(Input=reader)
breaks.Selectors = ["/Root/breaks"]
shown = breaks
if after:
    shown = pv.Threshold(Input=breaks, Scalars=["POINTS", "time_s"])
    try:
        shown.LowerThreshold, shown.UpperThreshold = float(after), 1e30
    except AttributeError:
        shown.ThresholdRange = [float(after), 1e30]
bg = pv.Glyph(Input=in_slab(shown), GlyphType="Sphere")
bg.ScaleArray = ["POINTS", "No scale array"]
bg.ScaleFactor = 0.003  # 3 mm spheres
bg.GlyphMode = "All Points"
bd = pv.Show(bg, view)
if colour == "mode":
    pv.ColorBy(bd, ("POINTS", "mode"))
    lut = pv.GetColorTransferFunction("mode")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["1", "tension", "2", "shear"]
    lut.IndexedColors = [0.8, 0.1, 0.1, 0.1, 0.25, 0.8]
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "break mode"
else:
    pv.ColorBy(bd, ("POINTS", "time_s"))
    lut = pv.GetColorTransferFunction("time_s")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.InvertTransferFunction()  # pale early, dark late
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "time of the break [s]"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]
bd.SetScalarBarVisibility(view, True)
bd.Opacity = 0.9

if title:
    t = pv.Text(Text=title)
    td = pv.Show(t, view)
    td.Color = [0, 0, 0]
    td.FontSize = 14
    td.WindowLocation = "Upper Center"

view.CameraFocalPoint = centre
if axis == 2:
    view.CameraPosition = [centre[0], centre[1], centre[2] + 1.0]
    view.CameraViewUp = [0, 1, 0]
else:
    view.CameraPosition = [centre[0], centre[1] - 1.0, centre[2]]
    view.CameraViewUp = [0, 0, 1]
view.CameraParallelProjection = 1
pv.ResetCamera(view)
pv.SaveScreenshot(picture, view, ImageResolution=[900, 900])
print("picture:", picture)
