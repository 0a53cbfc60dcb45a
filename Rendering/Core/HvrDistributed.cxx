#include "HvrDistributed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace hvr
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Times spent inside communicator calls (waiting and transfer), to separate busy time.
class TimedComm
{
public:
  explicit TimedComm(Communicator& c)
    : C(c)
  {
  }
  void AllReduce(double* v, int n, ReduceOp op)
  {
    const double t = Now();
    this->C.AllReduce(v, n, op);
    this->Seconds += Now() - t;
  }
  bool Exchange(const std::vector<Bytes>& out,
    std::vector<Bytes>& in,
    std::string& err,
    double& sent,
    double& received)
  {
    const double t = Now();
    const bool ok = this->C.Exchange(out, in, err);
    this->Seconds += Now() - t;
    for (int d = 0; d < static_cast<int>(out.size()); ++d)
    {
      sent += d == this->C.Rank() ? 0 : static_cast<double>(out[d].size());
    }
    for (int s = 0; s < static_cast<int>(in.size()); ++s)
    {
      received += s == this->C.Rank() ? 0 : static_cast<double>(in[s].size());
    }
    return ok;
  }
  void Gather(const Bytes& mine, std::vector<Bytes>& all, int root)
  {
    const double t = Now();
    this->C.Gather(mine, all, root);
    this->Seconds += Now() - t;
  }
  Communicator& C;
  double Seconds = 0;
};

// Automatic threshold from per-rank histograms of estimated samples per cell (bins by
// log2), minimising  max_i small_i + (sum_i large_i + Alpha * cells_i) / N.
constexpr int Bins = 64;
constexpr double Alpha = 64; // sample-equivalents per large cell: setup, transfer, partials
constexpr double ObjectOrderPreference = 1.15; // required predicted speed-up of the hybrid scheme

int Bin(double est)
{
  if (est < 1)
  {
    return 0;
  }
  return std::min(Bins - 1, static_cast<int>(std::floor(std::log2(est))));
}

double ChooseThreshold(const std::vector<std::vector<double>>& hist, int N)
{
  // Candidate c in [-1, Bins-1]: cells with Bin(est) > c are large (T = 2^(c+1) - 1);
  // c = Bins - 1: none is large.
  auto cost = [&](int c)
  {
    double worstSmall = 0, large = 0;
    for (const auto& h : hist)
    {
      double small = 0;
      for (int b = 0; b < Bins; ++b)
      {
        if (b <= c)
        {
          small += h[2 * b];
        }
        else
        {
          large += h[2 * b] + Alpha * h[2 * b + 1];
        }
      }
      worstSmall = std::max(worstSmall, small);
    }
    return worstSmall + large / N;
  };
  const double objectOrder = cost(Bins - 1);
  double best = objectOrder;
  int bestC = Bins - 1;
  for (int c = -1; c < Bins - 1; ++c)
  {
    const double v = cost(c);
    if (v < best)
    {
      best = v;
      bestC = c;
    }
  }
  // Prefer object order unless the hybrid scheme wins clearly: it pays for exchanges the
  // model does not see, and the estimates (bounding box x depth) are rough. Measured on the
  // 1M-cell scene, mid-zoom at 2 ranks: a predicted gain of a few percent turned into a loss.
  if (bestC == Bins - 1 || objectOrder <= ObjectOrderPreference * best)
  {
    return Inf;
  }
  return std::ldexp(1.0, bestC + 1) - 1.0;
}
} // namespace

const char* RankStats::PhaseName(int p)
{
  static const char* names[] = { "sc_processing",
    "exchange_lc",
    "lc_processing",
    "exchange_pc",
    "compositing",
    "collect",
    "other",
    "total" };
  return p >= 0 && p < PhaseCount ? names[p] : "?";
}

