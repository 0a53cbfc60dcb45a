#include "HvrTestUtil.h"
#include "HvrTetrahedralize.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

namespace
{
double TetVolume(const std::vector<double>& pts, const int64_t* t)
{
  const double* a = &pts[3 * t[0]];
  double u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i)
  {
    u[i] = pts[3 * t[1] + i] - a[i];
    v[i] = pts[3 * t[2] + i] - a[i];
    w[i] = pts[3 * t[3] + i] - a[i];
  }
  return std::fabs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
    6.0;
}

// Every triangular face of a conforming mesh appears once (boundary) or twice (inside).
void CheckConforming(const hvrtest::OwnedMesh& m, int64_t expectedBoundary)
{
  std::map<std::array<int64_t, 3>, int> faces;
  const size_t n = m.Tets.size() / 4;
  for (size_t t = 0; t < n; ++t)
  {
    const int64_t* v = &m.Tets[4 * t];
    static const int f[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } };
    for (const auto& ff : f)
    {
      std::array<int64_t, 3> key = { v[ff[0]], v[ff[1]], v[ff[2]] };
      std::sort(key.begin(), key.end());
      ++faces[key];
    }
  }
  int64_t boundary = 0;
  for (const auto& kv : faces)
  {
    ASSERT_LE(kv.second, 2);
    boundary += kv.second == 1;
  }
  EXPECT_EQ(boundary, expectedBoundary);
}
} // namespace

TEST(Tetrahedralize, HexGridIsConformingWhateverThePointNumbering)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 2, 3 };
  for (bool shuffle : { false, true })
  {
    const auto m = hvrtest::HexBlock(
      3, lo, hi, [](double x, double, double) { return x; }, shuffle, 5);
    EXPECT_EQ(m.Tets.size() / 4, 27u * 12);
    // Boundary: 6 sides x 9 quads x 2 triangles.
    CheckConforming(m, 6 * 9 * 2);
    double vol = 0;
    for (size_t t = 0; t < m.Tets.size() / 4; ++t)
    {
      vol += TetVolume(m.Points, &m.Tets[4 * t]);
    }
    EXPECT_NEAR(vol, 6.0, 1e-12);
    // Centre scalars are the mean of the hexahedron's corners.
    EXPECT_EQ(m.Scalars.size(), 64u + 27u);
  }
}

TEST(Tetrahedralize, WedgesAndPyramidsMatchOnSharedQuads)
{
  // A unit cube cut into two wedges along a diagonal plane, plus a pyramid on the top face
  // and on a side; all sharing quads must be cut the same way.
  std::vector<double> pts = {
    0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0.5, 0.5, 2, 2, 0.5, 0.5
  };
  hvr::Tetrahedralizer s(pts.data(), 10, nullptr);
  hvrtest::OwnedMesh m;
  m.Points = pts;
  // Wedge A: triangle (0 1 2) bottom, (4 5 6) top. Wedge B: (0 2 3), (4 6 7).
  const int64_t wa[6] = { 0, 1, 2, 4, 5, 6 }, wb[6] = { 0, 2, 3, 4, 6, 7 };
  const int64_t pyTop[5] = { 4, 5, 6, 7, 8 }, pySide[5] = { 1, 2, 6, 5, 9 };
  EXPECT_EQ(s.Split(hvr::Wedge, wa, m.Tets), 3);
  EXPECT_EQ(s.Split(hvr::Wedge, wb, m.Tets), 3);
  EXPECT_EQ(s.Split(hvr::Pyramid, pyTop, m.Tets), 2);
  EXPECT_EQ(s.Split(hvr::Pyramid, pySide, m.Tets), 2);
  EXPECT_EQ(hvr::CornerCount(42), 0);
  std::vector<int64_t> none;
  EXPECT_EQ(s.Split(42, wa, none), 0);
  double vol = 0;
  for (size_t t = 0; t < m.Tets.size() / 4; ++t)
  {
    vol += TetVolume(pts, &m.Tets[4 * t]);
  }
  EXPECT_NEAR(vol, 1.0 + 1.0 / 3 + 1.0 / 3, 1e-12);
  // Boundary faces: cube sides not covered by pyramids (bottom 2, 3 sides x 2 = 6 -> 8) plus
  // the pyramids' 4 slanted triangles each (8).
  CheckConforming(m, 8 + 8);
}

TEST(Tetrahedralize, VoxelsMatchHexahedraAndEachOther)
{
  // Two voxels side by side (VTK voxel point order) and a hexahedron on top: every face they
  // share must be cut the same way.
  std::vector<double> pts;
  auto id = [](int i, int j, int k) { return static_cast<int64_t>((k * 2 + j) * 3 + i); };
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        pts.insert(pts.end(), { double(i), double(j), double(k) });
      }
    }
  }
  hvr::Tetrahedralizer s(pts.data(), static_cast<int64_t>(pts.size() / 3), nullptr);
  hvrtest::OwnedMesh m;
  for (int i = 0; i < 2; ++i)
  {
    const int64_t vox[8] = { id(i, 0, 0),
      id(i + 1, 0, 0),
      id(i, 1, 0),
      id(i + 1, 1, 0),
      id(i, 0, 1),
      id(i + 1, 0, 1),
      id(i, 1, 1),
      id(i + 1, 1, 1) };
    EXPECT_EQ(s.Split(hvr::Voxel, vox, m.Tets), 12);
  }
  const int64_t hex[8] = { id(0, 0, 1),
    id(1, 0, 1),
    id(1, 1, 1),
    id(0, 1, 1),
    id(0, 0, 2),
    id(1, 0, 2),
    id(1, 1, 2),
    id(0, 1, 2) };
  EXPECT_EQ(s.Split(hvr::Hexahedron, hex, m.Tets), 12);
  m.Points = pts;
  m.Points.insert(m.Points.end(), s.ExtraPoints.begin(), s.ExtraPoints.end());
  double vol = 0;
  for (size_t t = 0; t < m.Tets.size() / 4; ++t)
  {
    vol += TetVolume(m.Points, &m.Tets[4 * t]);
  }
  EXPECT_NEAR(vol, 3.0, 1e-12);
  // Boundary of the L-shaped union of three unit cubes: 14 unit squares, 2 triangles each.
  CheckConforming(m, 14 * 2);
}
