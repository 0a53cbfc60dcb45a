# Run inside the ParaView desktop application (paraview --plugins=HybridVolume --script=...):
# the plugin loaded at start-up must have added its source, which must generate a mesh and
# show in the view. ParaView's exit code does not reflect the script, so success is reported
# by writing the marker file $HYBRID_VOLUME_MARKER; the script then ends the application.
import os
import traceback

marker = os.environ["HYBRID_VOLUME_MARKER"]
try:
    import paraview.simple as ps

    # Plugins loaded before Python started are not yet in paraview.simple's namespace.
    ps._add_functions(globals())
    src = EnzolikeMesh(NumberOfCells=6000)
    src.UpdatePipeline()
    cells = src.GetDataInformation().GetNumberOfCells()
    ps.Show(src)
    ps.Render()
    if cells == 6000:
        with open(marker, "w") as f:
            f.write("cells %d\n" % cells)
except Exception:
    with open(marker + ".error", "w") as f:
        f.write(traceback.format_exc())
os._exit(0)
