// Sampler::Sample: binning the visible cells to screen tiles, and sampling each tile front to
// back (see HvrSampler.h). Assess() is in HvrAssess.cxx, the per-cell rasterizer in
// HvrRasterize.cxx, the per-segment sample kernel in HvrSampleKernel.cxx.
#include "HvrSampler.h"

#include "HvrExactKernel.h"
#include "HvrGroup.h"
#include "HvrRasterize.h"
#include "HvrSampleKernel.h"
#include "HvrTetGeometry.h"
#include "HvrTiles.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>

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
/// Bins of depth chunks per tile at most: the chunk grows with the samples per ray beyond
/// ChunkDepth x MaxChunks (a chunk only sets how often a tile checks for opaque rays and how
/// finely cells are ordered front to back; the segments' storage does not depend on it).
constexpr int64_t MaxChunks = 64;

/// Waves of tiles between two progress reports (and abort checks).
constexpr int64_t ProgressWaves = 16;

struct TilePartial
{
  uint32_t Pixel; // global pixel index
  Partial P;
};

// One thread's storage for a tile at a time, kept from frame to frame; Seg is the segment of
// the integration mode (Segment: sampled, ExactSegment: exact).
template<class Seg>
struct Scratch
{
  std::vector<Seg> Batch, Pending, Sorted;
  std::vector<int64_t> Offsets, Cursor;
  std::vector<RayState> Pixels;
  std::vector<int32_t> LastSample;
  std::vector<float> LastDepth; // exact mode: the view depth beyond which a ray takes nothing
  std::vector<Partial> Closed;
  std::vector<uint32_t> Order;
  std::vector<int32_t> Waiting; // per pixel: how many of its segments came from Pending
  SampleStats Stats;
  int64_t Bytes() const
  {
    return static_cast<int64_t>(
      (this->Batch.capacity() + this->Pending.capacity() + this->Sorted.capacity()) * sizeof(Seg) +
      this->LastDepth.capacity() * sizeof(float) +
      (this->Offsets.capacity() + this->Cursor.capacity()) * sizeof(int64_t) +
      this->Pixels.capacity() * sizeof(RayState) + this->Closed.capacity() * sizeof(Partial) +
      this->LastSample.capacity() * sizeof(int32_t) +
      (this->Order.capacity() + this->Waiting.capacity()) * sizeof(uint32_t));
  }
};

template<class Seg>
class ScratchPool
{
public:
  Scratch<Seg>* Get()
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    if (this->Free.empty())
    {
      this->All.emplace_back(new Scratch<Seg>);
      return this->All.back().get();
    }
    Scratch<Seg>* s = this->Free.back();
    this->Free.pop_back();
    return s;
  }
  void Put(Scratch<Seg>* s)
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Free.push_back(s);
  }
  std::vector<std::unique_ptr<Scratch<Seg>>> All;

private:
  std::mutex Mutex;
  std::vector<Scratch<Seg>*> Free;
};

// The two integration modes of the tile loop.
struct SampledMode
{
  using Seg = Segment;
  static bool Before(const Segment& x, const Segment& y) { return x.First < y.First; }
};
struct ExactMode
{
  using Seg = ExactSegment;
  static bool Before(const ExactSegment& x, const ExactSegment& y) { return x.ZIn < y.ZIn; }
};

} // namespace

// The inputs of one Sample() call, shared by its steps and the tile loop.
struct Sampler::Job
{
  const TetMesh* Mesh;
  const View* V;
  const TransferFunction* TF;
  const DepthSampling* Depth;
  const SamplerOptions* Options;
  const ParallelFor* For;
  const std::vector<VisibleCell>* Cells;
  const double* ViewPoints;
  Rect Region;
  int T;          // tile edge
  int64_t K;      // samples per chunk
  int64_t Chunks; // chunks per tile
  int TilesX, TilesY;
  TileGrid Blocks; // the image's blocks (for the tile mask)
  int64_t Tiles() const { return static_cast<int64_t>(this->TilesX) * this->TilesY; }
};

struct Sampler::Buffers
{
  std::vector<int64_t> BinOffsets;
  std::vector<uint32_t> BinCells;
  std::vector<std::vector<TilePartial>> TileOut;
  std::unique_ptr<std::atomic<uint8_t>[]> Touched;
  size_t TouchedSize = 0;
  std::vector<int64_t> Cursor;
  std::vector<double> RayA, RayB; // View::RayA of every column, RayB of every row
  ScratchPool<Segment> SampledPool;
  ScratchPool<ExactSegment> ExactPool;
  template<class Mode>
  ScratchPool<typename Mode::Seg>& Pool();
};

