#include "HvrSampler.h"

#include "HvrGroup.h"
#include "HvrPredicates.h"
#include "HvrTetGeometry.h"
#include "HvrTiles.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>

namespace hvr
{

void PartialImage::Clear(int w, int h)
{
  this->Width = w;
  this->Height = h;
  this->Offsets.assign(static_cast<size_t>(w) * h + 1, 0);
  this->Partials.clear();
}

namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

struct Segment
{
  uint32_t Pixel; // index inside the tile
  int32_t First, Last;
  float Value; // scalar at sample First
  float Slope; // scalar increment per sample
};

struct PixelState
{
  Partial Open;
  float Alpha;  // opacity of the closed partials in front (this process only)
  float Length; // world length one sample stands for
  int32_t KMax; // last sample before opaque geometry
  bool HasOpen;
  bool Done;
};

struct TilePartial
{
  uint32_t Pixel; // global pixel index
  Partial P;
};

struct Scratch
{
  std::vector<Segment> Segments;
  std::vector<Segment> Sorted;
  std::vector<int64_t> Offsets, Cursor;
  std::vector<PixelState> Pixels;
  SampleStats Stats;
  int64_t Bytes() const
  {
    return static_cast<int64_t>(
      (this->Segments.capacity() + this->Sorted.capacity()) * sizeof(Segment) +
      (this->Offsets.capacity() + this->Cursor.capacity()) * sizeof(int64_t) +
      this->Pixels.capacity() * sizeof(PixelState));
  }
};

class ScratchPool
{
public:
  Scratch* Get()
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    if (this->Free.empty())
    {
      this->All.emplace_back(new Scratch);
      return this->All.back().get();
    }
    Scratch* s = this->Free.back();
    this->Free.pop_back();
    return s;
  }
  void Put(Scratch* s)
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Free.push_back(s);
  }
  std::vector<std::unique_ptr<Scratch>> All;

private:
  std::mutex Mutex;
  std::vector<Scratch*> Free;
};

// Smallest k in [lo, hi] with depth(k) >= z (hi + 1 if none), exact w.r.t. Depth().
inline int64_t FirstAtOrAfter(const DepthSampling& ds, double z, int64_t lo, int64_t hi)
{
  if (!(z > ds.Depth(lo)))
  {
    return z <= ds.Depth(lo) ? lo : hi + 1; // NaN: none
  }
  if (z > ds.Depth(hi))
  {
    return hi + 1;
  }
  int64_t k = static_cast<int64_t>(std::ceil((z - ds.Begin) / ds.Step - 0.5));
  k = std::min(std::max(k, lo), hi);
  while (k < hi && ds.Depth(k) < z)
  {
    ++k;
  }
  while (k > lo && ds.Depth(k - 1) >= z)
  {
    --k;
  }
  return k;
}

// Largest k in [lo, hi] with depth(k) <= z (lo - 1 if none).
inline int64_t LastAtOrBefore(const DepthSampling& ds, double z, int64_t lo, int64_t hi)
{
  if (!(z < ds.Depth(hi)))
  {
    return z >= ds.Depth(hi) ? hi : lo - 1;
  }
  if (z < ds.Depth(lo))
  {
    return lo - 1;
  }
  int64_t k = static_cast<int64_t>(std::floor((z - ds.Begin) / ds.Step - 0.5));
  k = std::min(std::max(k, lo), hi);
  while (k > lo && ds.Depth(k) > z)
  {
    --k;
  }
  while (k < hi && ds.Depth(k + 1) <= z)
  {
    ++k;
  }
  return k;
}

struct BrickContext
{
  const TetMesh* Mesh;
  const View* V;
  const DepthSampling* DS;
  const double* ViewPts;
  int TX0, TY0, TW, TH; // tile rectangle
  int64_t C0, C1;       // sample range of the chunk
};

