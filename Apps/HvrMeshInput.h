// hybrid-render's mesh input: reading a file as one unstructured grid, and choosing the
// scalar array to render.
#ifndef HvrMeshInput_h
#define HvrMeshInput_h

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkDataArray;
class vtkUnstructuredGrid;

namespace hvr
{
/// The file types ReadMeshFile reads, for messages and --help.
const char* SupportedInputs();

/// Reads `file` as one unstructured grid: VTK XML unstructured grids (.vtu, .pvtu), their
/// collections (.vtm, .vtpd, .vtpc: the blocks are merged), legacy .vtk unstructured grids
/// and Exodus II files (all element blocks merged, the first time step). Throws
/// hvr::CLIError (exit code 1) saying what is wrong with the file when it cannot. `notes` receives
/// remarks for the user (which time step was read, blocks that were left out, ...).
vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file,
  std::vector<std::string>& notes);

/// The scalars to render: an array of the point or cell data, by name (an empty name: the
/// active scalars, which have none).
struct ScalarChoice
{
  std::string Name;
  bool CellData = false;
  /// Of a multi-component array (ChooseScalars' `component`): -1 its magnitude, else the
  /// component rendered.
  int Component = 0;
  int NumberOfComponents = 1;
  bool Chosen = false; ///< chosen by ChooseScalars rather than named with --array
  std::string Why;     ///< how it was chosen, for the user

  /// "point array 'temperature'", "point array 'velocity' (magnitude)" and the like.
  std::string Describe() const;
  /// The component of the array whose range the transfer function spans (vtkDataArray's
  /// GetRange: -1 the magnitude).
  int RangeComponent() const { return this->NumberOfComponents > 1 ? this->Component : 0; }
};

/// The array named `requested` (of the cell data when `cellData`). Without a name: the
/// active scalars (of the cell data with `cellData`, else of the point data), otherwise the
/// first one-component array of the point data, then of the cell data (only the cell data
/// with `cellData`), that is not an id or bookkeeping array (ids, GlobalNodeId,
/// PedigreeElementId, ObjectId, vtkOriginalCellIds, vtkGhostType, ...). `component` (of a
/// named array): -2 one-component arrays only, -1 the magnitude of a multi-component one,
/// k >= 0 its component k. Throws hvr::CLIError when there is none, the named one is not a
/// one-component numeric array (without `component`) or lacks the component.
ScalarChoice ChooseScalars(vtkUnstructuredGrid* grid,
  const std::string& requested,
  bool cellData,
  int component = -2);

/// Whether an array's name says it holds ids or bookkeeping rather than a field to render.
bool IsBookkeepingArray(vtkDataArray* array);

/// The array of `grid` that `choice` names (nullptr when the grid has none).
vtkDataArray* GetScalars(vtkUnstructuredGrid* grid, const ScalarChoice& choice);
} // namespace hvr

#endif
