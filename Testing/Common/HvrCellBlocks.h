// Meshes of boxes in every cell type the renderer splits, and the exact answers they must
// render to, shared by the core tests (Testing/Core/TestCellTypes.cxx, which split the cells
// with hvr::Tetrahedralizer) and the mapper's (Testing/Cxx/TestCellTypesThroughTheMapper.cxx,
// which hand them to VTK as a vtkUnstructuredGrid). Plain C++: no VTK, no renderer code, so
// the answers are independent of what they check.
//
// A box [lo, hi] is cut into n^3 grid cells ("bricks"); each brick is meshed as one
// hexahedron, one voxel, two wedges, six pyramids around a point added at its centre, or six
// tetrahedra around its main diagonal (Kuhn), or, in a mixed block, as one of these by the
// brick's index. Every mesh is conforming across bricks and across types: each square face is
// cut along the diagonal through its lexicographically smallest corner (the corner of least
// x, y, z), which is the renderer's rule for the quadrilaterals it splits
// (HvrTetrahedralize.h), and the Kuhn tetrahedra and the wedges' triangles use the same
// diagonals.
//
// The answers (emission-absorption with premultiplied colour, the convention of
// HvrTransferFunction.h: opacity a per unit distance u, attenuation tau = a / u per unit of
// world length):
//   a stretch of world length L with tau and the colour c constant: alpha = 1 - exp(-tau L),
//     colour c alpha;
//   a stretch along which tau and c are linear in the distance x (a linear scalar field
//     through a transfer function linear in the scalar):
//       T(x) = exp(-(tau_a x + (tau_b - tau_a) x^2 / (2 L))),
//       C = int_0^L c tau T dx = c_a - c_b T(L) + (c_b - c_a) / L int_0^L T dx
//     (by parts, tau T = -dT/dx), the last integral of a smooth positive function by
//     composite Simpson (error below 1e-12 for the attenuations used here);
//   stretches one after the other composite front to back (C += T_front C_back,
//     T *= T_back).
#ifndef HvrCellBlocks_h
#define HvrCellBlocks_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hvrtest
{
/// VTK's cell type numbers (vtkCellType.h), also hvr::CellType's.
enum BlockCellType : int
{
  BlockTetra = 10,
  BlockVoxel = 11,
  BlockHexahedron = 12,
  BlockWedge = 13,
  BlockPyramid = 14,
  BlockMixed = -1 ///< brick (i, j, k) meshed as kMixedOrder[(i + 2 j + 3 k) % 5]
};

constexpr int kMixedOrder[5] = { BlockHexahedron,
  BlockTetra,
  BlockWedge,
  BlockVoxel,
  BlockPyramid };

inline std::string BlockCellName(int type)
{
  switch (type)
  {
    case BlockTetra:
      return "tetrahedra";
    case BlockVoxel:
      return "voxels";
    case BlockHexahedron:
      return "hexahedra";
    case BlockWedge:
      return "wedges";
    case BlockPyramid:
      return "pyramids";
    default:
      return "mixed cells";
  }
}

/// Cells of VTK types over points, in VTK's point order of each type.
struct CellBlock
{
  std::vector<double> Points;        ///< 3 per point
  std::vector<int> Types;            ///< per cell
  std::vector<int64_t> Offsets{ 0 }; ///< cell c has Connectivity[Offsets[c] .. Offsets[c+1])
  std::vector<int64_t> Connectivity;
  int64_t NumberOfPoints() const { return static_cast<int64_t>(this->Points.size() / 3); }
  int64_t NumberOfCells() const { return static_cast<int64_t>(this->Types.size()); }
  void AddCell(int type, std::initializer_list<int64_t> ids)
  {
    this->Types.push_back(type);
    this->Connectivity.insert(this->Connectivity.end(), ids.begin(), ids.end());
    this->Offsets.push_back(static_cast<int64_t>(this->Connectivity.size()));
  }
};

/// The box [lo, hi] as n^3 bricks meshed as `type` (a BlockCellType).
inline CellBlock MeshBox(int type, int n, const double lo[3], const double hi[3])
{
  CellBlock b;
  const int np = n + 1;
  auto coord = [&](int axis, int i) { return lo[axis] + (hi[axis] - lo[axis]) * i / n; };
  for (int k = 0; k < np; ++k)
  {
    for (int j = 0; j < np; ++j)
    {
      for (int i = 0; i < np; ++i)
      {
        b.Points.insert(b.Points.end(), { coord(0, i), coord(1, j), coord(2, k) });
      }
    }
  }
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        // Corner (a, b, c) in {0, 1}^3 of brick (i, j, k).
        auto v = [&](int a, int bb, int c)
        { return static_cast<int64_t>(((k + c) * np + (j + bb)) * np + (i + a)); };
        const int t = type == BlockMixed ? kMixedOrder[(i + 2 * j + 3 * k) % 5] : type;
        switch (t)
        {
          case BlockHexahedron:
            b.AddCell(t,
              { v(0, 0, 0),
                v(1, 0, 0),
                v(1, 1, 0),
                v(0, 1, 0),
                v(0, 0, 1),
                v(1, 0, 1),
                v(1, 1, 1),
                v(0, 1, 1) });
            break;
          case BlockVoxel:
            b.AddCell(t,
              { v(0, 0, 0),
                v(1, 0, 0),
                v(0, 1, 0),
                v(1, 1, 0),
                v(0, 0, 1),
                v(1, 0, 1),
                v(0, 1, 1),
                v(1, 1, 1) });
            break;
          case BlockWedge:
            // Triangles in the z faces, cut along (0 0) - (1 1); edges along z.
            b.AddCell(
              t, { v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 0, 1), v(1, 0, 1), v(1, 1, 1) });
            b.AddCell(
              t, { v(0, 0, 0), v(1, 1, 0), v(0, 1, 0), v(0, 0, 1), v(1, 1, 1), v(0, 1, 1) });
            break;
          case BlockTetra:
          {
            // Kuhn: from (0 0 0) to (1 1 1) one axis at a time, in each of the 6 orders.
            static const int orders[6][3] = {
              { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 }
            };
            for (const auto& o : orders)
            {
              int p[3] = { 0, 0, 0 };
              int64_t ids[4];
              ids[0] = v(0, 0, 0);
              for (int s = 0; s < 3; ++s)
              {
                p[o[s]] = 1;
                ids[s + 1] = v(p[0], p[1], p[2]);
              }
              b.AddCell(t, { ids[0], ids[1], ids[2], ids[3] });
            }
            break;
          }
          case BlockPyramid:
          {
            const int64_t centre = b.NumberOfPoints();
            b.Points.insert(b.Points.end(),
              { (coord(0, i) + coord(0, i + 1)) / 2,
                (coord(1, j) + coord(1, j + 1)) / 2,
                (coord(2, k) + coord(2, k + 1)) / 2 });
            // The six faces, each as a quadrilateral in cyclic order, apex at the centre.
            b.AddCell(t, { v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), centre });
            b.AddCell(t, { v(0, 0, 1), v(0, 1, 1), v(1, 1, 1), v(1, 0, 1), centre });
            b.AddCell(t, { v(0, 0, 0), v(0, 0, 1), v(1, 0, 1), v(1, 0, 0), centre });
            b.AddCell(t, { v(0, 1, 0), v(1, 1, 0), v(1, 1, 1), v(0, 1, 1), centre });
            b.AddCell(t, { v(0, 0, 0), v(0, 1, 0), v(0, 1, 1), v(0, 0, 1), centre });
            b.AddCell(t, { v(1, 0, 0), v(1, 0, 1), v(1, 1, 1), v(1, 1, 0), centre });
            break;
          }
          default:
            break;
        }
      }
    }
  }
  return b;
}

