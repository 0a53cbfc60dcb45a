// The tetrahedral mesh the sampler reads: non-owning views of plain arrays, so that a mesh
// VTK already holds (all tetrahedra, AOS points) is read in place, whatever the width of its
// point ids (32 or 64 bit) and the precision of its points (float or double).
#ifndef HvrMesh_h
#define HvrMesh_h

#include <cstdint>
#include <vector>

namespace hvr
{
struct TetMesh
{
  /// 3 world coordinates per point: exactly one of Points (double) and PointsF (float).
  const double* Points = nullptr;
  const float* PointsF = nullptr;
  int64_t NumberOfPoints = 0;
  /// 4 point ids per tetrahedron (any orientation): exactly one of Tets and Tets32.
  const int64_t* Tets = nullptr;
  const int32_t* Tets32 = nullptr;
  int64_t NumberOfTets = 0;
  const float* Scalars = nullptr; ///< one value per point, or per tet if CellScalars
  bool CellScalars = false;

  /// Point id k (0..3) of tetrahedron t.
  int64_t PointId(int64_t t, int k) const
  {
    return this->Tets ? this->Tets[4 * t + k] : static_cast<int64_t>(this->Tets32[4 * t + k]);
  }
  /// World coordinates of point i, as doubles.
  void GetPoint(int64_t i, double p[3]) const
  {
    for (int c = 0; c < 3; ++c)
    {
      p[c] = this->Points ? this->Points[3 * i + c] : static_cast<double>(this->PointsF[3 * i + c]);
    }
  }
  /// True if the arrays a non-empty mesh needs are there.
  bool HasArrays() const
  {
    return (this->Points || this->PointsF) && (this->Tets || this->Tets32) && this->Scalars;
  }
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