// Rasterizes one cell into ray segments of the brick.
void RasterizeCell(const BrickContext& ctx,
  const TetSetup& t,
  int x0,
  int y0,
  int x1,
  int y1,
  Scratch& scratch)
{
  const View& view = *ctx.V;
  const DepthSampling& ds = *ctx.DS;
  const bool ortho = view.Parallel();
  for (int py = y0; py <= y1; ++py)
  {
    const double b = view.RayB(py);
    for (int px = x0; px <= x1; ++px)
    {
      const uint32_t local = static_cast<uint32_t>((py - ctx.TY0) * ctx.TW + (px - ctx.TX0));
      const PixelState& ps = scratch.Pixels[local];
      if (ps.Done)
      {
        continue;
      }
      const double a = view.RayA(px);
      double zpLo = -Inf, zpHi = Inf, zsLo = -Inf, zsHi = Inf;
      bool possible = true;
      for (int f = 0; f < 4; ++f)
      {
        const double* n = t.N[f];
        double h0, h1;
        if (ortho)
        {
          h0 = n[0] * a + n[1] * b - t.D[f];
          h1 = n[2];
        }
        else
        {
          h0 = -t.D[f];
          h1 = n[0] * a + n[1] * b + n[2];
        }
        const double delta = t.Delta[f];
        if (h1 > 0)
        {
          const double inv = 1.0 / h1;
          zpLo = std::max(zpLo, (-delta - h0) * inv);
          zsLo = std::max(zsLo, (delta - h0) * inv);
        }
        else if (h1 < 0)
        {
          const double inv = 1.0 / h1;
          zpHi = std::min(zpHi, (-delta - h0) * inv);
          zsHi = std::min(zsHi, (delta - h0) * inv);
        }
        else if (h0 < -delta)
        {
          possible = false;
          break;
        }
        else if (h0 <= delta)
        {
          zsLo = Inf; // the ray grazes this face's plane: nothing is sure
        }
      }
      if (!possible || !(zpLo <= zpHi))
      {
        continue;
      }
      const int64_t lo = ctx.C0;
      const int64_t hi = std::min<int64_t>(ctx.C1, ps.KMax);
      if (lo > hi)
      {
        continue;
      }
      const int64_t kpLo = FirstAtOrAfter(ds, zpLo, lo, hi);
      const int64_t kpHi = LastAtOrBefore(ds, zpHi, lo, hi);
      if (kpLo > kpHi)
      {
        continue;
      }
      int64_t ksLo = 1, ksHi = 0;
      if (zsLo <= zsHi)
      {
        ksLo = FirstAtOrAfter(ds, zsLo, kpLo, kpHi);
        ksHi = LastAtOrBefore(ds, zsHi, kpLo, kpHi);
      }
      auto exact = [&](int64_t k)
      {
        ++scratch.Stats.ExactTests;
        const double z = ds.Depth(k);
        const double p[3] = { ortho ? a : a * z, ortho ? b : b * z, z };
        return t.ExactInside(p);
      };
      // Scalar along the ray, linear in the view depth.
      auto emit = [&](int64_t first, int64_t last)
      {
        double s0, slope;
        if (t.Constant)
        {
          s0 = t.Value;
          slope = 0;
        }
        else if (ortho)
        {
          const double base = t.SC + t.G[0] * a + t.G[1] * b;
          s0 = base + t.G[2] * ds.Depth(first);
          slope = t.G[2] * ds.Step;
        }
        else
        {
          const double g = t.G[0] * a + t.G[1] * b + t.G[2];
          s0 = t.SC + g * ds.Depth(first);
          slope = g * ds.Step;
        }
        scratch.Segments.push_back({ local,
          static_cast<int32_t>(first),
          static_cast<int32_t>(last),
          static_cast<float>(s0),
          static_cast<float>(slope) });
      };
      // Samples in [ksLo, ksHi] are surely inside; the others of [kpLo, kpHi] are decided one
      // by one. They need not form an interval: a ray (nearly) inside a face plane has sample
      // points that rounding puts on either side of it, so the cells sharing the face take
      // alternate samples (measured: perspective rays in planes through the eye).
      int64_t run = -1; // first sample of the run of inside samples being built
      auto decide = [&](int64_t k, bool inside)
      {
        if (inside && run < 0)
        {
          run = k;
        }
        else if (!inside && run >= 0)
        {
          emit(run, k - 1);
          run = -1;
        }
      };
      const bool sure = ksLo <= ksHi;
      const int64_t edge0 = sure ? ksLo - 1 : kpHi;
      for (int64_t k = kpLo; k <= edge0; ++k)
      {
        decide(k, exact(k));
      }
      if (sure)
      {
        decide(ksLo, true);
        for (int64_t k = ksHi + 1; k <= kpHi; ++k)
        {
          decide(k, exact(k));
        }
      }
      if (run >= 0)
      {
        emit(run, kpHi);
      }
    }
  }
}
} // namespace