/// The blocks' points one after the other and their cells interleaved (cell 0 of every block,
/// then cell 1 of every block, ...), so that a cell's neighbour in the list belongs to another
/// block: a per-cell value taken from the wrong cell shows in every block. blockOf[c] says
/// which block cell c came from.
inline CellBlock Interleave(const std::vector<CellBlock>& blocks, std::vector<int>& blockOf)
{
  CellBlock out;
  std::vector<int64_t> base;
  int64_t most = 0;
  for (const CellBlock& b : blocks)
  {
    base.push_back(out.NumberOfPoints());
    out.Points.insert(out.Points.end(), b.Points.begin(), b.Points.end());
    most = std::max(most, b.NumberOfCells());
  }
  blockOf.clear();
  for (int64_t c = 0; c < most; ++c)
  {
    for (size_t i = 0; i < blocks.size(); ++i)
    {
      const CellBlock& b = blocks[i];
      if (c >= b.NumberOfCells())
      {
        continue;
      }
      out.Types.push_back(b.Types[c]);
      for (int64_t k = b.Offsets[c]; k < b.Offsets[c + 1]; ++k)
      {
        out.Connectivity.push_back(b.Connectivity[k] + base[i]);
      }
      out.Offsets.push_back(static_cast<int64_t>(out.Connectivity.size()));
      blockOf.push_back(static_cast<int>(i));
    }
  }
  return out;
}

/// The parameter interval [t0, t1] of the line o + t d inside the box [lo, hi], intersected
/// with [tmin, tmax]; false if empty.
inline bool RayBox(const double o[3],
  const double d[3],
  const double lo[3],
  const double hi[3],
  double tmin,
  double tmax,
  double& t0,
  double& t1)
{
  t0 = tmin;
  t1 = tmax;
  for (int i = 0; i < 3; ++i)
  {
    if (d[i] == 0)
    {
      if (o[i] < lo[i] || o[i] > hi[i])
      {
        return false;
      }
      continue;
    }
    double ta = (lo[i] - o[i]) / d[i], tb = (hi[i] - o[i]) / d[i];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

/// Premultiplied RGBA of a stretch behind `front`, composited into it (eq. 3).
inline void CompositeBehind(double front[4], const double back[4])
{
  const double t = 1 - front[3];
  for (int c = 0; c < 4; ++c)
  {
    front[c] += t * back[c];
  }
}

/// A stretch of world length L with constant attenuation tau and colour rgb.
inline void ConstantStretch(double L, double tau, const double rgb[3], double rgba[4])
{
  const double alpha = -std::expm1(-tau * L);
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] = rgb[c] * alpha;
  }
  rgba[3] = alpha;
}