bool RenderDistributed(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const DistributedOptions& dopt,
  Communicator& comm,
  const ParallelFor& pfor,
  DistributedResult& R)
{
  const double tStart = Now();
  TimedComm tc(comm);
  const int rank = comm.Rank(), N = std::max(1, comm.Size());
  R = DistributedResult();
  R.Width = view.IsValid() ? view.Width() : 0;
  R.Height = view.IsValid() ? view.Height() : 0;
  const int W = R.Width, H = R.Height;
  const int64_t npix = static_cast<int64_t>(W) * H;
  RankStats st;
  bool failed = false;
  std::string error;
  auto fail = [&](const std::string& msg)
  {
    if (!failed)
    {
      failed = true;
      error = "rank " + std::to_string(rank) + ": " + msg;
    }
  };
  if (!view.IsValid())
  {
    fail("invalid view");
  }

  // --- 1. Assess; the depth range is global.
  double t = Now();
  Sampler sc;
  Rect all;
  all.X1 = W;
  all.Y1 = H;
  sc.Assess(mesh, view, tf, all, pfor, R.Cells);
  const size_t nvis = sc.VisibleCells().size();
  double zr[2] = { nvis ? sc.DepthMin() : Inf, nvis ? -sc.DepthMax() : Inf };
  tc.AllReduce(zr, 2, ReduceOp::Min);
  R.Depth = MakeDepthSampling(zr[0], -zr[1], options.SamplesPerRay);
  const DepthSampling& depth = R.Depth;

  // --- 2. Classify.
  std::vector<double> est(nvis);
  for (size_t i = 0; i < nvis; ++i)
  {
    est[i] = depth.Count > 0
      ? static_cast<double>(sc.EstimatedSamples(static_cast<int64_t>(i), depth))
      : 0;
  }
  double threshold = Inf;
  if (dopt.Mode == Mode::Hybrid)
  {
    if (dopt.Threshold >= 0)
    {
      threshold = dopt.Threshold;
    }
    else
    {
      std::vector<double> h(2 * Bins, 0.0);
      for (double e : est)
      {
        h[2 * Bin(e)] += e;
        h[2 * Bin(e) + 1] += 1;
      }
      Bytes mine;
      PackRaw(MessageKind::Stats, 2 * Bins, h.data(), h.size() * sizeof(double), mine);
      std::vector<Bytes> allh;
      tc.Gather(mine, allh, -1);
      std::vector<std::vector<double>> hist;
      for (const Bytes& b : allh)
      {
        const uint8_t* p;
        size_t bytes;
        uint32_t count;
        std::string e;
        std::vector<double> v(2 * Bins, 0.0);
        if (UnpackRaw(b.data(), b.size(), MessageKind::Stats, p, bytes, count, e) &&
          bytes == v.size() * sizeof(double))
        {
          std::memcpy(v.data(), p, bytes);
        }
        else
        {
          fail("bad threshold histogram: " + e);
        }
        hist.push_back(v);
      }
      threshold = ChooseThreshold(hist, N);
    }
  }
  R.Threshold = threshold;
  std::vector<uint8_t> smallMask(nvis, 1);
  int64_t nlarge = 0;
  for (size_t i = 0; i < nvis; ++i)
  {
    if (est[i] > threshold)
    {
      smallMask[i] = 0;
      ++nlarge;
    }
  }
  st.CellsTotal = static_cast<double>(R.Cells.Total);
  st.CellsLarge = static_cast<double>(nlarge);
  st.CellsSmall = static_cast<double>(nvis - nlarge);
  st.CellsCulled = static_cast<double>(R.Cells.CulledFrustum + R.Cells.CulledOpacity);
  st.CellsInvalid = static_cast<double>(R.Cells.Invalid);
  st.CulledFrustum = static_cast<double>(R.Cells.CulledFrustum);
  st.CulledOpacity = static_cast<double>(R.Cells.CulledOpacity);

  // --- 3. Tiles, balanced by the reduced image-order cost.
  const int B = std::max(4, std::min(options.TileSize, 256));
  TileGrid grid;
  grid.Set(W, H, B);
  std::vector<double> cost(grid.Count(), 0.0);
  for (size_t i = 0; i < nvis && grid.Count() > 0; ++i)
  {
    if (!smallMask[i])
    {
      // Large cells: their samples move to the owners. Estimated per block from coarse rays
      // (a bounding box times the depth range would overstate the silhouette's share).
      sc.AddBlockSamples(
        mesh, view, depth, static_cast<int64_t>(i), B, 8, options.ChunkDepth, cost);
      continue;
    }
    // Small cells: their partials move (about one per covered pixel).
    int x0, y0, x1, y1;
    sc.CellBounds(static_cast<int64_t>(i), x0, y0, x1, y1);
    const double area = static_cast<double>(x1 - x0 + 1) * (y1 - y0 + 1);
    for (int by = y0 / B; by <= y1 / B; ++by)
    {
      for (int bx = x0 / B; bx <= x1 / B; ++bx)
      {
        const Rect r = grid.BlockRect(by * grid.NX + bx);
        const double ov = static_cast<double>(std::min(r.X1 - 1, x1) - std::max(r.X0, x0) + 1) *
          (std::min(r.Y1 - 1, y1) - std::max(r.Y0, y0) + 1);
        cost[by * grid.NX + bx] += 0.5 * ov;
      }
    }
  }
  if (!cost.empty())
  {
    tc.AllReduce(cost.data(), static_cast<int>(cost.size()), ReduceOp::Sum);
  }
  const std::vector<int> owner = AssignTiles(grid, cost, N, 1.0);
  std::vector<uint8_t> ownMask(grid.Count(), 0);
  for (int b = 0; b < grid.Count(); ++b)
  {
    ownMask[b] = owner[b] == rank;
    if (ownMask[b])
    {
      const Rect r = grid.BlockRect(b);
      st.OwnedPixels += static_cast<double>(r.X1 - r.X0) * (r.Y1 - r.Y0);
    }
  }
  st.Seconds[RankStats::Other] += Now() - t;

  // --- 4. Small cells, in object order.
  t = Now();
  PartialImage pc;
  SampleStats ss;
  SamplerOptions so = options;
  so.CellMask = nlarge ? &smallMask : nullptr;
  so.TileMask = nullptr;
  sc.Sample(mesh, view, tf, depth, so, pfor, pc, ss);
  st.Samples += static_cast<double>(ss.Samples);
  st.Segments += static_cast<double>(ss.Segments);
  st.CellsSampled = static_cast<double>(ss.CellsSampled + nlarge);
  st.PartialsMade += static_cast<double>(ss.Partials);
  st.PeakSampleBytes = std::max(st.PeakSampleBytes, static_cast<double>(ss.PeakSampleBytes));
  st.Seconds[RankStats::SCProcessing] = Now() - t;

  // --- 5. Large cells to the owners of the tiles they touch.
  t = Now();
  std::vector<std::vector<LargeCell>> cellsTo(N);
  for (size_t i = 0; i < nvis && nlarge; ++i)
  {
    if (smallMask[i])
    {
      continue;
    }
    LargeCell c;
    const int64_t id = sc.VisibleCells()[i];
    const int64_t* ids = mesh.Tets + 4 * id;
    for (int k = 0; k < 4; ++k)
    {
      for (int j = 0; j < 3; ++j)
      {
        c.Points[k][j] = mesh.Points[3 * ids[k] + j];
      }
      c.Scalars[k] = mesh.CellScalars ? mesh.Scalars[id] : mesh.Scalars[ids[k]];
    }
    int x0, y0, x1, y1;
    sc.CellBounds(static_cast<int64_t>(i), x0, y0, x1, y1);
    std::vector<uint8_t> to(N, 0);
    for (int by = y0 / B; by <= y1 / B; ++by)
    {
      for (int bx = x0 / B; bx <= x1 / B; ++bx)
      {
        to[owner[by * grid.NX + bx]] = 1;
      }
    }
    for (int d = 0; d < N; ++d)
    {
      if (to[d])
      {
        cellsTo[d].push_back(c);
        st.CellsSent += d != rank;
      }
    }
  }
  std::vector<Bytes> out(N), in;
  for (int d = 0; d < N; ++d)
  {
    PackCells(cellsTo[d], out[d]);
  }
  std::string err;
  if (!tc.Exchange(out, in, err, st.BytesSent, st.BytesReceived))
  {
    fail("large-cell exchange: " + err);
  }
  std::vector<LargeCell> received;
  for (int s = 0; s < static_cast<int>(in.size()); ++s)
  {
    const size_t before = received.size();
    if (!UnpackCells(in[s].data(), in[s].size(), received, err))
    {
      fail("large cells from rank " + std::to_string(s) + ": " + err);
    }
    st.CellsReceived += s != rank ? static_cast<double>(received.size() - before) : 0.0;
  }
  st.Seconds[RankStats::ExchangeLC] = Now() - t;

  // --- 6. Large cells, in image order, inside this rank's tiles.
  t = Now();
  PartialImage lcp;
  lcp.Clear(W, H);
  if (!received.empty())
  {
    std::vector<double> pts(12 * received.size());
    std::vector<int64_t> tets(4 * received.size());
    std::vector<float> scal(4 * received.size());
    for (size_t i = 0; i < received.size(); ++i)
    {
      for (int k = 0; k < 4; ++k)
      {
        for (int j = 0; j < 3; ++j)
        {
          pts[12 * i + 3 * k + j] = received[i].Points[k][j];
        }
        tets[4 * i + k] = static_cast<int64_t>(4 * i + k);
        scal[4 * i + k] = received[i].Scalars[k];
      }
    }
    const TetMesh lm = MakeTetMesh(pts, tets, scal, false);
    Sampler lc;
    AssessStats las;
    lc.Assess(lm, view, tf, all, pfor, las);
    SamplerOptions lo = options;
    lo.CellMask = nullptr;
    lo.TileMask = &ownMask;
    SampleStats lss;
    lc.Sample(lm, view, tf, depth, lo, pfor, lcp, lss);
    st.Samples += static_cast<double>(lss.Samples);
    st.Segments += static_cast<double>(lss.Segments);
    st.PartialsMade += static_cast<double>(lss.Partials);
    st.PeakSampleBytes = std::max(st.PeakSampleBytes, static_cast<double>(lss.PeakSampleBytes));
  }
  st.Seconds[RankStats::LCProcessing] = Now() - t;

  // --- 7. Partials to the owners of their pixels.
  t = Now();
  std::vector<std::vector<PixelPartial>> partialsTo(N);
  for (int64_t p = 0; p < npix && !pc.Offsets.empty(); ++p)
  {
    const int64_t b = pc.Offsets[p], e = pc.Offsets[p + 1];
    if (b == e)
    {
      continue;
    }
    const int d = owner[grid.BlockOf(static_cast<int>(p % W), static_cast<int>(p / W))];
    for (int64_t k = b; k < e; ++k)
    {
      partialsTo[d].push_back({ static_cast<uint32_t>(p), pc.Partials[k] });
    }
    st.PartialsSent += d != rank ? static_cast<double>(e - b) : 0.0;
  }
  for (int d = 0; d < N; ++d)
  {
    out[d].clear();
    PackPartials(partialsTo[d], out[d]);
  }
  in.clear();
  if (!tc.Exchange(out, in, err, st.BytesSent, st.BytesReceived))
  {
    fail("partial exchange: " + err);
  }
  std::vector<PixelPartial> mine;
  for (int s = 0; s < static_cast<int>(in.size()); ++s)
  {
    const size_t before = mine.size();
    if (!UnpackPartials(in[s].data(), in[s].size(), npix, depth.Count, mine, err))
    {
      fail("partials from rank " + std::to_string(s) + ": " + err);
      continue;
    }
    for (size_t k = before; k < mine.size(); ++k)
    {
      const uint32_t p = mine[k].Pixel;
      if (owner[grid.BlockOf(static_cast<int>(p % W), static_cast<int>(p / W))] != rank)
      {
        fail("partials from rank " + std::to_string(s) + " for pixel " + std::to_string(p) +
          " that this rank does not own");
        mine.resize(before);
        break;
      }
    }
    st.PartialsReceived += s != rank ? static_cast<double>(mine.size() - before) : 0.0;
  }
  st.Seconds[RankStats::ExchangePC] = Now() - t;

  // --- 8. Composite this rank's pixels.
  t = Now();
  TileImage& own = R.Own;
  const Rect ob = OwnedBounds(grid, owner, rank);
  own.X0 = ob.X0;
  own.Y0 = ob.Y0;
  own.X1 = ob.X1;
  own.Y1 = ob.Y1;
  const int ow = ob.X1 - ob.X0, oh = ob.Y1 - ob.Y0;
  const size_t on = ow > 0 && oh > 0 ? static_cast<size_t>(ow) * oh : 0;
  own.RGBA.assign(4 * on, 0.f);
  own.Mask.assign(on, 0);
  if (on)
  {
    auto local = [&](uint32_t p)
    {
      return static_cast<size_t>(static_cast<int>(p / W) - ob.Y0) * ow +
        (static_cast<int>(p % W) - ob.X0);
    };
    std::vector<int64_t> offs(on + 1, 0);
    for (const PixelPartial& pp : mine)
    {
      ++offs[local(pp.Pixel) + 1];
    }
    for (int y = ob.Y0; y < ob.Y1; ++y)
    {
      for (int x = ob.X0; x < ob.X1; ++x)
      {
        const int64_t p = static_cast<int64_t>(y) * W + x;
        offs[local(static_cast<uint32_t>(p)) + 1] += lcp.Offsets[p + 1] - lcp.Offsets[p];
      }
    }
    for (size_t i = 0; i < on; ++i)
    {
      offs[i + 1] += offs[i];
    }
    std::vector<Partial> list(static_cast<size_t>(offs[on]));
    std::vector<int64_t> cur(offs.begin(), offs.end() - 1);
    for (const PixelPartial& pp : mine)
    {
      list[cur[local(pp.Pixel)]++] = pp.P;
    }
    for (int y = ob.Y0; y < ob.Y1; ++y)
    {
      for (int x = ob.X0; x < ob.X1; ++x)
      {
        const int64_t p = static_cast<int64_t>(y) * W + x;
        const size_t l = local(static_cast<uint32_t>(p));
        for (int64_t k = lcp.Offsets[p]; k < lcp.Offsets[p + 1]; ++k)
        {
          list[cur[l]++] = lcp.Partials[k];
        }
      }
    }
    int64_t overlaps = 0;
    for (int y = ob.Y0; y < ob.Y1; ++y)
    {
      for (int x = ob.X0; x < ob.X1; ++x)
      {
        if (!ownMask[grid.BlockOf(x, y)])
        {
          continue;
        }
        const size_t l = static_cast<size_t>(y - ob.Y0) * ow + (x - ob.X0);
        own.Mask[l] = 1;
        overlaps +=
          CompositePixel(list.data() + offs[l], list.data() + offs[l + 1], &own.RGBA[4 * l]);
      }
    }
    if (overlaps)
    {
      fail(std::to_string(overlaps) + " overlapping partial composites (inconsistent sampling)");
    }
  }
  st.Seconds[RankStats::Compositing] = Now() - t;

  // --- 9. Collect the tiles.
  t = Now();
  if (dopt.CollectRank != -2)
  {
    const int root = dopt.CollectRank >= 0 && dopt.CollectRank < N ? dopt.CollectRank : -1;
    Bytes tile;
    PackTile(own, tile);
    std::vector<Bytes> tiles;
    tc.Gather(tile, tiles, root);
    if (root < 0 || root == rank)
    {
      R.RGBA.assign(4 * static_cast<size_t>(npix), 0.f);
      for (size_t s = 0; s < tiles.size(); ++s)
      {
        TileImage ti;
        if (!UnpackTile(tiles[s].data(), tiles[s].size(), W, H, ti, err))
        {
          fail("tile from rank " + std::to_string(s) + ": " + err);
          continue;
        }
        const int tw = ti.X1 - ti.X0;
        for (int y = ti.Y0; y < ti.Y1; ++y)
        {
          for (int x = ti.X0; x < ti.X1; ++x)
          {
            const size_t l = static_cast<size_t>(y - ti.Y0) * tw + (x - ti.X0);
            if (ti.Mask[l])
            {
              std::memcpy(&R.RGBA[4 * (static_cast<size_t>(y) * W + x)], &ti.RGBA[4 * l], 16);
            }
          }
        }
      }
    }
  }
  st.Seconds[RankStats::Collect] = Now() - t;

  // --- Statistics of every rank, and the frame's verdict.
  st.Seconds[RankStats::Total] = Now() - tStart;
  st.Busy = st.Seconds[RankStats::Total] - tc.Seconds;
  double flag = failed ? 1.0 : 0.0;
  tc.AllReduce(&flag, 1, ReduceOp::Max);
  Bytes sb;
  PackRaw(MessageKind::Stats, 1, &st, sizeof(st), sb);
  std::vector<Bytes> allst;
  tc.Gather(sb, allst, -1);
  R.PerRank.resize(allst.size());
  double busyMax = 0, busySum = 0;
  for (size_t s = 0; s < allst.size(); ++s)
  {
    const uint8_t* p;
    size_t bytes;
    uint32_t count;
    if (UnpackRaw(allst[s].data(), allst[s].size(), MessageKind::Stats, p, bytes, count, err) &&
      bytes == sizeof(RankStats))
    {
      std::memcpy(&R.PerRank[s], p, sizeof(RankStats));
    }
    busyMax = std::max(busyMax, R.PerRank[s].Busy);
    busySum += R.PerRank[s].Busy;
  }
  R.LoadImbalance = busySum > 0 ? busyMax / (busySum / allst.size()) : 1.0;
  R.Ok = flag == 0.0;
  R.Error =
    failed ? error : (R.Ok ? std::string() : std::string("the frame failed on another rank"));
  return R.Ok;
}

