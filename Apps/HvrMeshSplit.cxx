#include "HvrMeshSplit.h"

#include "vtkExtractCells.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace hvr
{
namespace
{
/// Cell ids of piece `piece` of `pieces` by recursive bisection of the cell centres.
void SpatialPiece(vtkUnstructuredGrid* grid, int piece, int pieces, vtkIdList* keep)
{
  const vtkIdType n = grid->GetNumberOfCells();
  std::vector<std::array<double, 3>> centre(n);
  std::vector<vtkIdType> ids(n);
  for (vtkIdType c = 0; c < n; ++c)
  {
    double b[6];
    grid->GetCellBounds(c, b);
    centre[c] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    ids[c] = c;
  }
  size_t lo = 0, hi = ids.size();
  int p0 = 0, np = pieces;
  while (np > 1)
  {
    double mn[3] = { 1e300, 1e300, 1e300 }, mx[3] = { -1e300, -1e300, -1e300 };
    for (size_t i = lo; i < hi; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        mn[k] = std::min(mn[k], centre[ids[i]][k]);
        mx[k] = std::max(mx[k], centre[ids[i]][k]);
      }
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
    {
      axis = (mx[k] - mn[k] > mx[axis] - mn[axis]) ? k : axis;
    }
    const int left = np / 2;
    const size_t mid = lo + (hi - lo) * left / np;
    std::nth_element(ids.begin() + lo,
      ids.begin() + mid,
      ids.begin() + hi,
      [&](vtkIdType a, vtkIdType b) {
        return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
      });
    if (piece < p0 + left)
    {
      hi = mid;
      np = left;
    }
    else
    {
      lo = mid;
      p0 += left;
      np -= left;
    }
  }
  for (size_t i = lo; i < hi; ++i)
  {
    keep->InsertNextId(ids[i]);
  }
}
} // namespace

vtkSmartPointer<vtkUnstructuredGrid> SplitCells(vtkUnstructuredGrid* grid,
  int piece,
  int pieces,
  Split how)
{
  const vtkIdType n = grid->GetNumberOfCells();
  vtkNew<vtkIdList> keep;
  if (how == Split::None)
  {
    // Every cell stays on rank 0, as a reader of a single-piece file leaves them.
    for (vtkIdType c = 0; piece == 0 && c < n; ++c)
    {
      keep->InsertNextId(c);
    }
  }
  else if (how == Split::Spatial)
  {
    SpatialPiece(grid, piece, pieces, keep);
  }
  else
  {
    for (vtkIdType c = 0; c < n; ++c)
    {
      if (static_cast<int>((static_cast<uint64_t>(c) * 2654435761u) % pieces) == piece)
      {
        keep->InsertNextId(c);
      }
    }
  }
  vtkNew<vtkExtractCells> extract;
  extract->SetInputData(grid);
  extract->SetCellList(keep);
  extract->Update();
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(extract->GetOutput());
  return out;
}
} // namespace hvr
