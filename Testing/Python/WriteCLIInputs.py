# Writes the input files of the hybrid-render input tests (Testing/CMakeLists.txt): .vtu and
# .pvtu files with appended data (raw, base64, compressed), which this VTK reads, and files
# that hybrid-render must refuse with the reason: not XML, empty, XML of other dataset
# types, truncated or corrupt data, a grid without cells, a .pvtu missing a piece, legacy
# files that are not unstructured grids. Also the other formats it reads (Exodus II, .vtm
# and .vtpd collections, whose blocks it merges) and grids whose arrays it must choose from
# (no active scalars, id arrays first).
# Usage: pvpython WriteCLIInputs.py OUTDIR
import math
import os
import sys

from vtkmodules.vtkCommonCore import vtkFloatArray, vtkIdTypeArray, vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (vtkImageData, vtkMultiBlockDataSet,
                                           vtkPartitionedDataSet, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersParallel import vtkExtractUnstructuredGridPiece
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOParallelXML import (vtkXMLPartitionedDataSetWriter,
                                         vtkXMLPUnstructuredGridWriter)
from vtkmodules.vtkIOExodus import vtkExodusIIWriter
from vtkmodules.vtkIOXML import (vtkXMLImageDataWriter, vtkXMLMultiBlockDataWriter,
                                 vtkXMLPolyDataWriter, vtkXMLUnstructuredGridReader,
                                 vtkXMLUnstructuredGridWriter)

out = sys.argv[1]
os.makedirs(out, exist_ok=True)


def path(name):
    return os.path.join(out, name)


def blob_image(n):
    """n^3 points on [0, 1]^3 with a point array 'temperature' (active scalars)."""
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1))
    t = vtkFloatArray()
    t.SetName("temperature")
    for k in range(n):
        for j in range(n):
            for i in range(n):
                x, y, z = i / (n - 1), j / (n - 1), k / (n - 1)
                t.InsertNextValue(math.exp(-8 * ((x - 0.5) ** 2 + (y - 0.4) ** 2 + (z - 0.6) ** 2)))
    img.GetPointData().SetScalars(t)
    return img


def tets(img):
    tri = vtkDataSetTriangleFilter()
    tri.SetInputData(img)
    tri.Update()
    return tri.GetOutput()


def write_vtu(grid, name, mode="binary", encode=True, compressor=None):
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path(name))
    w.SetInputData(grid)
    {"binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended,
     "ascii": w.SetDataModeToAscii}[mode]()
    w.SetEncodeAppendedData(1 if encode else 0)
    {None: w.SetCompressorTypeToNone, "zlib": w.SetCompressorTypeToZLib,
     "lz4": w.SetCompressorTypeToLZ4, "lzma": w.SetCompressorTypeToLZMA}[compressor]()
    assert w.Write() == 1, name


small = tets(blob_image(9))  # 2560 tetrahedra

# ---- Appended data, as ParaView's writer saves it by default: all read fine here.
write_vtu(small, "appended-raw.vtu", "appended", encode=False)
write_vtu(small, "appended-base64.vtu", "appended", encode=True)
write_vtu(small, "appended-zlib.vtu", "appended", encode=False, compressor="zlib")
write_vtu(small, "appended-lz4.vtu", "appended", encode=False, compressor="lz4")
write_vtu(tets(blob_image(28)), "appended-raw-98k.vtu", "appended", encode=False)  # 98415 tets
# A .pvtu of two disjoint pieces: the writer asks its input for piece i of 2 and
# vtkExtractUnstructuredGridPiece answers with that piece's cells only (no ghost cells), as a
# parallel writer would. (Given the grid directly, every piece would hold every cell.)
pieces = vtkExtractUnstructuredGridPiece()
pieces.SetInputData(small)
pieces.CreateGhostCellsOff()
pw = vtkXMLPUnstructuredGridWriter()
pw.SetFileName(path("appended.pvtu"))
pw.SetInputConnection(pieces.GetOutputPort())
pw.SetNumberOfPieces(2)
pw.SetStartPiece(0)
pw.SetEndPiece(1)
pw.SetDataModeToAppended()
pw.SetEncodeAppendedData(0)
assert pw.Write() == 1


