// The tetrahedral mesh the sampler reads (non-owning views of plain arrays).
#ifndef HvrMesh_h
#define HvrMesh_h

#include <cstdint>

namespace hvr
{
struct TetMesh
{
  const double* Points = nullptr; ///< 3 world coordinates per point
  int64_t NumberOfPoints = 0;
  const int64_t* Tets = nullptr;  ///< 4 point ids per tetrahedron (any orientation)
  int64_t NumberOfTets = 0;
  const float* Scalars = nullptr; ///< one value per point, or per tet if CellScalars
  bool CellScalars = false;
};
} // namespace hvr

#endif
