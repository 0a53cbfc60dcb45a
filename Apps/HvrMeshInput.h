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
/// Reads `file` as one unstructured grid. Throws hvr::CLIError (exit code 1) saying what is
/// wrong with the file when it cannot. `notes` receives remarks for the user (which time
/// step was read, blocks that were left out, ...).
vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file,
  std::vector<std::string>& notes);

/// The scalars to render: an array of the point or cell data, by name (an empty name: the
/// active scalars, which have none).
struct ScalarChoice
{
  std::string Name;
  bool CellData = false;
  bool Chosen = false; ///< chosen by ChooseScalars rather than named with --array
};

/// The array named `requested` (of the cell data when `cellData`), or, without a name, the
/// active scalars. Throws hvr::CLIError when there is none or it is not a one-component
/// numeric array.
ScalarChoice ChooseScalars(vtkUnstructuredGrid* grid, const std::string& requested, bool cellData);

/// The array of `grid` that `choice` names (nullptr when the grid has none).
vtkDataArray* GetScalars(vtkUnstructuredGrid* grid, const ScalarChoice& choice);
} // namespace hvr

#endif
