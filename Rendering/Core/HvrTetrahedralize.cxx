#include "HvrTetrahedralize.h"

namespace hvr
{
int CornerCount(int cellType)
{
  switch (cellType)
  {
    case Tetra:
      return 4;
    case Voxel:
    case Hexahedron:
      return 8;
    case Wedge:
      return 6;
    case Pyramid:
      return 5;
    default:
      return 0;
  }
}

bool Tetrahedralizer::Less(int64_t a, int64_t b) const
{
  const double* p = this->Points + 3 * a;
  const double* q = this->Points + 3 * b;
  for (int i = 0; i < 3; ++i)
  {
    if (p[i] != q[i])
    {
      return p[i] < q[i];
    }
  }
  return a < b;
}

// Cuts quad (q0 q1 q2 q3) along the diagonal through its smallest vertex.
void Tetrahedralizer::SplitQuad(const int64_t q[4], int64_t tri[2][3]) const
{
  int m = 0;
  for (int i = 1; i < 4; ++i)
  {
    if (this->Less(q[i], q[m]))
    {
      m = i;
    }
  }
  const int a = m, b = (m + 1) % 4, c = (m + 2) % 4, d = (m + 3) % 4;
  tri[0][0] = q[a];
  tri[0][1] = q[b];
  tri[0][2] = q[c];
  tri[1][0] = q[a];
  tri[1][1] = q[c];
  tri[1][2] = q[d];
}

int Tetrahedralizer::Split(int cellType, const int64_t* ids, std::vector<int64_t>& tets)
{
  auto tet = [&tets](int64_t a, int64_t b, int64_t c, int64_t d)
  {
    tets.push_back(a);
    tets.push_back(b);
    tets.push_back(c);
    tets.push_back(d);
  };
  switch (cellType)
  {
    case Tetra:
      tet(ids[0], ids[1], ids[2], ids[3]);
      return 1;
    case Pyramid:
    {
      int64_t tri[2][3];
      SplitQuad(ids, tri);
      tet(tri[0][0], tri[0][1], tri[0][2], ids[4]);
      tet(tri[1][0], tri[1][1], tri[1][2], ids[4]);
      return 2;
    }
    case Wedge:
    {
      // Rotate/flip so that the smallest vertex is v[0]; triangles (0 1 2), (3 4 5), edges
      // 0-3, 1-4, 2-5. The quads through v[0] are then cut from v[0]; the third quad
      // (1 2 5 4) is cut along 1-5 or 2-4.
      int m = 0;
      for (int i = 1; i < 6; ++i)
      {
        if (this->Less(ids[i], ids[m]))
        {
          m = i;
        }
      }
      int64_t base[6];
      for (int i = 0; i < 6; ++i)
      {
        base[i] = m >= 3 ? ids[(i + 3) % 6] : ids[i];
      }
      const int r = m % 3;
      int64_t v[6];
      for (int i = 0; i < 3; ++i)
      {
        v[i] = base[(i + r) % 3];
        v[3 + i] = base[3 + (i + r) % 3];
      }
      int64_t s = v[1];
      for (int i : { 2, 4, 5 })
      {
        if (this->Less(v[i], s))
        {
          s = v[i];
        }
      }
      if (s == v[1] || s == v[5])
      {
        tet(v[0], v[1], v[2], v[5]);
        tet(v[0], v[1], v[5], v[4]);
        tet(v[0], v[4], v[5], v[3]);
      }
      else
      {
        tet(v[0], v[1], v[2], v[4]);
        tet(v[0], v[4], v[2], v[5]);
        tet(v[0], v[4], v[5], v[3]);
      }
      return 3;
    }
    case Voxel:
    case Hexahedron:
    {
      int64_t h[8];
      static const int voxelToHex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
      for (int i = 0; i < 8; ++i)
      {
        h[i] = cellType == Voxel ? ids[voxelToHex[i]] : ids[i];
      }
      static const int faces[6][4] = { { 0, 1, 2, 3 },
        { 4, 5, 6, 7 },
        { 0, 1, 5, 4 },
        { 1, 2, 6, 5 },
        { 2, 3, 7, 6 },
        { 3, 0, 4, 7 } };
      double c[3] = { 0, 0, 0 };
      double sc = 0;
      for (int i = 0; i < 8; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          c[k] += this->Points[3 * h[i] + k];
        }
        sc += this->Scalars ? this->Scalars[h[i]] : 0.0;
      }
      const int64_t centre = this->NumPoints + static_cast<int64_t>(this->ExtraScalars.size());
      for (int k = 0; k < 3; ++k)
      {
        this->ExtraPoints.push_back(c[k] / 8.0);
      }
      this->ExtraScalars.push_back(static_cast<float>(sc / 8.0));
      for (const auto& f : faces)
      {
        const int64_t q[4] = { h[f[0]], h[f[1]], h[f[2]], h[f[3]] };
        int64_t tri[2][3];
        SplitQuad(q, tri);
        tet(tri[0][0], tri[0][1], tri[0][2], centre);
        tet(tri[1][0], tri[1][1], tri[1][2], centre);
      }
      return 12;
    }
    default:
      return 0;
  }
}
} // namespace hvr