Sampler::Sampler()
  : Kept(new Buffers)
{
}

Sampler::~Sampler()
{
  delete this->Kept;
}

template<>
ScratchPool<Segment>& Sampler::Buffers::Pool<SampledMode>()
{
  return this->SampledPool;
}
template<>
ScratchPool<ExactSegment>& Sampler::Buffers::Pool<ExactMode>()
{
  return this->ExactPool;
}

int64_t Sampler::RetainedBytes() const
{
  const Buffers& k = *this->Kept;
  int64_t bytes = static_cast<int64_t>(this->Cells.capacity() * sizeof(VisibleCell) +
    this->Points.capacity() * sizeof(double) + this->Info.capacity() * sizeof(PointInfo) +
    this->Verdict.capacity() + k.BinOffsets.capacity() * sizeof(int64_t) +
    k.BinCells.capacity() * sizeof(uint32_t) + k.TouchedSize);
  for (const auto& t : k.TileOut)
  {
    bytes += static_cast<int64_t>(t.capacity() * sizeof(TilePartial));
  }
  for (const auto& s : k.SampledPool.All)
  {
    bytes += s->Bytes();
  }
  for (const auto& s : k.ExactPool.All)
  {
    bytes += s->Bytes();
  }
  return bytes;
}

namespace
{
// Sets up the tile's pixels; returns the number of pixels with nothing to sample.
template<class Mode>
int BeginTile(const Sampler::Job& job, const RasterTile& tile, Scratch<typename Mode::Seg>& s)
{
  constexpr bool exact = std::is_same<Mode, ExactMode>::value;
  const View& view = *job.V;
  const DepthSampling& depth = *job.Depth;
  const int npix = tile.W * tile.H;
  s.Pixels.resize(npix);
  s.LastSample.assign(npix + RasterPadding, -1);
  if (exact)
  {
    s.LastDepth.assign(npix, std::numeric_limits<float>::infinity());
  }
  int done = 0;
  for (int j = 0; j < tile.H; ++j)
  {
    for (int i = 0; i < tile.W; ++i)
    {
      const int l = j * tile.W + i;
      RayState& ps = s.Pixels[l];
      const int px = tile.X0 + i, py = tile.Y0 + j;
      ps = RayState();
      ps.Samples = depth.Count;
      ps.Length = static_cast<float>(view.LengthPerDepth(px, py) * (exact ? 1.0 : depth.Step));
      ps.Exact = exact;
      ps.DepthBegin = depth.Begin;
      ps.DepthScale = 1.0 / (depth.Step * depth.Count);
      int32_t last = depth.Count - 1;
      if (job.Options->DepthLimit)
      {
        const float lim = job.Options->DepthLimit[static_cast<size_t>(py) * view.Width() + px];
        if (exact)
        {
          s.LastDepth[l] = lim;
        }
        // Exact: no depth of the frame before the limit, i.e. no sample slab starting before it.
        last = static_cast<int32_t>(
          exact ? depth.LastAtOrBefore(lim + 0.5 * depth.Step) : depth.LastAtOrBefore(lim));
        if (last < 0)
        {
          ps.Done = true;
          ++done;
        }
      }
      s.LastSample[l] = last;
    }
  }
  return done;
}

// Removes the segments from `begin` on whose attenuation is zero all along (the test of
// IntegrateRay, on the same values): they would only extend a ray's open partial, which then
// ends before them and another opens after (more partials, the same picture to float
// rounding). Measured on Enzo 1M at zoom-out, 1024x1024: 57M segments, 31M of them
// transparent, every one stored, grouped, sorted and visited before.
void DropTransparent(const TransferFunction& tf, size_t begin, std::vector<ExactSegment>& batch)
{
  size_t kept = begin;
  for (size_t i = begin; i < batch.size(); ++i)
  {
    const ExactSegment& g = batch[i];
    const double s0 = g.Value,
                 sEnd = s0 + static_cast<double>(g.Slope) * (static_cast<double>(g.ZOut) - g.ZIn);
    const int k0 = tf.ModelInterval(s0), k1 = tf.ModelInterval(sEnd);
    if (!tf.ModelTransparent(std::min(k0, k1), std::max(k0, k1)))
    {
      batch[kept++] = g;
    }
  }
  batch.resize(kept);
}

// False if no segment of the cell can be transparent: no transparent interval of the model
// within one interval of the cell's scalar range (a margin for the rounding of the segments'
// scalars; a transparent segment kept is harmless, IntegrateRay skips it).
bool MayBeTransparent(const TransferFunction& tf, const TetMesh& mesh, int64_t tet)
{
  float lo, hi;
  if (mesh.CellScalars)
  {
    lo = hi = mesh.Scalars[tet];
  }
  else
  {
    lo = hi = mesh.Scalars[mesh.PointId(tet, 0)];
    for (int k = 1; k < 4; ++k)
    {
      const float v = mesh.Scalars[mesh.PointId(tet, k)];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return tf.ModelAnyTransparent(tf.ModelInterval(lo) - 1, tf.ModelInterval(hi) + 1);
}

// Rasterizes the cells of one bin (tile, chunk) into s.Batch, nearest first: a pixel's
// segments then come nearly in depth order, and ordering them is nearly free (measured at
// zoom-in on the 1M-cell scene: the per-pixel insertion sort took 14% of a frame unsorted).
template<class Mode>
void RasterizeBin(const Sampler::Job& job,
  const RasterTile& tile,
  const uint32_t* bin,
  int64_t n,
  std::atomic<uint8_t>* touched,
  Scratch<typename Mode::Seg>& s)
{
  const std::vector<VisibleCell>& all = *job.Cells;
  s.Order.assign(bin, bin + n);
  std::sort(s.Order.begin(),
    s.Order.end(),
    [&](uint32_t x, uint32_t y) { return all[x].ZMin < all[y].ZMin; });
  const uint32_t* cells = s.Order.data();
  for (int64_t e = 0; e < n; ++e)
  {
    const VisibleCell& r = all[cells[e]];
    TetSetup setup;
    if (!setup.Init(*job.Mesh, job.ViewPoints, r.Tet(), r.Orientation()))
    {
      continue;
    }
    RasterCell rc;
    rc.X0 = std::max<int>(r.X0, tile.X0);
    rc.Y0 = std::max<int>(r.Y0, tile.Y0);
    rc.X1 = std::min<int>(r.X1, tile.X0 + tile.W - 1);
    rc.Y1 = std::min<int>(r.Y1, tile.Y0 + tile.H - 1);
    rc.K0 = job.Depth->FirstAtOrAfter(r.ZMin);
    rc.K1 = job.Depth->LastAtOrBefore(r.ZMax);
    const size_t before = s.Batch.size();
    if constexpr (std::is_same<Mode, ExactMode>::value)
    {
      RasterizeCellExact(*job.V, *job.Depth, setup, rc, tile, s.LastDepth.data(), s.Batch);
    }
    else
    {
      RasterizeCell(*job.V, *job.Depth, setup, rc, tile, s.Batch, s.Stats.ExactTests);
    }
    if (s.Batch.size() > before)
    {
      touched[cells[e]].store(1, std::memory_order_relaxed);
    }
    if constexpr (std::is_same<Mode, ExactMode>::value)
    {
      if (MayBeTransparent(*job.TF, *job.Mesh, r.Tet()))
      {
        DropTransparent(*job.TF, before, s.Batch);
      }
    }
  }
}

// Closes the open partial of pixel `local` and moves its closed partials to `out`.
template<class Seg>
void ClosePixel(const RasterTile& tile,
  int width,
  uint32_t local,
  Scratch<Seg>& s,
  std::vector<TilePartial>& out,
  bool close)
{
  if (close)
  {
    CloseRay(s.Pixels[local], s.Closed);
  }
  const uint32_t gp = static_cast<uint32_t>((tile.Y0 + static_cast<int>(local) / tile.W) * width +
    tile.X0 + static_cast<int>(local) % tile.W);
  for (const Partial& p : s.Closed)
  {
    out.push_back({ gp, p });
  }
  s.Closed.clear();
}

// Samples the segments of s.Pending and s.Batch that start at or before sample `until`, in
// depth order per pixel; the others stay in s.Pending. Returns the pixels that became opaque.
template<class Mode>
int CompositeUntil(const Sampler::Job& job,
  const RasterTile& tile,
  int64_t until,
  Scratch<typename Mode::Seg>& s,
  std::vector<TilePartial>& out)
{
  using Seg = typename Mode::Seg;
  const int npix = tile.W * tile.H;
  GroupBy<Seg>(
    npix,
    [&](const auto& add)
    {
      for (const Seg& g : s.Pending)
      {
        add(g.Pixel, g);
      }
      for (const Seg& g : s.Batch)
      {
        add(g.Pixel, g);
      }
    },
    s.Offsets,
    s.Sorted,
    s.Cursor);
  s.Waiting.assign(npix, 0);
  for (const Seg& g : s.Pending)
  {
    ++s.Waiting[g.Pixel];
  }
  s.Pending.clear();
  int done = 0;
  const float stop = job.Options->TerminationOpacity;
  for (int p = 0; p < npix; ++p)
  {
    Seg* list = s.Sorted.data() + s.Offsets[p];
    const int32_t n = static_cast<int32_t>(s.Offsets[p + 1] - s.Offsets[p]);
    RayState& ray = s.Pixels[p];
    if (n == 0 || ray.Done)
    {
      continue;
    }
    // The waiting segments come first and are sorted already; sort the new ones (nearly
    // in order: their cells were rasterized nearest first) and merge the two runs.
    const int32_t waiting = s.Waiting[p];
    auto byFirst = [](const Seg& x, const Seg& y) { return Mode::Before(x, y); };
    if (n - waiting > 16)
    {
      std::sort(list + waiting, list + n, byFirst);
    }
    else
    {
      for (int32_t i = waiting + 1; i < n; ++i)
      {
        const Seg g = list[i];
        int32_t j = i - 1;
        while (j >= waiting && Mode::Before(g, list[j]))
        {
          list[j + 1] = list[j];
          --j;
        }
        list[j + 1] = g;
      }
    }
    if (waiting > 0 && waiting < n && Mode::Before(list[waiting], list[waiting - 1]))
    {
      std::inplace_merge(list, list + waiting, list + n, byFirst);
    }
    int32_t ready = 0;
    while (ready < n && list[ready].First <= until)
    {
      ++ready;
    }
    if constexpr (std::is_same<Mode, ExactMode>::value)
    {
      s.Stats.Pieces += IntegrateRay(*job.TF, list, ready, stop, ray, s.Closed);
    }
    else
    {
      s.Stats.Samples += SampleRay(*job.TF, list, ready, stop, ray, s.Closed);
    }
    if (!s.Closed.empty())
    {
      ClosePixel(tile, job.V->Width(), static_cast<uint32_t>(p), s, out, false);
    }
    if (ray.Done)
    {
      s.LastSample[p] = -1;
      ++done;
      ++s.Stats.TerminatedRays;
    }
    else
    {
      s.Pending.insert(s.Pending.end(), list + ready, list + n);
    }
  }
  return done;
}

// Samples one tile: its chunks front to back, each chunk's cells rasterized once.
template<class Mode>
void SampleTile(const Sampler::Job& job,
  int64_t tileIndex,
  const Sampler::Buffers& bins,
  std::atomic<uint8_t>* touched,
  Scratch<typename Mode::Seg>& s,
  std::vector<TilePartial>& out)
{
  const int tx = static_cast<int>(tileIndex % job.TilesX);
  const int ty = static_cast<int>(tileIndex / job.TilesX);
  RasterTile tile;
  tile.X0 = job.Region.X0 + tx * job.T;
  tile.Y0 = job.Region.Y0 + ty * job.T;
  tile.W = std::min(job.T, job.Region.X1 - tile.X0);
  tile.H = std::min(job.T, job.Region.Y1 - tile.Y0);
  const int npix = tile.W * tile.H;
  int done = BeginTile<Mode>(job, tile, s);
  tile.LastSample = s.LastSample.data();
  tile.RayA = bins.RayA.data();
  tile.RayB = bins.RayB.data();
  s.Pending.clear();
  const int64_t first = tileIndex * job.Chunks;
  const int64_t S = job.Depth->Count;
  for (int64_t c = 0; c < job.Chunks && done < npix; ++c)
  {
    const int64_t b = bins.BinOffsets[first + c], e = bins.BinOffsets[first + c + 1];
    s.Batch.clear();
    RasterizeBin<Mode>(job, tile, bins.BinCells.data() + b, e - b, touched, s);
    s.Stats.Segments += static_cast<int64_t>(s.Batch.size());
    if (s.Batch.empty() && s.Pending.empty())
    {
      continue;
    }
    const int64_t until = std::min(S - 1, (c + 1) * job.K - 1);
    done += CompositeUntil<Mode>(job, tile, until, s, out);
  }
  for (int p = 0; p < npix; ++p)
  {
    ClosePixel(tile, job.V->Width(), static_cast<uint32_t>(p), s, out, true);
  }
}
} // namespace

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
  Job job;
  job.T = TileEdge(options.TileSize);
  job.Blocks = MakeTileGrid(view.Width(), view.Height(), job.T);
  if (options.CellMask && options.CellMask->size() != this->Cells.size())
  {
    error = "the cell mask has " + std::to_string(options.CellMask->size()) + " entries for " +
      std::to_string(this->Cells.size()) + " visible cells";
    return false;
  }
  if (options.TileMask &&
    (options.TileMask->size() != static_cast<size_t>(job.Blocks.Count()) || reg.X0 % job.T != 0 ||
      reg.Y0 % job.T != 0))
  {
    error = "the tile mask has " + std::to_string(options.TileMask->size()) + " entries for " +
      std::to_string(job.Blocks.Count()) + " image blocks of " + std::to_string(job.T) +
      " pixels, or the assessed region does not start on a block corner";
    return false;
  }
  if (depth.Count > MaxSamplesPerRay)
  {
    error = "at most " + std::to_string(MaxSamplesPerRay) + " samples per ray, not " +
      std::to_string(depth.Count);
    return false;
  }
  if (this->Cells.empty() || depth.Count <= 0 || !(depth.Step > 0) || reg.Empty() ||
    !view.IsValid())
  {
    return true;
  }
  job.Mesh = &mesh;
  job.V = &view;
  job.TF = &tf;
  job.Depth = &depth;
  job.Options = &options;
  job.For = &pfor;
  job.Cells = &this->Cells;
  job.ViewPoints = this->Points.data();
  job.Region = reg;
  job.K =
    std::max<int64_t>(std::max(1, options.ChunkDepth), (depth.Count + MaxChunks - 1) / MaxChunks);
  job.Chunks = (depth.Count + job.K - 1) / job.K;
  job.TilesX = (reg.X1 - reg.X0 + job.T - 1) / job.T;
  job.TilesY = (reg.Y1 - reg.Y0 + job.T - 1) / job.T;
  Buffers& k = *this->Kept;
  k.RayA.resize(view.Width() + RasterPadding);
  k.RayB.resize(view.Height());
  for (int x = 0; x < view.Width() + RasterPadding; ++x)
  {
    k.RayA[x] = view.RayA(std::min(x, view.Width() - 1));
  }
  for (int y = 0; y < view.Height(); ++y)
  {
    k.RayB[y] = view.RayB(y);
  }
  this->BinCells(job);
  this->SampleTiles(job, stats);
  this->GatherPartials(job, out, stats);
  return true;
}

void Sampler::BinCells(const Job& job)
{
  // Parallel over cells: every tile lists its cells by the depth chunk of their nearest
  // sample.
  Buffers& k = *this->Kept;
  const Rect reg = job.Region;
  const int T = job.T;
  const DepthSampling& depth = *job.Depth;
  const std::vector<uint8_t>* cellMask = job.Options->CellMask;
  const bool exact = job.Options->Integration == Integration::Exact;
  ParallelGroupBy<uint32_t>(
    *job.For,
    static_cast<int64_t>(this->Cells.size()),
    4096,
    job.Tiles() * job.Chunks,
    [&](int64_t i, const auto& add)
    {
      const VisibleCell& r = this->Cells[i];
      if (cellMask && !(*cellMask)[i])
      {
        return;
      }
      // Sampled: the chunk of the cell's first sample (a cell between two samples has none).
      // Exact: of the slab its depth range starts in (every cell has pieces to integrate,
      // however thin).
      int64_t k0 = 0;
      if (exact)
      {
        const double end = depth.Begin + depth.Step * depth.Count;
        if (!(r.ZMax >= depth.Begin && r.ZMin <= end))
        {
          return;
        }
        const double slab = std::floor((r.ZMin - depth.Begin) / depth.Step);
        k0 = static_cast<int64_t>(std::min<double>(std::max(slab, 0.0), depth.Count - 1));
      }
      else
      {
        k0 = depth.FirstAtOrAfter(r.ZMin);
        if (depth.LastAtOrBefore(r.ZMax) < k0)
        {
          return;
        }
      }
      for (int ty = (r.Y0 - reg.Y0) / T; ty <= (r.Y1 - reg.Y0) / T; ++ty)
      {
        for (int tx = (r.X0 - reg.X0) / T; tx <= (r.X1 - reg.X0) / T; ++tx)
        {
          add((static_cast<int64_t>(ty) * job.TilesX + tx) * job.Chunks + k0 / job.K,
            static_cast<uint32_t>(i));
        }
      }
    },
    k.BinOffsets,
    k.BinCells);
}

void Sampler::SampleTiles(const Job& job, SampleStats& stats)
{
  // Parallel over tiles, in waves: between waves the calling thread reports progress (and
  // may be told to stop).
  Buffers& k = *this->Kept;
  const int64_t ntiles = job.Tiles();
  const int64_t nrec = static_cast<int64_t>(this->Cells.size());
  k.TileOut.resize(static_cast<size_t>(ntiles));
  for (auto& list : k.TileOut)
  {
    list.clear();
  }
  if (k.TouchedSize < static_cast<size_t>(nrec))
  {
    k.Touched.reset(new std::atomic<uint8_t>[nrec]);
    k.TouchedSize = static_cast<size_t>(nrec);
  }
  std::atomic<uint8_t>* touched = k.Touched.get();
  (*job.For)(nrec,
    65536,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        touched[i].store(0, std::memory_order_relaxed);
      }
    });
  if (job.Options->Integration == Integration::Exact)
  {
    this->SampleTilesIn<ExactMode>(job, touched, stats);
  }
  else
  {
    this->SampleTilesIn<SampledMode>(job, touched, stats);
  }
  for (int64_t i = 0; i < nrec; ++i)
  {
    stats.CellsSampled += touched[i].load(std::memory_order_relaxed);
  }
}

