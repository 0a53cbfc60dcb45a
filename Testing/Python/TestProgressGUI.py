# Run inside the ParaView desktop application (paraview --plugins=HybridVolume --script=...):
# a long Hybrid Volume render reports its progress to the session's vtkPVProgressHandler,
# whose ProgressEvent is what drives the GUI's progress bar (pqProgressManager::onProgress ->
# pqProgressWidget), with the text "Hybrid Volume render" and percentages in between, in
# order; and the GUI's view window has no AbortCheckEvent observer (ParaView never asks a
# render to abort). ParaView's exit code does not reflect the script, so success is reported
# by writing the marker file $HYBRID_VOLUME_MARKER; the script then ends the application.
import os
import traceback

marker = os.environ["HYBRID_VOLUME_MARKER"]
try:
    import paraview.simple as ps
    from paraview import servermanager

    # Plugins loaded before Python started are not yet in paraview.simple's namespace.
    ps._add_functions(globals())
    src = EnzolikeMesh(NumberOfCells=20000)
    view = ps.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [320, 240]
    display = ps.Show(src, view)
    display.SetRepresentationType("Hybrid Volume")
    ps.ColorBy(display, ("POINTS", "density"))
    display.HybridNumberOfThreads = 1
    display.HybridSamplesPerRay = 30000
    ps.Render(view)  # the new settings re-execute the representation first

    handler = servermanager.ActiveConnection.Session.GetProgressHandler()
    events = []
    handler.AddObserver("ProgressEvent",
                        lambda h, e: events.append((h.GetLastProgressText() or "", h.GetLastProgress())))
    ps.Render(view)
    ours = [p for t, p in events if t == "Hybrid Volume render"]
    inside = [p for p in ours if 0 < p < 100]
    observed = view.GetRenderWindow().HasObserver("AbortCheckEvent")
    report = "progress handler: %s (interval %.2f s); AbortCheckEvent observers on the view window: %s" % (
        events, handler.GetProgressInterval(), "yes" if observed else "none")
    if len(inside) >= 3 and ours == sorted(ours) and not observed:
        with open(marker, "w") as f:
            f.write(report + "\n")
    else:
        with open(marker + ".error", "w") as f:
            f.write("expected >= 3 'Hybrid Volume render' percentages in order and no observer: " + report + "\n")
except Exception:
    with open(marker + ".error", "w") as f:
        f.write(traceback.format_exc())
os._exit(0)
