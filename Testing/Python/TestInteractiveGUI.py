# Run inside the ParaView desktop application (paraview --plugins=HybridVolume --script=...):
# a mouse drag in the render view (button press, moves, release, sent to the view's
# interactor as the Qt widget sends them) renders interactive Hybrid Volume frames, here on
# 20000 cells, far below the LOD threshold: each at a reduced resolution and samples per ray; the release gives a still frame at full resolution and samples. Success
# is reported by writing the marker file $HYBRID_VOLUME_MARKER (ParaView's exit code does
# not reflect the script); the script then ends the application.
import os
import traceback

marker = os.environ["HYBRID_VOLUME_MARKER"]
try:
    import json
    import paraview.simple as ps
    from paraview import servermanager

    ps._add_functions(globals())
    src = EnzolikeMesh(NumberOfCells=20000)
    view = ps.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [320, 240]
    display = ps.Show(src, view)
    display.SetRepresentationType("Hybrid Volume")
    ps.ColorBy(display, ("POINTS", "density"))
    display.HybridSamplesPerRay = 256
    display.HybridInteractiveSamplesPerRay = 64
    display.HybridInteractiveFrameTime = 1e-6  # no frame reaches it: the coarsest, 8
    ps.Render(view)

    stats = servermanager.misc.HybridVolumeStatistics()
    frames = []
    # The frames as they are rendered, from inside the drag: when the representation's
    # progress (the mapper's, forwarded) reaches 1, the frame's statistics are final.
    rep = display.GetClientSideObject().GetActiveRepresentation()

    def record(obj, event):
        if obj.GetProgress() == 1.0:
            stats.UpdatePropertyInformation()
            st = json.loads(stats.GetPropertyValue("LastFrameStatistics") or "null")
            if st:
                frames.append((st["interactive"], st["image"], st["samples_per_ray"]))

    rep.AddObserver("ProgressEvent", record)
    iren = view.GetInteractor()
    x, y = 160, 120
    iren.SetEventInformation(x, y, 0, 0, "\0", 0)
    iren.InvokeEvent("LeftButtonPressEvent")
    for step in range(1, 6):
        iren.SetEventInformation(x + 10 * step, y, 0, 0, "\0", 0)
        iren.InvokeEvent("MouseMoveEvent")
    iren.InvokeEvent("LeftButtonReleaseEvent")
    ps.Render(view)  # the GUI's still render on release may be deferred to the event loop
    drag = [f for f in frames if f[0]]
    last = frames[-1] if frames else None
    report = "frames during and after the drag (interactive, image, samples): %s" % frames
    # At the coarsest distance, 8, the samples follow it: 256 / 8 = 32 (at most 64).
    ok = (len(drag) >= 3 and all(f[1] == [40, 30] and f[2] == 32 for f in drag)
          and last == (False, [320, 240], 256))
    with open(marker if ok else marker + ".error", "w") as f:
        f.write(("" if ok else "expected >= 3 interactive frames of 40 x 30 at 32 samples, "
                 "then a still one of 320 x 240 at 256: ") + report + "\n")
except Exception:
    with open(marker + ".error", "w") as f:
        f.write(traceback.format_exc())
os._exit(0)
