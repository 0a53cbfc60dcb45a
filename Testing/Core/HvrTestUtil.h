// Helpers shared by the core tests: small meshes built from hexahedral grids.
#ifndef HvrTestUtil_h
#define HvrTestUtil_h

#include "HvrMesh.h"
#include "HvrTetrahedralize.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

namespace hvrtest
{
/// A tetrahedral mesh that owns its arrays.
struct OwnedMesh
{
  std::vector<double> Points;
  std::vector<int64_t> Tets;
  std::vector<float> Scalars;
  bool CellScalars = false;
  hvr::TetMesh View() const
  {
    return hvr::MakeTetMesh(this->Points, this->Tets, this->Scalars, this->CellScalars);
  }
};

/// n^3 hexahedra over [lo, hi]^3, split with hvr::Tetrahedralizer, point scalars f(x,y,z).
/// With shuffle, point ids are permuted at random (the split must not depend on them).
inline OwnedMesh HexBlock(int n,
  const double lo[3],
  const double hi[3],
  const std::function<double(double, double, double)>& f,
  bool shuffle = false,
  unsigned seed = 1)
{
  OwnedMesh m;
  const int np = n + 1;
  std::vector<int64_t> perm(static_cast<size_t>(np) * np * np);
  std::iota(perm.begin(), perm.end(), 0);
  if (shuffle)
  {
    std::mt19937 rng(seed);
    std::shuffle(perm.begin(), perm.end(), rng);
  }
  m.Points.resize(3 * perm.size());
  m.Scalars.resize(perm.size());
  for (int k = 0; k < np; ++k)
  {
    for (int j = 0; j < np; ++j)
    {
      for (int i = 0; i < np; ++i)
      {
        const int64_t id = perm[(static_cast<int64_t>(k) * np + j) * np + i];
        const double p[3] = { lo[0] + (hi[0] - lo[0]) * i / n,
          lo[1] + (hi[1] - lo[1]) * j / n,
          lo[2] + (hi[2] - lo[2]) * k / n };
        for (int c = 0; c < 3; ++c)
        {
          m.Points[3 * id + c] = p[c];
        }
        m.Scalars[id] = static_cast<float>(f(p[0], p[1], p[2]));
      }
    }
  }
  auto pid = [&](int i, int j, int k) { return perm[(static_cast<int64_t>(k) * np + j) * np + i]; };
  hvr::Tetrahedralizer split(m.Points.data(), static_cast<int64_t>(perm.size()), m.Scalars.data());
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const int64_t hex[8] = { pid(i, j, k),
          pid(i + 1, j, k),
          pid(i + 1, j + 1, k),
          pid(i, j + 1, k),
          pid(i, j, k + 1),
          pid(i + 1, j, k + 1),
          pid(i + 1, j + 1, k + 1),
          pid(i, j + 1, k + 1) };
        split.Split(hvr::Hexahedron, hex, m.Tets);
      }
    }
  }
  m.Points.insert(m.Points.end(), split.ExtraPoints.begin(), split.ExtraPoints.end());
  m.Scalars.insert(m.Scalars.end(), split.ExtraScalars.begin(), split.ExtraScalars.end());
  return m;
}
} // namespace hvrtest

#endif
