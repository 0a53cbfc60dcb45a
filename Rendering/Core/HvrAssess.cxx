// Cell assessment (paper section 3.1): Sampler::Assess and its three passes.
//
// 1. ProjectPoints  per point: view-space coordinates (the doubles every later step and every
//    rank computes identically), screen position, frustum outcode, transfer-function
//    coordinate. A tetrahedron shares its points with about five others, so the divisions of
//    the projection are paid once per point, not per cell and vertex.
// 2. CullCells      per cell: point ids, finite values, frustum, the pixels whose centre it may
//    cover, transfer-function opacity, orientation; one verdict byte per cell and a count of
//    visible cells per block of cells.
// 3. RecordCells    per visible cell, in place at its block's offset: bounds and depth range.
// Nothing is allocated once the buffers have grown to the mesh.
//
// Screen bounds. A pixel (i, j) can hold a sample of a cell only if its centre (i + 0.5,
// j + 0.5) lies in the projection of the cell's vertices (the sample points of a pixel are
// within a relative 2^-52 of its ray). The screen positions are rounded to float: for a
// position X inside the image, |float(X) - X| <= 2^-24 (|X| + 1), plus the double projection's
// error (below 2^-48 (|X| + 1)). So the bounds take every pixel whose centre is within
// m = 2^-22 (max(W, H) + 2) of the vertices' box, four times that bound; a pixel outside
// cannot hold a sample (tested: BoundsCoverPixelCentresOnTheBoxEdges).
#include "HvrSampler.h"

#include "HvrPredicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr int64_t CellBlock = 8192;
constexpr uint8_t NonFiniteBit = 64, NearBit = 16, SideBits = 63;

// Why a cell is not visible, or its orientation when it is.
enum Verdict : uint8_t
{
  Culled = 0,
  VisiblePositive = 1,
  VisibleNegative = 2
};

struct Bounds
{
  int X0, Y0, X1, Y1;
  bool Empty() const { return X1 < X0 || Y1 < Y0; }
};

// Pixels whose centre may be covered by the box [bx0, bx1] x [by0, by1] widened by m,
// clipped to the region.
Bounds PixelBounds(double bx0, double bx1, double by0, double by1, double m, const Rect& reg)
{
  Bounds b;
  b.X0 = static_cast<int>(std::max<double>(std::ceil(bx0 - 0.5 - m), reg.X0));
  b.X1 = static_cast<int>(std::min<double>(std::floor(bx1 - 0.5 + m), reg.X1 - 1));
  b.Y0 = static_cast<int>(std::max<double>(std::ceil(by0 - 0.5 - m), reg.Y0));
  b.Y1 = static_cast<int>(std::min<double>(std::floor(by1 - 0.5 + m), reg.Y1 - 1));
  return b;
}

// Screen bounds of a perspective cell crossing the near plane: the vertices in front and the
// points where its edges cross the plane, in double.
Bounds NearCellBounds(const double* const v[4], const View& view, double m, const Rect& reg)
{
  const double nearZ = view.NearDepth();
  double bx0 = Inf, bx1 = -Inf, by0 = Inf, by1 = -Inf;
  auto add = [&](const double p[3])
  {
    const double X = view.ScreenX(p), Y = view.ScreenY(p);
    bx0 = std::min(bx0, X);
    bx1 = std::max(bx1, X);
    by0 = std::min(by0, Y);
    by1 = std::max(by1, Y);
  };
  for (int i = 0; i < 4; ++i)
  {
    if (v[i][2] >= nearZ)
    {
      add(v[i]);
    }
    for (int j = i + 1; j < 4; ++j)
    {
      const double zi = v[i][2] - nearZ, zj = v[j][2] - nearZ;
      if ((zi < 0) != (zj < 0))
      {
        const double w = zi / (zi - zj);
        const double p[3] = {
          v[i][0] + w * (v[j][0] - v[i][0]), v[i][1] + w * (v[j][1] - v[i][1]), nearZ
        };
        add(p);
      }
    }
  }
  return PixelBounds(bx0, bx1, by0, by1, m, reg);
}