/// A stretch of world length L along which the attenuation goes linearly from tauA to tauB
/// and the colour from rgbA to rgbB (the closed form above).
inline void LinearStretch(double L,
  double tauA,
  double tauB,
  const double rgbA[3],
  const double rgbB[3],
  double rgba[4])
{
  if (!(L > 0))
  {
    std::fill(rgba, rgba + 4, 0.0);
    return;
  }
  const double g = (tauB - tauA) / L;
  auto T = [&](double x) { return std::exp(-(tauA * x + 0.5 * g * x * x)); };
  const int n = 4096; // Simpson intervals (even)
  const double h = L / n;
  double sum = T(0) + T(L);
  for (int i = 1; i < n; ++i)
  {
    sum += (i % 2 ? 4.0 : 2.0) * T(i * h);
  }
  const double J = sum * h / 3;
  const double TL = T(L);
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] = rgbA[c] - rgbB[c] * TL + (rgbB[c] - rgbA[c]) / L * J;
  }
  rgba[3] = 1 - TL;
}

/// A transfer function linear in the scalar between S0 and S1 (and beyond, as long as the
/// attenuation stays positive): colour RGB0 -> RGB1, opacity A0 -> A1 per unit distance Unit.
struct LinearTransferFunction
{
  double S0, S1;
  double RGB0[3], RGB1[3];
  double A0, A1;
  double Unit;
  void At(double s, double rgb[3], double& tau) const
  {
    const double f = (s - this->S0) / (this->S1 - this->S0);
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = this->RGB0[c] + f * (this->RGB1[c] - this->RGB0[c]);
    }
    tau = (this->A0 + f * (this->A1 - this->A0)) / this->Unit;
  }
};

/// A linear scalar field s = C0 + C[0] x + C[1] y + C[2] z.
struct LinearField
{
  double C0;
  double C[3];
  double operator()(double x, double y, double z) const
  {
    return this->C0 + this->C[0] * x + this->C[1] * y + this->C[2] * z;
  }
  double At(const double p[3]) const { return (*this)(p[0], p[1], p[2]); }
};

/// The exact pixel of the ray o + t d (t in [tmin, tmax]) through the box [lo, hi] holding
/// the linear field through the linear transfer function.
inline void LinearBoxPixel(const double o[3],
  const double d[3],
  double tmin,
  double tmax,
  const double lo[3],
  const double hi[3],
  const LinearField& field,
  const LinearTransferFunction& tf,
  double rgba[4])
{
  std::fill(rgba, rgba + 4, 0.0);
  double t0, t1;
  if (!RayBox(o, d, lo, hi, tmin, tmax, t0, t1))
  {
    return;
  }
  const double pa[3] = { o[0] + t0 * d[0], o[1] + t0 * d[1], o[2] + t0 * d[2] };
  const double pb[3] = { o[0] + t1 * d[0], o[1] + t1 * d[1], o[2] + t1 * d[2] };
  double rgbA[3], rgbB[3], tauA, tauB;
  tf.At(field.At(pa), rgbA, tauA);
  tf.At(field.At(pb), rgbB, tauB);
  const double L = (t1 - t0) * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  LinearStretch(L, tauA, tauB, rgbA, rgbB, rgba);
}

/// A box of constant attenuation and colour.
struct ConstantBox
{
  double Lo[3], Hi[3];
  double Tau;
  double RGB[3];
};

/// The exact pixel of the ray o + t d (t in [tmin, tmax]) through disjoint constant boxes:
/// each crossed over its own length, front to back (piecewise Beer-Lambert). lengths (if
/// given) receives each box's world length along the ray.
inline void ConstantBoxesPixel(const double o[3],
  const double d[3],
  double tmin,
  double tmax,
  const std::vector<ConstantBox>& boxes,
  double rgba[4],
  std::vector<double>* lengths = nullptr)
{
  std::fill(rgba, rgba + 4, 0.0);
  const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  struct Piece
  {
    double T0, L;
    const ConstantBox* Box;
  };
  std::vector<Piece> pieces;
  if (lengths)
  {
    lengths->assign(boxes.size(), 0.0);
  }
  for (size_t i = 0; i < boxes.size(); ++i)
  {
    double t0, t1;
    if (RayBox(o, d, boxes[i].Lo, boxes[i].Hi, tmin, tmax, t0, t1))
    {
      pieces.push_back({ t0, (t1 - t0) * dl, &boxes[i] });
      if (lengths)
      {
        (*lengths)[i] = (t1 - t0) * dl;
      }
    }
  }
  std::sort(
    pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.T0 < b.T0; });
  for (const Piece& p : pieces)
  {
    double back[4];
    ConstantStretch(p.L, p.Box->Tau, p.Box->RGB, back);
    CompositeBehind(rgba, back);
  }
}
} // namespace hvrtest

#endif
