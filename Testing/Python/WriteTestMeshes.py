# Writes small test meshes for the hybrid-render tests: a tetrahedral grid with a point array
# "temperature" and a cell array "pressure" as .vtu (inline binary; appended data reads
# fine too, see WriteCLIInputs.py), as a 2-piece .pvtu and as a legacy .vtk, plus a
# colour-map preset.
# Usage: pvpython WriteTestMeshes.py OUTDIR
import json
import math
import os
import sys

from vtkmodules.vtkCommonCore import vtkFloatArray
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersParallel import vtkExtractUnstructuredGridPiece
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridWriter
from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
img = vtkImageData()
img.SetDimensions(9, 9, 9)
img.SetSpacing(0.125, 0.125, 0.125)
t = vtkFloatArray()
t.SetName("temperature")
for k in range(9):
    for j in range(9):
        for i in range(9):
            x, y, z = i / 8.0, j / 8.0, k / 8.0
            t.InsertNextValue(math.exp(-8 * ((x - 0.5) ** 2 + (y - 0.4) ** 2 + (z - 0.6) ** 2)))
img.GetPointData().AddArray(t)
tri = vtkDataSetTriangleFilter()
tri.SetInputData(img)
tri.Update()
ug = tri.GetOutput()
p = vtkFloatArray()
p.SetName("pressure")
for c in range(ug.GetNumberOfCells()):
    p.InsertNextValue(float(c % 7))
ug.GetCellData().AddArray(p)

w = vtkXMLUnstructuredGridWriter()
w.SetFileName(os.path.join(out, "mesh.vtu"))
w.SetInputData(ug)
w.SetDataModeToBinary()
assert w.Write() == 1
# Two disjoint pieces (the writer asks its input for piece 0 and 1; a grid given directly
# would be written whole into both, every cell twice).
pieces = vtkExtractUnstructuredGridPiece()
pieces.SetInputData(ug)
pw = vtkXMLPUnstructuredGridWriter()
pw.SetFileName(os.path.join(out, "mesh.pvtu"))
pw.SetInputConnection(pieces.GetOutputPort())
pw.SetNumberOfPieces(2)
pw.SetStartPiece(0)
pw.SetEndPiece(1)
pw.SetDataModeToBinary()
assert pw.Write() == 1
lw = vtkUnstructuredGridWriter()
lw.SetFileName(os.path.join(out, "mesh.vtk"))
lw.SetInputData(ug)
lw.SetFileTypeToBinary()
assert lw.Write() == 1
with open(os.path.join(out, "preset.json"), "w") as f:
    json.dump([{"Name": "test", "ColorSpace": "RGB",
                "RGBPoints": [0, 0, 0, 1, 0.5, 0, 1, 0, 1, 1, 0, 0],
                "Points": [0, 0, 0.5, 0, 1, 0.8, 0.5, 0]}], f)
with open(os.path.join(out, "broken.json"), "w") as f:
    f.write("[{ not json")
print("WriteTestMeshes: cells", ug.GetNumberOfCells())