std::string DistributedTable(const DistributedResult& r)
{
  std::ostringstream o;
  char buf[256];
  const int n = static_cast<int>(r.PerRank.size());
  o << "phase (seconds)   ";
  for (int i = 0; i < n; ++i)
  {
    std::snprintf(buf, sizeof(buf), "   rank %-3d", i);
    o << buf;
  }
  o << "\n";
  for (int p = 0; p < RankStats::PhaseCount; ++p)
  {
    std::snprintf(buf, sizeof(buf), "%-18s", RankStats::PhaseName(p));
    o << buf;
    for (const auto& s : r.PerRank)
    {
      std::snprintf(buf, sizeof(buf), " %10.4f", s.Seconds[p]);
      o << buf;
    }
    o << "\n";
  }
  auto row = [&](const char* name, double RankStats::*m, const char* fmt)
  {
    std::snprintf(buf, sizeof(buf), "%-18s", name);
    o << buf;
    for (const auto& s : r.PerRank)
    {
      std::snprintf(buf, sizeof(buf), fmt, s.*m);
      o << buf;
    }
    o << "\n";
  };
  row("busy", &RankStats::Busy, " %10.4f");
  row("small cells", &RankStats::CellsSmall, " %10.0f");
  row("large cells", &RankStats::CellsLarge, " %10.0f");
  row("culled cells", &RankStats::CellsCulled, " %10.0f");
  row("samples", &RankStats::Samples, " %10.0f");
  row("segments", &RankStats::Segments, " %10.0f");
  row("partials made", &RankStats::PartialsMade, " %10.0f");
  row("partials sent", &RankStats::PartialsSent, " %10.0f");
  row("partials recv", &RankStats::PartialsReceived, " %10.0f");
  row("bytes sent", &RankStats::BytesSent, " %10.0f");
  std::snprintf(
    buf, sizeof(buf), "load imbalance (slowest busy / average busy): %.3f\n", r.LoadImbalance);
  o << buf;
  if (std::isinf(r.Threshold))
  {
    o << "threshold: none (object order)\n";
  }
  else
  {
    std::snprintf(buf, sizeof(buf), "threshold: %.0f estimated samples per cell\n", r.Threshold);
    o << buf;
  }
  return o.str();
}

