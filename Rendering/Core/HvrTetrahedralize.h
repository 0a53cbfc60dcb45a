// Splitting of 3D linear cells into tetrahedra that match across shared faces.
//
// Every quadrilateral face is cut along the diagonal through its smallest vertex, "smallest"
// in the lexicographic order of the coordinates (x, then y, then z; point id on ties). Two
// cells sharing a face therefore cut it the same way, whatever their point numbering, also
// when they sit on different processes. Wedges become 3 tets and pyramids 2 (always possible
// with this rule); hexahedra and voxels get a centre point and become 12 tets (the two-
// diagonal patterns that cannot be split into 5 or 6 tets without a new point are avoided).
// Cell type numbers are VTK's.
#ifndef HvrTetrahedralize_h
#define HvrTetrahedralize_h

#include <cstdint>
#include <vector>

namespace hvr
{
enum CellType : int
{
  Tetra = 10,
  Voxel = 11,
  Hexahedron = 12,
  Wedge = 13,
  Pyramid = 14
};

/// Number of corner points a supported 3D type has (0 if unsupported).
int CornerCount(int cellType);

class Tetrahedralizer
{
public:
  /// points: 3 doubles per point; scalars: one per point (may be null).
  Tetrahedralizer(const double* points, int64_t numPoints, const float* scalars)
    : Points(points)
    , NumPoints(numPoints)
    , Scalars(scalars)
  {
  }

  /// Appends the tets of one cell (ids already validated) to `tets` (4 ids each). Centre
  /// points of hexahedra get ids NumPoints + i, their coordinates and (mean) scalars go to
  /// ExtraPoints / ExtraScalars. Returns the number of tets appended (0: unsupported type).
  int Split(int cellType, const int64_t* ids, std::vector<int64_t>& tets);

  std::vector<double> ExtraPoints;
  std::vector<float> ExtraScalars;

private:
  bool Less(int64_t a, int64_t b) const;
  void SplitQuad(const int64_t q[4], int64_t tri[2][3]) const;

  const double* Points;
  int64_t NumPoints;
  const float* Scalars;
};
} // namespace hvr

#endif
