// The tetrahedral mesh the sampler reads (non-owning views of plain arrays).
#ifndef HvrMesh_h
#define HvrMesh_h

#include <cstdint>
#include <vector>

namespace hvr
{
struct TetMesh
{
  const double* Points = nullptr; ///< 3 world coordinates per point
  int64_t NumberOfPoints = 0;
  const int64_t* Tets = nullptr; ///< 4 point ids per tetrahedron (any orientation)
  int64_t NumberOfTets = 0;
  const float* Scalars = nullptr; ///< one value per point, or per tet if CellScalars
  bool CellScalars = false;
};

/// A view of arrays owned elsewhere: 3 doubles per point, 4 ids per tet, one scalar per point
/// (or per tet with cellScalars).
inline TetMesh MakeTetMesh(const std::vector<double>& points,
  const std::vector<int64_t>& tets,
  const std::vector<float>& scalars,
  bool cellScalars)
{
  TetMesh m;
  m.Points = points.data();
  m.NumberOfPoints = static_cast<int64_t>(points.size() / 3);
  m.Tets = tets.data();
  m.NumberOfTets = static_cast<int64_t>(tets.size() / 4);
  m.Scalars = scalars.data();
  m.CellScalars = cellScalars;
  return m;
}
} // namespace hvr

#endif
