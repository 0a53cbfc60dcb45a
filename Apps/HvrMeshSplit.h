// Dealing a mesh's cells to MPI ranks (hybrid-render splits files at load time).
#ifndef HvrMeshSplit_h
#define HvrMeshSplit_h

#include "HvrRenderOptions.h"
#include "vtkSmartPointer.h"

class vtkUnstructuredGrid;

namespace hvr
{
/// The cells of `grid` given to `piece` of `pieces`: recursive bisection of the cell centres
/// along the longest axis (Spatial), a hash of the cell id (Random), or all on piece 0 (None).
vtkSmartPointer<vtkUnstructuredGrid> SplitCells(vtkUnstructuredGrid* grid,
  int piece,
  int pieces,
  Split how);
} // namespace hvr

#endif