template<class Mode>
void Sampler::SampleTilesIn(const Job& job, std::atomic<uint8_t>* touched, SampleStats& stats)
{
  Buffers& k = *this->Kept;
  auto& pool = k.template Pool<Mode>();
  for (const auto& s : pool.All)
  {
    s->Stats = SampleStats();
  }
  const int64_t ntiles = job.Tiles();
  const std::vector<uint8_t>* tileMask = job.Options->TileMask;
  auto sampleRange = [&](int64_t tb, int64_t te)
  {
    auto* scratch = pool.Get();
    for (int64_t tile = tb; tile < te; ++tile)
    {
      const int64_t firstBin = tile * job.Chunks;
      if (k.BinOffsets[firstBin] == k.BinOffsets[firstBin + job.Chunks])
      {
        continue; // no cell touches this tile
      }
      // The mask is over the image's blocks; this tile is block (bx, by).
      const int bx = (job.Region.X0 + static_cast<int>(tile % job.TilesX) * job.T) / job.T;
      const int by = (job.Region.Y0 + static_cast<int>(tile / job.TilesX) * job.T) / job.T;
      if (tileMask && !(*tileMask)[static_cast<size_t>(by) * job.Blocks.NX + bx])
      {
        continue;
      }
      SampleTile<Mode>(job, tile, k, touched, *scratch, k.TileOut[tile]);
    }
    pool.Put(scratch);
  };
  const std::function<bool(double)>* progress = job.Options->Progress;
  const int64_t waves = progress ? std::min<int64_t>(ProgressWaves, ntiles) : 1;
  for (int64_t w = 0; w < waves; ++w)
  {
    const int64_t tb = ntiles * w / waves, te = ntiles * (w + 1) / waves;
    (*job.For)(te - tb, 1, [&](int64_t b, int64_t e) { sampleRange(tb + b, tb + e); });
    if (progress && !(*progress)(static_cast<double>(te) / ntiles) && te < ntiles)
    {
      stats.Aborted = true;
      break;
    }
  }
  for (const auto& s : pool.All)
  {
    stats.Samples += s->Stats.Samples;
    stats.Pieces += s->Stats.Pieces;
    stats.Segments += s->Stats.Segments;
    stats.ExactTests += s->Stats.ExactTests;
    stats.TerminatedRays += s->Stats.TerminatedRays;
    stats.PeakSampleBytes += s->Bytes();
  }
}

void Sampler::GatherPartials(const Job& job, PartialImage& out, SampleStats& stats)
{
  // A tile lists a pixel's partials in depth order.
  Buffers& k = *this->Kept;
  GroupBy<Partial>(
    static_cast<int64_t>(job.V->Width()) * job.V->Height(),
    [&](const auto& add)
    {
      for (const auto& list : k.TileOut)
      {
        for (const TilePartial& tp : list)
        {
          add(tp.Pixel, tp.P);
        }
      }
    },
    out.Offsets,
    out.Partials,
    k.Cursor);
  stats.Partials = static_cast<int64_t>(out.Partials.size());
}
} // namespace hvr