// What the cell passes share: the point ids and data of one tetrahedron.
struct CellView
{
  int64_t Ids[4];
  const PointInfo* Info[4];
  const double* V[4];
  uint8_t OutAnd, OutOr;
};

inline bool LoadCell(const TetMesh& mesh,
  const PointInfo* info,
  const double* vp,
  int64_t c,
  CellView& cell)
{
  cell.OutAnd = 0xff;
  cell.OutOr = 0;
  for (int k = 0; k < 4; ++k)
  {
    const int64_t id = mesh.PointId(c, k);
    if (id < 0 || id >= mesh.NumberOfPoints)
    {
      return false;
    }
    cell.Ids[k] = id;
    cell.Info[k] = info + id;
    cell.V[k] = vp + 3 * id;
    cell.OutAnd &= info[id].Outcode;
    cell.OutOr |= info[id].Outcode;
  }
  return true;
}

inline Bounds CellBounds(const CellView& cell, const View& view, double m, const Rect& reg)
{
  if ((cell.OutOr & NearBit) && !view.Parallel())
  {
    return NearCellBounds(cell.V, view, m, reg);
  }
  float x0 = cell.Info[0]->X, x1 = x0, y0 = cell.Info[0]->Y, y1 = y0;
  for (int k = 1; k < 4; ++k)
  {
    x0 = std::min(x0, cell.Info[k]->X);
    x1 = std::max(x1, cell.Info[k]->X);
    y0 = std::min(y0, cell.Info[k]->Y);
    y1 = std::max(y1, cell.Info[k]->Y);
  }
  return PixelBounds(x0, x1, y0, y1, m, reg);
}

double ScreenMargin(const View& view)
{
  return std::ldexp(static_cast<double>(std::max(view.Width(), view.Height()) + 2), -22);
}
} // namespace

bool Sampler::Assess(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const Rect& region,
  const ParallelFor& pfor,
  AssessStats& stats,
  std::string& error)
{
  stats = AssessStats();
  stats.Total = mesh.NumberOfTets;
  this->Cells.clear();
  this->ZMin = 1;
  this->ZMax = 0;
  Rect reg = region;
  reg.X0 = std::max(reg.X0, 0);
  reg.Y0 = std::max(reg.Y0, 0);
  reg.X1 = std::min(reg.X1, view.Width());
  reg.Y1 = std::min(reg.Y1, view.Height());
  this->Region = reg;
  if (mesh.NumberOfTets > 0x7fffffff)
  {
    error = "a process can hold at most 2147483647 tetrahedra, this one has " +
      std::to_string(mesh.NumberOfTets);
    stats.Invalid = mesh.NumberOfTets;
    return false;
  }
  if (!view.IsValid() || mesh.NumberOfTets <= 0 || reg.Empty())
  {
    stats.CulledFrustum = mesh.NumberOfTets > 0 && view.IsValid() ? mesh.NumberOfTets : 0;
    stats.Invalid = view.IsValid() ? 0 : mesh.NumberOfTets;
    return true;
  }
  if (!mesh.HasArrays() || mesh.NumberOfPoints <= 0)
  {
    stats.Invalid = stats.BadIds = mesh.NumberOfTets;
    return true;
  }
  this->ProjectPoints(mesh, view, tf, pfor);
  this->CullCells(mesh, view, tf, pfor, stats);
  this->RecordCells(mesh, view, pfor);
  stats.Visible = static_cast<int64_t>(this->Cells.size());
  return true;
}