void Sampler::Assess(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const Rect& region,
  const ParallelFor& pfor,
  AssessStats& stats)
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
  if (!view.IsValid() || mesh.NumberOfTets <= 0 || reg.Empty())
  {
    stats.CulledFrustum = mesh.NumberOfTets > 0 && view.IsValid() ? mesh.NumberOfTets : 0;
    stats.Invalid = view.IsValid() ? 0 : mesh.NumberOfTets;
    return;
  }
  if (!mesh.Points || !mesh.Tets || !mesh.Scalars || mesh.NumberOfPoints <= 0)
  {
    stats.Invalid = stats.BadIds = mesh.NumberOfTets;
    return;
  }

  // Points to view space.
  this->Points.resize(3 * static_cast<size_t>(mesh.NumberOfPoints));
  double* vp = this->Points.data();
  pfor(mesh.NumberOfPoints,
    4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        view.ToView(mesh.Points + 3 * i, vp + 3 * i);
      }
    });

  const int64_t block = 8192;
  const int64_t nblocks = (mesh.NumberOfTets + block - 1) / block;
  std::vector<std::vector<VisibleCell>> blockRecords(nblocks);
  std::vector<AssessStats> blockStats(nblocks);
  const bool ortho = view.Parallel();
  const double sx = view.ScaleXValue(), sy = view.ScaleYValue();
  const double nearZ = view.NearDepth(), farZ = view.FarDepth();

  pfor(nblocks,
    1,
    [&](int64_t bb, int64_t be)
    {
      for (int64_t blk = bb; blk < be; ++blk)
      {
        auto& recs = blockRecords[blk];
        AssessStats& st = blockStats[blk];
        const int64_t cb = blk * block, ce = std::min(mesh.NumberOfTets, cb + block);
        for (int64_t c = cb; c < ce; ++c)
        {
          const int64_t* ids = mesh.Tets + 4 * c;
          bool bad = false;
          for (int i = 0; i < 4; ++i)
          {
            bad = bad || ids[i] < 0 || ids[i] >= mesh.NumberOfPoints;
          }
          if (bad)
          {
            ++st.Invalid;
            ++st.BadIds;
            continue;
          }
          const double* v[4];
          bool finite = true;
          double smin = Inf, smax = -Inf;
          for (int i = 0; i < 4; ++i)
          {
            v[i] = vp + 3 * ids[i];
            finite =
              finite && std::isfinite(v[i][0]) && std::isfinite(v[i][1]) && std::isfinite(v[i][2]);
            if (!mesh.CellScalars)
            {
              const double s = mesh.Scalars[ids[i]];
              finite = finite && std::isfinite(s);
              smin = std::min(smin, s);
              smax = std::max(smax, s);
            }
          }
          if (mesh.CellScalars)
          {
            smin = smax = mesh.Scalars[c];
            finite = finite && std::isfinite(smin);
          }
          if (!finite)
          {
            ++st.Invalid;
            ++st.NonFinite;
            continue;
          }
          if (Orient3D(v[0], v[1], v[2], v[3]) == 0)
          {
            ++st.Invalid;
            ++st.Degenerate;
            continue;
          }
          // Frustum: all vertices beyond one plane.
          int outMask = 0x3f;
          double zlo = Inf, zhi = -Inf;
          for (int i = 0; i < 4; ++i)
          {
            const double x = v[i][0], y = v[i][1], z = v[i][2];
            const double ex = ortho ? sx : sx * z, ey = ortho ? sy : sy * z;
            int m = 0;
            m |= (x < -ex) ? 1 : 0;
            m |= (x > ex) ? 2 : 0;
            m |= (y < -ey) ? 4 : 0;
            m |= (y > ey) ? 8 : 0;
            m |= (z < nearZ) ? 16 : 0;
            m |= (z > farZ) ? 32 : 0;
            outMask &= m;
            zlo = std::min(zlo, z);
            zhi = std::max(zhi, z);
          }
          if (outMask)
          {
            ++st.CulledFrustum;
            continue;
          }
          // Screen bounds of the part in front of the near plane.
          double bx0 = Inf, bx1 = -Inf, by0 = Inf, by1 = -Inf;
          auto addPoint = [&](const double p[3])
          {
            const double X = view.ScreenX(p), Y = view.ScreenY(p);
            bx0 = std::min(bx0, X);
            bx1 = std::max(bx1, X);
            by0 = std::min(by0, Y);
            by1 = std::max(by1, Y);
          };
          for (int i = 0; i < 4; ++i)
          {
            if (ortho || v[i][2] >= nearZ)
            {
              addPoint(v[i]);
            }
          }
          if (!ortho)
          {
            for (int i = 0; i < 4; ++i)
            {
              for (int j = i + 1; j < 4; ++j)
              {
                const double zi = v[i][2] - nearZ, zj = v[j][2] - nearZ;
                if ((zi < 0) != (zj < 0))
                {
                  const double w = zi / (zi - zj);
                  const double p[3] = {
                    v[i][0] + w * (v[j][0] - v[i][0]), v[i][1] + w * (v[j][1] - v[i][1]), nearZ
                  };
                  addPoint(p);
                }
              }
            }
          }
          // Pixels whose centre (i + 0.5) may be covered, with a one-pixel safety margin
          // (the exact test decides at the border).
          const double fx0 = std::floor(bx0 - 0.5) - 1, fx1 = std::ceil(bx1 - 0.5) + 1;
          const double fy0 = std::floor(by0 - 0.5) - 1, fy1 = std::ceil(by1 - 0.5) + 1;
          const int X0 = static_cast<int>(std::max<double>(fx0, reg.X0));
          const int X1 = static_cast<int>(std::min<double>(fx1, reg.X1 - 1));
          const int Y0 = static_cast<int>(std::max<double>(fy0, reg.Y0));
          const int Y1 = static_cast<int>(std::min<double>(fy1, reg.Y1 - 1));
          if (!(X0 <= X1 && Y0 <= Y1))
          {
            ++st.CulledFrustum;
            continue;
          }
          if (!tf.AnyVisible(smin, smax))
          {
            ++st.CulledOpacity;
            continue;
          }
          zlo = std::max(zlo, nearZ);
          zhi = std::min(zhi, farZ);
          // Round outwards so that the float bounds still contain every sample of the cell.
          float flo = static_cast<float>(zlo), fhi = static_cast<float>(zhi);
          if (static_cast<double>(flo) > zlo)
          {
            flo = std::nextafter(flo, -std::numeric_limits<float>::infinity());
          }
          if (static_cast<double>(fhi) < zhi)
          {
            fhi = std::nextafter(fhi, std::numeric_limits<float>::infinity());
          }
          recs.push_back({ c, flo, fhi, X0, Y0, X1, Y1 });
        }
      }
    });

  size_t total = 0;
  for (int64_t b = 0; b < nblocks; ++b)
  {
    total += blockRecords[b].size();
    const AssessStats& s = blockStats[b];
    stats.CulledFrustum += s.CulledFrustum;
    stats.CulledOpacity += s.CulledOpacity;
    stats.Invalid += s.Invalid;
    stats.BadIds += s.BadIds;
    stats.NonFinite += s.NonFinite;
    stats.Degenerate += s.Degenerate;
  }
  this->Cells.reserve(total);
  for (auto& r : blockRecords)
  {
    this->Cells.insert(this->Cells.end(), r.begin(), r.end());
  }
  stats.Visible = static_cast<int64_t>(this->Cells.size());
  double zmin = Inf, zmax = -Inf;
  for (const auto& r : this->Cells)
  {
    zmin = std::min<double>(zmin, r.ZMin);
    zmax = std::max<double>(zmax, r.ZMax);
  }
  if (!this->Cells.empty())
  {
    this->ZMin = zmin;
    this->ZMax = zmax;
  }
}