def cell_keys(grid):
    """Each cell as the sorted coordinates of its points (the same cell in two pieces has the
    same key, whatever its point ids there)."""
    pts = grid.GetPoints()
    keys = []
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        keys.append(tuple(sorted(pts.GetPoint(ids.GetId(i)) for i in range(ids.GetNumberOfIds()))))
    return keys


# The pieces split the grid: every cell in exactly one of them.
piece_keys = []
for i in range(2):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path("appended_%d.vtu" % i))
    r.Update()
    piece_keys.append(cell_keys(r.GetOutput()))
whole = cell_keys(small)
counts = [len(k) for k in piece_keys]
assert sum(counts) == len(whole) and min(counts) > 0, (counts, len(whole))
assert set(piece_keys[0]).isdisjoint(piece_keys[1]), "the .pvtu pieces share cells"
assert set(piece_keys[0]) | set(piece_keys[1]) == set(whole), "the .pvtu pieces miss cells"

# ---- Files to refuse, each for its own reason.
with open(path("not-xml.vtu"), "wb") as f:
    f.write(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR binary data, not XML")
open(path("empty.vtu"), "wb").close()
surface = vtkGeometryFilter()
surface.SetInputData(small)
surface.Update()
w = vtkXMLPolyDataWriter()
w.SetFileName(path("surface.vtu"))  # a .vtp renamed
w.SetInputData(surface.GetOutput())
assert w.Write() == 1
w = vtkXMLImageDataWriter()
w.SetFileName(path("image.vtu"))
w.SetInputData(blob_image(5))
assert w.Write() == 1
raw = open(path("appended-raw.vtu"), "rb").read()
with open(path("truncated.vtu"), "wb") as f:
    f.write(raw[: len(raw) // 2])  # cut inside the appended data
with open(path("broken-xml.vtu"), "wb") as f:
    f.write(raw[:300])  # cut inside the XML header
z = bytearray(open(path("appended-zlib.vtu"), "rb").read())
start = z.find(b"<AppendedData") + 200
for i in range(start, start + 200):
    z[i] ^= 0x55  # garbles the compressed blocks
with open(path("corrupt-zlib.vtu"), "wb") as f:
    f.write(bytes(z))
pts = vtkPoints()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
    pts.InsertNextPoint(p)
nocells = vtkUnstructuredGrid()
nocells.SetPoints(pts)
write_vtu(nocells, "no-cells.vtu")
# A .pvtu whose second piece is missing.
text = open(path("appended.pvtu")).read().replace("appended_", "missing-piece_")
with open(path("missing-piece.pvtu"), "w") as f:
    f.write(text)
with open(path("missing-piece_0.vtu"), "wb") as f:
    f.write(open(path("appended_0.vtu"), "rb").read())
lw = vtkPolyDataWriter()
lw.SetFileName(path("legacy-surface.vtk"))
lw.SetInputData(surface.GetOutput())
assert lw.Write() == 1
with open(path("xml-named.vtk"), "wb") as f:
    f.write(raw)

# ---- Array choice: no active scalars, ids and bookkeeping arrays before the field.
def with_arrays(point, cell):
    """A copy of `small` with only the given (name, kind) arrays, none active."""
    g = vtkUnstructuredGrid()
    g.CopyStructure(small)
    for data, arrays, n in ((g.GetPointData(), point, g.GetNumberOfPoints()),
                            (g.GetCellData(), cell, g.GetNumberOfCells())):
        for name, kind in arrays:
            a = {"id": vtkIdTypeArray, "int": vtkIntArray, "float": vtkFloatArray}[kind]()
            a.SetName(name)
            for i in range(n):
                a.InsertNextValue(i if kind != "float" else math.sin(0.01 * i))
            data.AddArray(a)
    return g


write_vtu(with_arrays([("ids", "int"), ("GlobalNodeId", "id"), ("density", "float")],
                      [("ObjectId", "int")]), "arrays.vtu")
write_vtu(with_arrays([("vtkOriginalPointIds", "id")],
                      [("PedigreeElementId", "int"), ("pressure", "float")]), "cell-field.vtu")
write_vtu(with_arrays([("ids", "int")], [("vtkOriginalCellIds", "id")]), "ids-only.vtu")

# ---- Exodus II (the point array becomes a nodal variable: no active scalars on reading).
ew = vtkExodusIIWriter()
ew.SetFileName(path("mesh.e"))
ew.SetInputData(small)
ew.WriteAllTimeStepsOff()
assert ew.Write() == 1
with open(path("mesh.exo"), "wb") as f:
    f.write(open(path("mesh.e"), "rb").read())
with open(path("not-exodus.e"), "w") as f:
    f.write("this is not an Exodus II file\n")

# ---- Collections: blocks of unstructured grids, merged on reading.
def shifted(grid, dx):
    g = vtkUnstructuredGrid()
    g.DeepCopy(grid)
    pts = g.GetPoints()
    for i in range(pts.GetNumberOfPoints()):
        x, y, z = pts.GetPoint(i)
        pts.SetPoint(i, x + dx, y, z)
    return g


def write_vtm(name, blocks):
    mb = vtkMultiBlockDataSet()
    for i, b in enumerate(blocks):
        mb.SetBlock(i, b)
    w = vtkXMLMultiBlockDataWriter()
    w.SetFileName(path(name))
    w.SetInputData(mb)
    assert w.Write() == 1, name


write_vtm("two-blocks.vtm", [small, shifted(small, 1.0)])
write_vtm("mixed.vtm", [small, surface.GetOutput()])
write_vtm("surfaces.vtm", [surface.GetOutput(), surface.GetOutput()])
text = open(path("two-blocks.vtm")).read().replace("two-blocks_1.vtu", "gone_1.vtu")
with open(path("missing-block.vtm"), "w") as f:
    f.write(text)
pd = vtkPartitionedDataSet()
pd.SetPartition(0, small)
pd.SetPartition(1, shifted(small, 1.0))
w = vtkXMLPartitionedDataSetWriter()
w.SetFileName(path("parts.vtpd"))
w.SetInputData(pd)
assert w.Write() == 1

# ---- 64 voxels: the mapper renders them as tetrahedra.
vox = vtkAppendFilter()
vox.AddInputData(blob_image(5))
vox.Update()
assert vox.GetOutput().GetNumberOfCells() == 64, vox.GetOutput().GetNumberOfCells()
assert all(vox.GetOutput().GetCellType(c) == 11 for c in range(64)), "not all VTK_VOXEL"
write_vtu(vox.GetOutput(), "voxels.vtu")  # Summary.HexCells expects 64 x 12 tetrahedra
# ---- A 3-component point array 'vel' and a cell array 'cvel', with their magnitudes and
# components precomputed as 1-component double arrays (the --component references).
def with_vectors(grid):
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    g = vtkUnstructuredGrid()
    g.DeepCopy(grid)
    t = g.GetPointData().GetArray("temperature")
    pts = g.GetPoints()

    def arrays(prefix, n, value):
        vec = vtkDoubleArray()
        vec.SetName(prefix)
        vec.SetNumberOfComponents(3)
        mag, comp1 = vtkDoubleArray(), vtkDoubleArray()
        mag.SetName(prefix + "mag")
        comp1.SetName(prefix + "1")
        for i in range(n):
            v = value(i)
            vec.InsertNextTuple3(*v)
            mag.InsertNextValue(math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
            comp1.InsertNextValue(v[1])
        return vec, mag, comp1

    for a in arrays("vel", g.GetNumberOfPoints(),
                    lambda i: (t.GetValue(i), 1.0 - t.GetValue(i), pts.GetPoint(i)[1] * t.GetValue(i))):
        g.GetPointData().AddArray(a)
    for a in arrays("cvel", g.GetNumberOfCells(), lambda c: (c % 7 / 7.0, 0.5 - c % 5 / 10.0, 0.25)):
        g.GetCellData().AddArray(a)
    return g


write_vtu(with_vectors(small), "vectors.vtu")
print("WriteCLIInputs: ok")
