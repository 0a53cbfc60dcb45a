# pvbatch (and the GUI's Python): the plugin loads and its Enzo-like source generates a mesh.
# Usage: pvbatch TestPluginLoad.py PATH/TO/HybridVolume.so
import sys

from paraview.simple import *

plugin = sys.argv[1] if len(sys.argv) > 1 else None
if plugin:
    LoadPlugin(plugin, ns=globals())
assert "EnzolikeMesh" in globals(), "the plugin's source is not available"
src = EnzolikeMesh(NumberOfCells=6000)
src.UpdatePipeline()
info = src.GetDataInformation()
cells = info.GetNumberOfCells()
print("EnzolikeMesh cells:", cells)
assert cells == 6000, cells  # 10^3 hexahedra x 6 tetrahedra
arrays = [src.PointData[i].Name for i in range(len(src.PointData))]
assert "density" in arrays, arrays
print("TestPluginLoad: ok")