bool Sampler::Sample(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const DepthSampling& depth,
  const SamplerOptions& options,
  const ParallelFor& pfor,
  PartialImage& out,
  SampleStats& stats,
  std::string& error)
{
  stats = SampleStats();
  out.Clear(view.Width(), view.Height());
  const Rect reg = this->Region;
  const int T = TileEdge(options.TileSize);
  const std::vector<uint8_t>* cellMask = options.CellMask;
  if (cellMask && cellMask->size() != this->Cells.size())
  {
    error = "the cell mask has " + std::to_string(cellMask->size()) + " entries for " +
      std::to_string(this->Cells.size()) + " visible cells";
    return false;
  }
  const TileGrid blocks = MakeTileGrid(view.Width(), view.Height(), T);
  const std::vector<uint8_t>* tileMask = options.TileMask;
  if (tileMask &&
    (tileMask->size() != static_cast<size_t>(blocks.Count()) || reg.X0 % T != 0 || reg.Y0 % T != 0))
  {
    error = "the tile mask has " + std::to_string(tileMask->size()) + " entries for " +
      std::to_string(blocks.Count()) + " image blocks of " + std::to_string(T) +
      " pixels, or the assessed region does not start on a block corner";
    return false;
  }
  if (this->Cells.empty() || depth.Count <= 0 || !(depth.Step > 0) || reg.Empty() ||
    !view.IsValid())
  {
    return true;
  }
  const int K = std::max(1, options.ChunkDepth);
  const int tilesX = (reg.X1 - reg.X0 + T - 1) / T;
  const int tilesY = (reg.Y1 - reg.Y0 + T - 1) / T;
  const int64_t chunks = (depth.Count + K - 1) / K;
  const int64_t nbins = static_cast<int64_t>(tilesX) * tilesY * chunks;
  const int64_t nrec = static_cast<int64_t>(this->Cells.size());
  auto binIndex = [&](int tx, int ty, int64_t c)
  { return (static_cast<int64_t>(ty) * tilesX + tx) * chunks + c; };

  // --- Binning, parallel over cells: every (tile, depth chunk) brick lists its cells.
  std::vector<int64_t> offsets;
  std::vector<uint32_t> entries;
  ParallelGroupBy<uint32_t>(
    pfor,
    nrec,
    4096,
    nbins,
    [&](int64_t i, const auto& add)
    {
      const VisibleCell& r = this->Cells[i];
      if (cellMask && !(*cellMask)[i])
      {
        return;
      }
      const int64_t k0 = depth.FirstAtOrAfter(r.ZMin);
      const int64_t k1 = depth.LastAtOrBefore(r.ZMax);
      if (k1 < k0)
      {
        return;
      }
      for (int ty = (r.Y0 - reg.Y0) / T; ty <= (r.Y1 - reg.Y0) / T; ++ty)
      {
        for (int tx = (r.X0 - reg.X0) / T; tx <= (r.X1 - reg.X0) / T; ++tx)
        {
          for (int64_t c = k0 / K; c <= k1 / K; ++c)
          {
            add(binIndex(tx, ty, c), static_cast<uint32_t>(i));
          }
        }
      }
    },
    offsets,
    entries);

  // --- Sampling and partial compositing, parallel over tiles.
  const int64_t ntiles = static_cast<int64_t>(tilesX) * tilesY;
  std::vector<std::vector<TilePartial>> tileOut(ntiles);
  std::unique_ptr<std::atomic<uint8_t>[]> cellTouched(new std::atomic<uint8_t>[nrec]);
  for (int64_t i = 0; i < nrec; ++i)
  {
    cellTouched[i].store(0, std::memory_order_relaxed);
  }
  ScratchPool pool;
  const float termination = options.TerminationOpacity;
  const double* viewPts = this->Points.data();

  pfor(ntiles,
    1,
    [&](int64_t tb, int64_t te)
    {
      Scratch* scratch = pool.Get();
      for (int64_t tile = tb; tile < te; ++tile)
      {
        const int tx = static_cast<int>(tile % tilesX), ty = static_cast<int>(tile / tilesX);
        if (tileMask)
        {
          // The mask is over the image's blocks; this tile is block (bx, by).
          const int bx = (reg.X0 + tx * T) / T, by = (reg.Y0 + ty * T) / T;
          if (!(*tileMask)[static_cast<size_t>(by) * blocks.NX + bx])
          {
            continue;
          }
        }
        const int64_t firstBin = binIndex(tx, ty, 0);
        if (offsets[firstBin] == offsets[firstBin + chunks])
        {
          continue; // no cell touches this tile
        }
        BrickContext ctx;
        ctx.Mesh = &mesh;
        ctx.V = &view;
        ctx.DS = &depth;
        ctx.ViewPts = viewPts;
        ctx.TX0 = reg.X0 + tx * T;
        ctx.TY0 = reg.Y0 + ty * T;
        ctx.TW = std::min(T, reg.X1 - ctx.TX0);
        ctx.TH = std::min(T, reg.Y1 - ctx.TY0);
        const int npix = ctx.TW * ctx.TH;
        scratch->Pixels.resize(npix);
        int doneCount = 0;
        for (int j = 0; j < ctx.TH; ++j)
        {
          for (int i = 0; i < ctx.TW; ++i)
          {
            PixelState& ps = scratch->Pixels[j * ctx.TW + i];
            const int px = ctx.TX0 + i, py = ctx.TY0 + j;
            ps.Open = Partial();
            ps.HasOpen = false;
            ps.Alpha = 0.f;
            ps.Done = false;
            ps.Length = static_cast<float>(view.LengthPerDepth(px, py) * depth.Step);
            ps.KMax = depth.Count - 1;
            if (options.DepthLimit)
            {
              const float lim = options.DepthLimit[static_cast<size_t>(py) * view.Width() + px];
              ps.KMax = static_cast<int32_t>(depth.LastAtOrBefore(lim));
              if (ps.KMax < 0)
              {
                ps.Done = true;
                ++doneCount;
              }
            }
          }
        }
        auto& outList = tileOut[tile];
        auto closeOpen = [&](PixelState& ps, uint32_t local)
        {
          if (ps.HasOpen)
          {
            if (ps.Open.A > 0.f)
            {
              const uint32_t gp = static_cast<uint32_t>(
                (ctx.TY0 + local / ctx.TW) * view.Width() + ctx.TX0 + local % ctx.TW);
              outList.push_back({ gp, ps.Open });
              ps.Alpha += (1.f - ps.Alpha) * ps.Open.A;
            }
            ps.HasOpen = false;
          }
        };
        for (int64_t c = 0; c < chunks && doneCount < npix; ++c)
        {
          const int64_t bin = firstBin + c;
          if (offsets[bin] == offsets[bin + 1])
          {
            continue;
          }
          ctx.C0 = c * K;
          ctx.C1 = std::min<int64_t>(depth.Count - 1, ctx.C0 + K - 1);
          scratch->Segments.clear();
          for (int64_t e = offsets[bin]; e < offsets[bin + 1]; ++e)
          {
            const VisibleCell& r = this->Cells[entries[e]];
            TetSetup setup;
            if (!setup.Init(mesh, viewPts, r.Id))
            {
              continue;
            }
            const size_t before = scratch->Segments.size();
            RasterizeCell(ctx,
              setup,
              std::max(r.X0, ctx.TX0),
              std::max(r.Y0, ctx.TY0),
              std::min(r.X1, ctx.TX0 + ctx.TW - 1),
              std::min(r.Y1, ctx.TY0 + ctx.TH - 1),
              *scratch);
            if (scratch->Segments.size() > before)
            {
              cellTouched[entries[e]].store(1, std::memory_order_relaxed);
            }
          }
          auto& segs = scratch->Segments;
          scratch->Stats.Segments += static_cast<int64_t>(segs.size());
          // Order the segments by pixel (counting sort), then by depth within a pixel.
          GroupBy<Segment>(
            npix,
            [&](const auto& add)
            {
              for (const Segment& s : segs)
              {
                add(s.Pixel, s);
              }
            },
            scratch->Offsets,
            scratch->Sorted,
            scratch->Cursor);
          for (int p = 0; p < npix; ++p)
          {
            const int64_t b = scratch->Offsets[p];
            const int64_t e = scratch->Offsets[p + 1];
            if (b == e)
            {
              continue;
            }
            Segment* list = scratch->Sorted.data() + b;
            const int32_t n = static_cast<int32_t>(e - b);
            for (int32_t i = 1; i < n; ++i)
            {
              const Segment s = list[i];
              int32_t j = i - 1;
              while (j >= 0 && list[j].First > s.First)
              {
                list[j + 1] = list[j];
                --j;
              }
              list[j + 1] = s;
            }
            PixelState& ps = scratch->Pixels[p];
            if (ps.Done)
            {
              continue;
            }
            const float len = ps.Length;
            for (int32_t i = 0; i < n && !ps.Done; ++i)
            {
              const Segment& s = list[i];
              if (!(ps.HasOpen && s.First == ps.Open.Last + 1))
              {
                closeOpen(ps, static_cast<uint32_t>(p));
                ps.Open = Partial();
                ps.Open.First = s.First;
                ps.HasOpen = true;
              }
              Partial& P = ps.Open;
              for (int32_t k = s.First; k <= s.Last; ++k)
              {
                const float sv = s.Value + s.Slope * static_cast<float>(k - s.First);
                float r, g, bb, tau;
                tf.Lookup(sv, r, g, bb, tau);
                const float alpha = 1.f - std::exp(-tau * len);
                AddSample(P, r, g, bb, alpha);
                P.Last = k;
                ++scratch->Stats.Samples;
                if (ps.Alpha + (1.f - ps.Alpha) * P.A >= termination)
                {
                  ps.Done = true;
                  ++doneCount;
                  ++scratch->Stats.TerminatedRays;
                  break;
                }
              }
            }
          }
        }
        for (int p = 0; p < npix; ++p)
        {
          closeOpen(scratch->Pixels[p], static_cast<uint32_t>(p));
        }
      }
      pool.Put(scratch);
    });

  // --- Gather the partials per pixel (a tile lists a pixel's partials in depth order).
  std::vector<int64_t> cursor;
  GroupBy<Partial>(
    static_cast<int64_t>(view.Width()) * view.Height(),
    [&](const auto& add)
    {
      for (const auto& list : tileOut)
      {
        for (const TilePartial& tp : list)
        {
          add(tp.Pixel, tp.P);
        }
      }
    },
    out.Offsets,
    out.Partials,
    cursor);

  for (const auto& s : pool.All)
  {
    stats.Samples += s->Stats.Samples;
    stats.Segments += s->Stats.Segments;
    stats.Partials += s->Stats.Partials;
    stats.ExactTests += s->Stats.ExactTests;
    stats.TerminatedRays += s->Stats.TerminatedRays;
    stats.PeakSampleBytes += s->Bytes();
  }
  stats.Partials = static_cast<int64_t>(out.Partials.size());
  for (int64_t i = 0; i < nrec; ++i)
  {
    stats.CellsSampled += cellTouched[i].load(std::memory_order_relaxed);
  }
  return true;
}

} // namespace hvr