std::string DistributedJSONMembers(const DistributedResult& r, Mode mode)
{
  std::ostringstream o;
  char buf[96];
  double bytes = 0;
  for (const auto& s : r.PerRank)
  {
    bytes += s.BytesSent;
  }
  o << "\"mode\": \"" << (mode == Mode::Hybrid ? "hybrid" : "object-order")
    << "\",\n  \"ranks\": " << r.PerRank.size();
  std::snprintf(buf, sizeof(buf), "%.6g", r.LoadImbalance);
  o << ",\n  \"load_imbalance\": " << buf
    << ",\n  \"bytes_sent\": " << static_cast<long long>(bytes);
  if (std::isinf(r.Threshold))
  {
    o << ",\n  \"threshold\": null";
  }
  else
  {
    o << ",\n  \"threshold\": " << static_cast<long long>(r.Threshold);
  }
  o << ",\n  \"per_rank\": [";
  for (size_t i = 0; i < r.PerRank.size(); ++i)
  {
    const RankStats& s = r.PerRank[i];
    o << (i ? ",\n    {" : "\n    {") << "\"rank\": " << i << ", \"phases\": {";
    for (int p = 0; p < RankStats::PhaseCount; ++p)
    {
      std::snprintf(buf, sizeof(buf), "%.6g", s.Seconds[p]);
      o << (p ? ", " : "") << "\"" << RankStats::PhaseName(p) << "\": " << buf;
    }
    std::snprintf(buf, sizeof(buf), "%.6g", s.Busy);
    o << "}, \"busy_seconds\": " << buf
      << ", \"cells\": {\"total\": " << static_cast<long long>(s.CellsTotal)
      << ", \"small\": " << static_cast<long long>(s.CellsSmall)
      << ", \"large\": " << static_cast<long long>(s.CellsLarge)
      << ", \"culled\": " << static_cast<long long>(s.CellsCulled)
      << "}, \"samples\": " << static_cast<long long>(s.Samples)
      << ", \"segments\": " << static_cast<long long>(s.Segments)
      << ", \"partials_made\": " << static_cast<long long>(s.PartialsMade)
      << ", \"partials_sent\": " << static_cast<long long>(s.PartialsSent)
      << ", \"partials_received\": " << static_cast<long long>(s.PartialsReceived)
      << ", \"large_cells_sent\": " << static_cast<long long>(s.CellsSent)
      << ", \"large_cells_received\": " << static_cast<long long>(s.CellsReceived)
      << ", \"bytes_sent\": " << static_cast<long long>(s.BytesSent)
      << ", \"bytes_received\": " << static_cast<long long>(s.BytesReceived)
      << ", \"owned_pixels\": " << static_cast<long long>(s.OwnedPixels) << "}";
  }
  o << "\n  ]";
  return o.str();
}
} // namespace hvr