void Sampler::ProjectPoints(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const ParallelFor& pfor)
{
  this->Points.resize(3 * static_cast<size_t>(mesh.NumberOfPoints));
  this->Info.resize(static_cast<size_t>(mesh.NumberOfPoints));
  double* vp = this->Points.data();
  PointInfo* info = this->Info.data();
  const bool ortho = view.Parallel();
  const double a0 = view.MinA(), a1 = view.MaxA(), b0 = view.MinB(), b1 = view.MaxB();
  const double nearZ = view.NearDepth(), farZ = view.FarDepth();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pfor(mesh.NumberOfPoints,
    4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        double w[3];
        mesh.GetPoint(i, w);
        double* v = vp + 3 * i;
        view.ToView(w, v);
        const double x = v[0], y = v[1], z = v[2];
        // The side planes of the view through the eye (perspective) or parallel to the axis.
        const double s = ortho ? 1.0 : z;
        uint8_t m = 0;
        m |= (x < a0 * s) ? 1 : 0;
        m |= (x > a1 * s) ? 2 : 0;
        m |= (y < b0 * s) ? 4 : 0;
        m |= (y > b1 * s) ? 8 : 0;
        m |= (z < nearZ) ? NearBit : 0;
        m |= (z > farZ) ? 32 : 0;
        const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
        PointInfo& p = info[i];
        p.X = ortho || z >= nearZ ? static_cast<float>(view.ScreenX(v)) : nan;
        p.Y = ortho || z >= nearZ ? static_cast<float>(view.ScreenY(v)) : nan;
        p.TF = 0.f;
        bool scalarOk = true;
        if (!mesh.CellScalars)
        {
          const float sc = mesh.Scalars[i];
          scalarOk = std::isfinite(sc);
          p.TF = tf.Coordinate(sc);
        }
        p.Outcode = static_cast<uint8_t>(m | (finite && scalarOk ? 0 : NonFiniteBit));
      }
    });
}

void Sampler::CullCells(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const ParallelFor& pfor,
  AssessStats& stats)
{
  const int64_t nblocks = (mesh.NumberOfTets + CellBlock - 1) / CellBlock;
  this->Verdict.resize(static_cast<size_t>(mesh.NumberOfTets));
  this->BlockVisible.assign(static_cast<size_t>(nblocks) + 1, 0);
  this->BlockStats.assign(static_cast<size_t>(nblocks), AssessStats());
  const PointInfo* info = this->Info.data();
  const double* vp = this->Points.data();
  const double m = ScreenMargin(view);
  const Rect reg = this->Region;
  pfor(nblocks,
    1,
    [&](int64_t bb, int64_t be)
    {
      for (int64_t blk = bb; blk < be; ++blk)
      {
        AssessStats& st = this->BlockStats[blk];
        int64_t visible = 0;
        const int64_t cb = blk * CellBlock, ce = std::min(mesh.NumberOfTets, cb + CellBlock);
        for (int64_t c = cb; c < ce; ++c)
        {
          uint8_t& verdict = this->Verdict[c];
          verdict = Culled;
          CellView cell;
          if (!LoadCell(mesh, info, vp, c, cell))
          {
            ++st.Invalid;
            ++st.BadIds;
            continue;
          }
          float t0, t1;
          if (mesh.CellScalars)
          {
            const float s = mesh.Scalars[c];
            cell.OutOr |= std::isfinite(s) ? 0 : NonFiniteBit;
            t0 = t1 = tf.Coordinate(s);
          }
          else
          {
            t0 = std::min(std::min(cell.Info[0]->TF, cell.Info[1]->TF),
              std::min(cell.Info[2]->TF, cell.Info[3]->TF));
            t1 = std::max(std::max(cell.Info[0]->TF, cell.Info[1]->TF),
              std::max(cell.Info[2]->TF, cell.Info[3]->TF));
          }
          if (cell.OutOr & NonFiniteBit)
          {
            ++st.Invalid;
            ++st.NonFinite;
            continue;
          }
          if ((cell.OutAnd & SideBits) || CellBounds(cell, view, m, reg).Empty())
          {
            ++st.CulledFrustum;
            continue;
          }
          if (!tf.AnyVisibleCoordinates(t0, t1))
          {
            ++st.CulledOpacity;
            continue;
          }
          const int orient = Orient3D(cell.V[0], cell.V[1], cell.V[2], cell.V[3]);
          if (orient == 0)
          {
            ++st.Invalid;
            ++st.Degenerate;
            continue;
          }
          verdict = orient > 0 ? VisiblePositive : VisibleNegative;
          ++visible;
        }
        this->BlockVisible[blk + 1] = visible;
      }
    });
  for (int64_t b = 0; b < nblocks; ++b)
  {
    const AssessStats& s = this->BlockStats[b];
    stats.CulledFrustum += s.CulledFrustum;
    stats.CulledOpacity += s.CulledOpacity;
    stats.Invalid += s.Invalid;
    stats.BadIds += s.BadIds;
    stats.NonFinite += s.NonFinite;
    stats.Degenerate += s.Degenerate;
    this->BlockVisible[b + 1] += this->BlockVisible[b];
  }
}

void Sampler::RecordCells(const TetMesh& mesh, const View& view, const ParallelFor& pfor)
{
  const int64_t nblocks = static_cast<int64_t>(this->BlockVisible.size()) - 1;
  this->Cells.resize(static_cast<size_t>(this->BlockVisible.back()));
  // Per block depth range, reduced after the pass.
  std::vector<double>& range = this->BlockRange;
  range.assign(2 * static_cast<size_t>(nblocks), Inf);
  const PointInfo* info = this->Info.data();
  const double* vp = this->Points.data();
  const double m = ScreenMargin(view);
  const Rect reg = this->Region;
  const double nearZ = view.NearDepth(), farZ = view.FarDepth();
  pfor(nblocks,
    1,
    [&](int64_t bb, int64_t be)
    {
      for (int64_t blk = bb; blk < be; ++blk)
      {
        VisibleCell* out = this->Cells.data() + this->BlockVisible[blk];
        double zmin = Inf, zmax = -Inf;
        const int64_t cb = blk * CellBlock, ce = std::min(mesh.NumberOfTets, cb + CellBlock);
        for (int64_t c = cb; c < ce; ++c)
        {
          const uint8_t verdict = this->Verdict[c];
          if (verdict == Culled)
          {
            continue;
          }
          CellView cell;
          LoadCell(mesh, info, vp, c, cell);
          const Bounds b = CellBounds(cell, view, m, reg);
          double zlo = cell.V[0][2], zhi = zlo;
          for (int k = 1; k < 4; ++k)
          {
            zlo = std::min(zlo, cell.V[k][2]);
            zhi = std::max(zhi, cell.V[k][2]);
          }
          zlo = std::max(zlo, nearZ);
          zhi = std::min(zhi, farZ);
          // Round outwards so that the float range still contains every sample of the cell.
          float flo = static_cast<float>(zlo), fhi = static_cast<float>(zhi);
          if (static_cast<double>(flo) > zlo)
          {
            flo = std::nextafter(flo, -std::numeric_limits<float>::infinity());
          }
          if (static_cast<double>(fhi) < zhi)
          {
            fhi = std::nextafter(fhi, std::numeric_limits<float>::infinity());
          }
          out->Cell = static_cast<uint32_t>(c) | (verdict == VisibleNegative ? 0x80000000u : 0u);
          out->ZMin = flo;
          out->ZMax = fhi;
          out->X0 = static_cast<int16_t>(b.X0);
          out->Y0 = static_cast<int16_t>(b.Y0);
          out->X1 = static_cast<int16_t>(b.X1);
          out->Y1 = static_cast<int16_t>(b.Y1);
          ++out;
          zmin = std::min<double>(zmin, flo);
          zmax = std::max<double>(zmax, fhi);
        }
        range[2 * blk] = zmin;
        range[2 * blk + 1] = -zmax;
      }
    });
  double zmin = Inf, zmax = -Inf;
  for (int64_t b = 0; b < nblocks; ++b)
  {
    zmin = std::min(zmin, range[2 * b]);
    zmax = std::max(zmax, -range[2 * b + 1]);
  }
  if (!this->Cells.empty())
  {
    this->ZMin = zmin;
    this->ZMax = zmax;
  }
}
} // namespace hvr
