#include "HvrFrame.h"

#include "HvrCompositor.h"
#include "HvrCostModel.h"
#include "HvrGroup.h"
#include "HvrTetGeometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace hvr
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static_assert(std::is_trivially_copyable<RankStatistics>::value,
  "a statistics row travels between ranks as bytes");
} // namespace

/// Times one step into its statistics row.
class Frame::StepTimer
{
public:
  StepTimer(Frame& frame, Step step)
    : F(frame)
    , S(static_cast<int>(step))
    , T0(Now())
  {
  }
  ~StepTimer() { this->F.Row.Seconds[this->S] += Now() - this->T0; }
  StepTimer(const StepTimer&) = delete;
  StepTimer& operator=(const StepTimer&) = delete;

private:
  Frame& F;
  int S;
  double T0;
};

void Frame::Fail(const std::string& message)
{
  if (!this->Failed)
  {
    this->Failed = true;
    this->Error = "rank " + std::to_string(this->Rank) + ": " + message;
  }
}

void Frame::Reduce(double* values, int n, ReduceOp op)
{
  const double t = Now();
  this->Comm->AllReduce(values, n, op);
  this->CommSeconds += Now() - t;
}

bool Frame::Exchange(const std::vector<Bytes>& out, std::vector<Bytes>& in, std::string& error)
{
  const double t = Now();
  const bool ok = this->Comm->Exchange(out, in, error);
  this->CommSeconds += Now() - t;
  for (int d = 0; d < static_cast<int>(out.size()); ++d)
  {
    this->Row.BytesSent += d == this->Rank ? 0 : static_cast<int64_t>(out[d].size());
  }
  for (int s = 0; s < static_cast<int>(in.size()); ++s)
  {
    this->Row.BytesReceived += s == this->Rank ? 0 : static_cast<int64_t>(in[s].size());
  }
  return ok;
}

void Frame::Gather(const Bytes& mine, std::vector<Bytes>& all, int root)
{
  const double t = Now();
  this->Comm->Gather(mine, all, root);
  this->CommSeconds += Now() - t;
}

std::function<bool(double)> Frame::SamplingProgress(double from, double to)
{
  return [this, from, to](double f)
  {
    if (this->Options.Progress)
    {
      this->Options.Progress(from + (to - from) * f);
    }
    if (this->Options.Abort && this->Options.Abort())
    {
      this->StopHere = true;
    }
    return !this->StopHere;
  };
}

void Frame::AgreeToStop()
{
  double stop = this->StopHere ? 1.0 : 0.0;
  if (this->Ranks > 1)
  {
    this->Reduce(&stop, 1, ReduceOp::Max);
  }
  this->Stopped = stop > 0;
}

int Frame::OwnerOf(uint32_t pixel) const
{
  return this->Assign.Owner[this->Assign.Grid.BlockOf(
    static_cast<int>(pixel % this->W), static_cast<int>(pixel / this->W))];
}

bool Frame::Render(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const FrameOptions& options,
  Communicator& comm,
  const ParallelFor& pfor,
  FrameResult& result)
{
  this->Begin(mesh, view, tf, options, comm, pfor, result);
  this->AssessCells();
  this->ClassifyCells();
  this->AssignTiles();
  this->SampleSmallCells();
  this->ExchangeLargeCells();
  this->SampleLargeCells();
  this->ExchangePartials();
  this->CompositePixels();
  this->CollectImage();
  this->GatherStatistics();
  return this->End();
}

void Frame::Begin(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const FrameOptions& options,
  Communicator& comm,
  const ParallelFor& pfor,
  FrameResult& result)
{
  this->StartSeconds = Now();
  this->Mesh = &mesh;
  this->V = &view;
  this->TF = &tf;
  this->Options = options;
  this->Comm = &comm;
  this->For = &pfor;
  this->Out = &result;
  this->Rank = comm.Rank();
  this->Ranks = std::max(1, comm.Size());
  this->W = view.IsValid() ? view.Width() : 0;
  this->H = view.IsValid() ? view.Height() : 0;
  this->Failed = false;
  this->Agreed = true;
  this->StopHere = false;
  this->Stopped = false;
  this->Error.clear();
  this->CommSeconds = 0;
  this->Row = RankStatistics();
  result.Ok = false;
  result.Aborted = false;
  result.Error.clear();
  result.Width = this->W;
  result.Height = this->H;
  result.RGBA.clear();
  if (!view.IsValid())
  {
    this->Fail("invalid view");
  }
  if (tf.Size() == 0)
  {
    this->Fail("the transfer function is not set (TransferFunction::Set refused its arguments)");
  }
  if (options.Sampling.SamplesPerRay > MaxSamplesPerRay)
  {
    this->Fail("a frame takes at most " + std::to_string(MaxSamplesPerRay) + " samples per ray, " +
      std::to_string(options.Sampling.SamplesPerRay) + " were asked for");
  }
}

void Frame::AssessCells()
{
  const StepTimer timer(*this, Step::Assess);
  Rect all;
  all.X1 = this->W;
  all.Y1 = this->H;
  std::string error;
  if (!this->Cells.Assess(
        *this->Mesh, *this->V, *this->TF, all, *this->For, this->Row.Cells, error))
  {
    this->Fail(error);
  }
  const bool any = !this->Cells.Visible().empty();
  // The global depth range, and everything the later messages depend on, as minima (a
  // maximum as the minimum of the negated value): ranks agree if every minimum equals the
  // corresponding maximum.
  const FrameOptions& o = this->Options;
  const double shape[] = { static_cast<double>(this->W),
    static_cast<double>(this->H),
    static_cast<double>(o.Mode),
    o.Threshold < 0 ? -1.0 : o.Threshold,
    static_cast<double>(o.Sampling.SamplesPerRay),
    static_cast<double>(o.Sampling.Integration),
    static_cast<double>(TileEdge(o.Sampling.TileSize)),
    static_cast<double>(o.CollectRank) };
  constexpr int n = sizeof(shape) / sizeof(shape[0]);
  double r[2 + 2 * n] = { any ? this->Cells.DepthMin() : Inf, any ? -this->Cells.DepthMax() : Inf };
  for (int i = 0; i < n; ++i)
  {
    r[2 + 2 * i] = shape[i];
    r[3 + 2 * i] = -shape[i];
  }
  this->Reduce(r, 2 + 2 * n, ReduceOp::Min);
  for (int i = 0; i < n; ++i)
  {
    this->Agreed = this->Agreed && r[2 + 2 * i] == -r[3 + 2 * i];
  }
  if (!this->Agreed)
  {
    this->Fail("the ranks disagree on the image size or the frame's options (this rank: " +
      std::to_string(this->W) + " x " + std::to_string(this->H) + ")");
  }
  this->Assess.AutoSamples = false;
  // Failed in Begin: nothing to sample (an empty table is never read, whatever the culling).
  const bool tooMany = o.Sampling.SamplesPerRay > MaxSamplesPerRay || this->TF->Size() == 0;
  this->Assess.Depth = MakeDepthSampling(r[0],
    -r[1],
    this->Agreed && o.Sampling.SamplesPerRay <= 0 ? this->ChooseSamplesPerRay(r[0], -r[1])
                                                  : (tooMany ? 0 : o.Sampling.SamplesPerRay));
  if (o.Progress)
  {
    o.Progress(0.05);
  }
}

// What can bound ChooseFromPilots' choice, by the code rank 0 sends in the reduction.
const char* const SampleBounds[] = { "target error", "minimum", "maximum", "no visible cells" };

bool Frame::RenderPilots(double zmin,
  double zmax,
  const std::vector<uint8_t>& blocks,
  std::vector<float> (&rgba)[3])
{
  const AutoSamplesOptions& ao = this->Options.AutoSamples;
  const int samples[3] = { 512, ao.PilotSamples[0], ao.PilotSamples[1] };
  const Integration modes[3] = { Integration::Exact, Integration::Sampled, Integration::Sampled };
  bool ok = true;
  if (this->Ranks == 1)
  {
    // The assessed cells, sampled in the pilot blocks and composited here.
    SamplerOptions so = this->Options.Sampling;
    so.TileMask = &blocks;
    so.CellMask = nullptr;
    so.Progress = nullptr;
    so.TerminationOpacity = 2.f; // the whole integral: termination is not an error
    for (int i = 0; i < 3 && ok; ++i)
    {
      so.Integration = modes[i];
      so.SamplesPerRay = std::max(1, samples[i]);
      SampleStats ss;
      std::string error;
      ok = this->Cells.Sample(*this->Mesh,
        *this->V,
        *this->TF,
        MakeDepthSampling(zmin, zmax, so.SamplesPerRay),
        so,
        *this->For,
        this->PilotPartials,
        ss,
        error);
      CompositeStats cs;
      CompositePartials(this->PilotPartials, *this->For, rgba[i], cs);
    }
    return ok;
  }
  // Several ranks: three frames of their own on the pilot blocks, collected on rank 0.
  FrameOptions po = this->Options;
  po.Mode = Mode::ObjectOrder;
  po.CollectRank = 0;
  po.Progress = nullptr;
  po.Abort = nullptr;
  po.OnlyBlocks = &blocks;
  po.Sampling.TerminationOpacity = 2.f;
  if (!this->Pilot)
  {
    this->Pilot.reset(new Frame);
  }
  for (int i = 0; i < 3; ++i)
  {
    po.Sampling.Integration = modes[i];
    po.Sampling.SamplesPerRay = std::max(1, samples[i]);
    FrameResult r;
    ok =
      this->Pilot->Render(*this->Mesh, *this->V, *this->TF, po, *this->Comm, *this->For, r) && ok;
    rgba[i].swap(r.RGBA);
  }
  return ok;
}

std::vector<double> Frame::PilotFingerprint(double zmin, double zmax) const
{
  // What the pilots measured: the view (its rays at the image's corners, the depth limits and
  // where it puts three points), the transfer function's entries, the mesh's arrays, the
  // visible cells and their depth range, and the options that change the error.
  const View& v = *this->V;
  const TetMesh& m = *this->Mesh;
  const TransferFunction& tf = *this->TF;
  const FrameOptions& o = this->Options;
  auto address = [](const void* p) { return static_cast<double>(reinterpret_cast<uintptr_t>(p)); };
  std::vector<double> k = { static_cast<double>(this->W),
    static_cast<double>(this->H),
    v.Parallel() ? 1.0 : 0.0,
    v.RayA(0),
    v.RayA(this->W - 1),
    v.RayB(0),
    v.RayB(this->H - 1),
    v.NearDepth(),
    v.FarDepth(),
    zmin,
    zmax,
    static_cast<double>(this->Cells.Visible().size()),
    static_cast<double>(m.NumberOfTets),
    static_cast<double>(m.NumberOfPoints),
    address(m.Points),
    address(m.PointsF),
    address(m.Tets),
    address(m.Tets32),
    address(m.Scalars),
    o.AutoSamples.TargetError,
    o.AutoSamples.Margin,
    o.AutoSamples.Quantile,
    static_cast<double>(o.AutoSamples.MinSamples),
    static_cast<double>(o.AutoSamples.MaxSamples),
    static_cast<double>(o.Sampling.TileSize),
    tf.RangeMin(),
    tf.RangeMax(),
    static_cast<double>(tf.Size()) };
  const double corners[3][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 1 } };
  for (const double* w : corners)
  {
    double p[3];
    v.ToView(w, p);
    k.insert(k.end(), p, p + 3);
  }
  double sum = 0;
  const float* e = tf.EntryData();
  for (int i = 0; i < 4 * tf.Size(); ++i)
  {
    sum += (1.0 + 1e-3 * i) * e[i];
  }
  k.push_back(sum);
  return k;
}

int Frame::ChooseSamplesPerRay(double zmin, double zmax)
{
  // Collective: every rank gets here (the ranks agreed on SamplesPerRay <= 0).
  Assessment& a = this->Assess;
  a.AutoSamples = true;
  a.Samples = SampleChoice();
  if (this->Options.Sampling.Integration == Integration::Exact)
  {
    a.Samples.Samples = 512; // depth slabs only: the exact picture does not depend on them
    a.Samples.Bound = "exact integration";
    return a.Samples.Samples;
  }
  // The same frame as the last one on every rank: its choice again.
  std::vector<double> key = this->PilotFingerprint(zmin, zmax);
  double same = key == this->PilotKey ? 1.0 : 0.0;
  this->Reduce(&same, 1, ReduceOp::Min);
  if (same == 1.0)
  {
    a.Samples = this->PilotChoice;
    a.Samples.Reused = true;
    return a.Samples.Samples;
  }
  this->PilotKey.clear();
  // Three pilots on a lattice of blocks; rank 0 measures and chooses.
  const AutoSamplesOptions& ao = this->Options.AutoSamples;
  const TileGrid grid = MakeTileGrid(this->W, this->H, TileEdge(this->Options.Sampling.TileSize));
  const std::vector<uint8_t> blocks = PilotBlocks(grid.NX, grid.NY, ao.PilotStride);
  std::vector<float> pilots[3];
  const bool ok = this->RenderPilots(zmin, zmax, blocks, pilots);
  double choice[6] = { 0, 0, 0, 0, 0, 0 };
  if (this->Rank == 0 && ok)
  {
    a.Samples = ChooseFromPilots(pilots[0], pilots[1], pilots[2], ao);
    int code = 0;
    while (code < 3 && a.Samples.Bound != SampleBounds[code])
    {
      ++code;
    }
    choice[0] = a.Samples.Samples;
    choice[1] = code;
    choice[2] = a.Samples.EstimatedError;
    choice[3] = a.Samples.Order;
    choice[4] = a.Samples.PilotErrors[0];
    choice[5] = a.Samples.PilotErrors[1];
  }
  this->Reduce(choice, 6, ReduceOp::Max); // the root's choice on every rank
  if (!ok || !(choice[0] >= 1))
  {
    this->Fail("the pilot frames of the automatic samples per ray failed");
    a.Samples.Samples = std::max(1, ao.MinSamples);
    return a.Samples.Samples;
  }
  a.Samples.Samples = static_cast<int>(choice[0]);
  a.Samples.Bound = SampleBounds[std::min(3, static_cast<int>(choice[1]))];
  a.Samples.EstimatedError = choice[2];
  a.Samples.Order = choice[3];
  a.Samples.PilotErrors[0] = choice[4];
  a.Samples.PilotErrors[1] = choice[5];
  int pilot = 0;
  for (uint8_t b : blocks)
  {
    pilot += b ? 1 : 0;
  }
  a.Samples.PilotShare = blocks.empty() ? 0.0 : static_cast<double>(pilot) / blocks.size();
  this->PilotKey.swap(key);
  this->PilotChoice = a.Samples;
  return a.Samples.Samples;
}

void Frame::ClassifyCells()
{
  const StepTimer timer(*this, Step::Classify);
  Classification& c = this->Classify;
  const std::vector<VisibleCell>& cells = this->Cells.Visible();
  c.Small.assign(cells.size(), 1);
  c.Large = 0;
  c.Threshold = Inf;
  // One rank has nobody to defer large cells to; object order has no large cells.
  if (this->Ranks == 1 || this->Options.Mode == Mode::ObjectOrder)
  {
    return;
  }
  const DepthSampling& depth = this->Assess.Depth;
  auto estimate = [&](size_t i)
  { return depth.Count > 0 ? static_cast<double>(cost::EstimatedSamples(cells[i], depth)) : 0.0; };
  if (this->Options.Threshold >= 0)
  {
    c.Threshold = this->Options.Threshold;
  }
  else
  {
    cost::ThresholdHistogram mine = cost::EmptyHistogram();
    for (size_t i = 0; i < cells.size(); ++i)
    {
      cost::AddToHistogram(mine, estimate(i));
    }
    Bytes packed;
    PackRaw(MessageKind::Stats,
      static_cast<uint32_t>(mine.size()),
      mine.data(),
      mine.size() * sizeof(double),
      packed);
    std::vector<Bytes> all;
    this->Gather(packed, all, -1);
    std::vector<cost::ThresholdHistogram> hist(all.size(), cost::EmptyHistogram());
    for (size_t s = 0; s < all.size(); ++s)
    {
      const uint8_t* p;
      size_t bytes;
      uint32_t count;
      std::string e;
      if (UnpackRaw(all[s].data(), all[s].size(), MessageKind::Stats, p, bytes, count, e) &&
        bytes == hist[s].size() * sizeof(double))
      {
        std::memcpy(hist[s].data(), p, bytes);
      }
      else
      {
        this->Fail("threshold histogram from rank " + std::to_string(s) + ": " +
          (e.empty() ? "wrong size" : e));
      }
    }
    c.Threshold = cost::ChooseThreshold(hist, this->Ranks);
  }
  for (size_t i = 0; i < cells.size(); ++i)
  {
    if (estimate(i) > c.Threshold)
    {
      c.Small[i] = 0;
      ++c.Large;
    }
  }
}

void Frame::AssignTiles()
{
  const StepTimer timer(*this, Step::AssignTiles);
  TileAssignment& a = this->Assign;
  a.Grid = MakeTileGrid(this->W, this->H, TileEdge(this->Options.Sampling.TileSize));
  a.Owner.assign(a.Grid.Count(), 0);
  if (this->Ranks > 1 && this->Agreed && a.Grid.Count() > 0)
  {
    // Large cells cost their samples where they go; small cells their partials.
    std::vector<double> work(a.Grid.Count(), 0.0);
    const std::vector<VisibleCell>& cells = this->Cells.Visible();
    for (size_t i = 0; i < cells.size(); ++i)
    {
      TetSetup t;
      if (this->Classify.Small[i])
      {
        cost::AddSmallCellCost(cells[i], a.Grid, work);
      }
      else if (t.Init(
                 *this->Mesh, this->Cells.ViewPoints(), cells[i].Tet(), cells[i].Orientation()))
      {
        cost::AddLargeCellCost(t,
          cells[i],
          *this->V,
          this->Assess.Depth,
          a.Grid,
          this->Options.Sampling.ChunkDepth,
          work);
      }
    }
    this->Reduce(work.data(), static_cast<int>(work.size()), ReduceOp::Sum);
    a.Owner = hvr::AssignTiles(a.Grid, work, this->Ranks, cost::TileAreaCost);
  }
  a.Own.assign(a.Grid.Count(), 0);
  for (int b = 0; b < a.Grid.Count(); ++b)
  {
    a.Own[b] = a.Owner[b] == this->Rank;
    if (a.Own[b])
    {
      const Rect r = a.Grid.BlockRect(b);
      this->Row.OwnedPixels += static_cast<int64_t>(r.X1 - r.X0) * (r.Y1 - r.Y0);
    }
  }
  a.Bounds = OwnedBounds(a.Grid, a.Owner, this->Rank);
}

void Frame::SampleSmallCells()
{
  const StepTimer timer(*this, Step::SampleSmallCells);
  SamplerOptions so = this->Options.Sampling;
  so.CellMask = this->Classify.Large ? &this->Classify.Small : nullptr;
  so.TileMask = this->Options.OnlyBlocks;
  const std::function<bool(double)> progress = this->SamplingProgress(0.05, 0.65);
  so.Progress = &progress;
  SampleStats ss;
  std::string error;
  if (!this->Cells.Sample(*this->Mesh,
        *this->V,
        *this->TF,
        this->Assess.Depth,
        so,
        *this->For,
        this->SmallPartials,
        ss,
        error))
  {
    this->Fail("small cells: " + error);
  }
  this->Row.SmallCells = static_cast<int64_t>(this->Cells.Visible().size()) - this->Classify.Large;
  this->Row.LargeCells = this->Classify.Large;
  this->Row.Sampling = ss;
  this->Row.Sampling.CellsSampled = ss.CellsSampled + this->Classify.Large;
  this->AgreeToStop();
}

void Frame::ExchangeLargeCells()
{
  const StepTimer timer(*this, Step::ExchangeLargeCells);
  this->ReceivedCells.clear();
  if (this->Ranks == 1 || this->Stopped)
  {
    return;
  }
  const int N = this->Ranks, B = this->Assign.Grid.Block;
  std::vector<std::vector<LargeCell>> cellsTo(N);
  const std::vector<VisibleCell>& cells = this->Cells.Visible();
  const TetMesh& mesh = *this->Mesh;
  std::vector<uint8_t> to(N);
  for (size_t i = 0; i < cells.size() && this->Classify.Large; ++i)
  {
    if (this->Classify.Small[i])
    {
      continue;
    }
    LargeCell c;
    const int64_t id = cells[i].Tet();
    for (int k = 0; k < 4; ++k)
    {
      const int64_t p = mesh.PointId(id, k);
      mesh.GetPoint(p, c.Points[k]);
      c.Scalars[k] = mesh.CellScalars ? mesh.Scalars[id] : mesh.Scalars[p];
    }
    std::fill(to.begin(), to.end(), 0);
    for (int by = cells[i].Y0 / B; by <= cells[i].Y1 / B; ++by)
    {
      for (int bx = cells[i].X0 / B; bx <= cells[i].X1 / B; ++bx)
      {
        to[this->Assign.Owner[by * this->Assign.Grid.NX + bx]] = 1;
      }
    }
    for (int d = 0; d < N; ++d)
    {
      if (to[d])
      {
        cellsTo[d].push_back(c);
        this->Row.LargeCellsSent += d != this->Rank;
      }
    }
  }
  this->Outbox.assign(N, Bytes());
  for (int d = 0; d < N; ++d)
  {
    PackCells(cellsTo[d], this->Outbox[d]);
  }
  std::string err;
  if (!this->Exchange(this->Outbox, this->Inbox, err))
  {
    this->Fail("large-cell exchange: " + err);
  }
  for (int s = 0; s < static_cast<int>(this->Inbox.size()); ++s)
  {
    const size_t before = this->ReceivedCells.size();
    if (!UnpackCells(this->Inbox[s].data(), this->Inbox[s].size(), this->ReceivedCells, err))
    {
      this->Fail("large cells from rank " + std::to_string(s) + ": " + err);
    }
    this->Row.LargeCellsReceived +=
      s != this->Rank ? static_cast<int64_t>(this->ReceivedCells.size() - before) : 0;
  }
}

void Frame::SampleLargeCells()
{
  const StepTimer timer(*this, Step::SampleLargeCells);
  this->LargePartials.Clear(0, 0);
  if (this->Ranks > 1 && !this->Stopped && this->Options.Progress)
  {
    this->Options.Progress(0.7);
  }
  if (this->ReceivedCells.empty())
  {
    if (this->Ranks > 1)
    {
      this->AgreeToStop();
    }
    return;
  }
  // The received cells as a mesh of their own (four points per cell).
  const size_t n = this->ReceivedCells.size();
  std::vector<double> points(12 * n);
  std::vector<int64_t> tets(4 * n);
  std::vector<float> scalars(4 * n);
  for (size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      std::copy(this->ReceivedCells[i].Points[k],
        this->ReceivedCells[i].Points[k] + 3,
        &points[12 * i + 3 * k]);
      tets[4 * i + k] = static_cast<int64_t>(4 * i + k);
      scalars[4 * i + k] = this->ReceivedCells[i].Scalars[k];
    }
  }
  const TetMesh cells = MakeTetMesh(points, tets, scalars, false);
  Rect all;
  all.X1 = this->W;
  all.Y1 = this->H;
  AssessStats assessed;
  std::string error;
  this->LargeCellSampler.Assess(cells, *this->V, *this->TF, all, *this->For, assessed, error);
  SamplerOptions so = this->Options.Sampling;
  so.CellMask = nullptr;
  so.TileMask = &this->Assign.Own;
  const std::function<bool(double)> progress = this->SamplingProgress(0.7, 0.95);
  so.Progress = &progress;
  SampleStats ss;
  if (!this->LargeCellSampler.Sample(cells,
        *this->V,
        *this->TF,
        this->Assess.Depth,
        so,
        *this->For,
        this->LargePartials,
        ss,
        error))
  {
    this->Fail("large cells: " + error);
  }
  SampleStats& s = this->Row.Sampling;
  s.Samples += ss.Samples;
  this->Row.LargeCellSamples = ss.Samples;
  s.Pieces += ss.Pieces;
  s.Segments += ss.Segments;
  s.Partials += ss.Partials;
  s.ExactTests += ss.ExactTests;
  s.TerminatedRays += ss.TerminatedRays;
  s.PeakSampleBytes = std::max(s.PeakSampleBytes, ss.PeakSampleBytes);
  this->AgreeToStop();
}

void Frame::ExchangePartials()
{
  const StepTimer timer(*this, Step::ExchangePartials);
  this->ReceivedPartials.clear();
  if (this->Ranks == 1 || this->Stopped)
  {
    return; // the small cells' partials are already where they are composited
  }
  const int N = this->Ranks;
  const PartialImage& pc = this->SmallPartials;
  std::vector<std::vector<PixelPartial>> partialsTo(N);
  const int64_t npix = static_cast<int64_t>(this->W) * this->H;
  for (int64_t p = 0; p < npix && !pc.Offsets.empty(); ++p)
  {
    const int64_t b = pc.Offsets[p], e = pc.Offsets[p + 1];
    if (b == e)
    {
      continue;
    }
    const int d = this->OwnerOf(static_cast<uint32_t>(p));
    for (int64_t k = b; k < e; ++k)
    {
      partialsTo[d].push_back({ static_cast<uint32_t>(p), pc.Partials[k] });
    }
    this->Row.PartialsSent += d != this->Rank ? e - b : 0;
  }
  this->Outbox.assign(N, Bytes());
  for (int d = 0; d < N; ++d)
  {
    PackPartials(partialsTo[d], this->Outbox[d]);
  }
  std::string err;
  if (!this->Exchange(this->Outbox, this->Inbox, err))
  {
    this->Fail("partial exchange: " + err);
  }
  std::vector<PixelPartial>& mine = this->ReceivedPartials;
  for (int s = 0; s < static_cast<int>(this->Inbox.size()); ++s)
  {
    const size_t before = mine.size();
    if (!UnpackPartials(this->Inbox[s].data(), this->Inbox[s].size(), npix, mine, err))
    {
      this->Fail("partials from rank " + std::to_string(s) + ": " + err);
      continue;
    }
    for (size_t k = before; k < mine.size(); ++k)
    {
      if (this->OwnerOf(mine[k].Pixel) != this->Rank)
      {
        this->Fail("partials from rank " + std::to_string(s) + " for pixel " +
          std::to_string(mine[k].Pixel) + " that this rank does not own");
        mine.resize(before);
        break;
      }
    }
    this->Row.PartialsReceived += s != this->Rank ? static_cast<int64_t>(mine.size() - before) : 0;
  }
}

void Frame::CompositePixels()
{
  const StepTimer timer(*this, Step::Composite);
  if (this->Stopped)
  {
    return;
  }
  int64_t overlaps = 0;
  if (this->Ranks == 1)
  {
    // Every pixel is this rank's, and its partials are already grouped by pixel.
    CompositeStats cs;
    CompositePartials(this->SmallPartials, *this->For, this->Out->RGBA, cs);
    overlaps = cs.Overlaps;
  }
  else
  {
    TileImage& own = this->OwnTile;
    const Rect ob = this->Assign.Bounds;
    own.X0 = ob.X0;
    own.Y0 = ob.Y0;
    own.X1 = ob.X1;
    own.Y1 = ob.Y1;
    const int ow = ob.X1 - ob.X0, oh = ob.Y1 - ob.Y0;
    const int64_t on = ow > 0 && oh > 0 ? static_cast<int64_t>(ow) * oh : 0;
    own.RGBA.assign(4 * static_cast<size_t>(on), 0.f);
    own.Mask.assign(static_cast<size_t>(on), 0);
    auto local = [&](int64_t p)
    { return static_cast<int64_t>(p / this->W - ob.Y0) * ow + (p % this->W - ob.X0); };
    // This rank's pixels' partials: received from the small cells' owners, and from the
    // large cells sampled here.
    std::vector<int64_t>& offsets = this->OwnOffsets;
    std::vector<Partial>& partials = this->OwnPartials;
    const PartialImage& lc = this->LargePartials;
    const bool large = lc.Offsets.size() == static_cast<size_t>(this->W) * this->H + 1;
    GroupBy<Partial>(
      on,
      [&](const auto& add)
      {
        for (const PixelPartial& pp : this->ReceivedPartials)
        {
          add(local(pp.Pixel), pp.P);
        }
        for (int y = ob.Y0; y < ob.Y1 && large; ++y)
        {
          for (int x = ob.X0; x < ob.X1; ++x)
          {
            const int64_t p = static_cast<int64_t>(y) * this->W + x;
            for (int64_t k = lc.Offsets[p]; k < lc.Offsets[p + 1]; ++k)
            {
              add(local(p), lc.Partials[k]);
            }
          }
        }
      },
      offsets,
      partials,
      this->Cursor);
    const TileAssignment& a = this->Assign;
    for (int y = ob.Y0; y < ob.Y1; ++y)
    {
      for (int x = ob.X0; x < ob.X1; ++x)
      {
        if (!a.Own[a.Grid.BlockOf(x, y)])
        {
          continue;
        }
        const int64_t l = static_cast<int64_t>(y - ob.Y0) * ow + (x - ob.X0);
        own.Mask[l] = 1;
        overlaps += CompositePixel(
          partials.data() + offsets[l], partials.data() + offsets[l + 1], &own.RGBA[4 * l]);
      }
    }
  }
  this->Row.OverlappingPartials = overlaps;
}

void Frame::CollectImage()
{
  const StepTimer timer(*this, Step::Collect);
  if (this->Ranks == 1 || this->Stopped)
  {
    return; // the image is already whole (or there is none)
  }
  std::vector<float>& image = this->Out->RGBA;
  auto paste = [&](const TileImage& t)
  {
    const int tw = t.X1 - t.X0;
    for (int y = t.Y0; y < t.Y1; ++y)
    {
      for (int x = t.X0; x < t.X1; ++x)
      {
        const size_t l = static_cast<size_t>(y - t.Y0) * tw + (x - t.X0);
        if (t.Mask[l])
        {
          std::memcpy(&image[4 * (static_cast<size_t>(y) * this->W + x)], &t.RGBA[4 * l], 16);
        }
      }
    }
  };
  const size_t npix = static_cast<size_t>(this->W) * this->H;
  const int collect = this->Options.CollectRank;
  const int root = collect >= 0 && collect < this->Ranks ? collect : -1;
  if (collect != -2)
  {
    Bytes tile;
    PackTile(this->OwnTile, tile);
    std::vector<Bytes> tiles;
    this->Gather(tile, tiles, root);
    if (root < 0 || root == this->Rank)
    {
      image.assign(4 * npix, 0.f);
      for (size_t s = 0; s < tiles.size(); ++s)
      {
        TileImage t;
        std::string err;
        if (!UnpackTile(tiles[s].data(), tiles[s].size(), this->W, this->H, t, err))
        {
          this->Fail("tile from rank " + std::to_string(s) + ": " + err);
          continue;
        }
        paste(t);
      }
      return;
    }
  }
  // Not collecting here: this rank's own tiles.
  image.assign(4 * npix, 0.f);
  paste(this->OwnTile);
}

void Frame::GatherStatistics()
{
  const double t0 = Now();
  RankStatistics& row = this->Row;
  row.TotalSeconds = t0 - this->StartSeconds;
  row.BusySeconds = row.TotalSeconds - this->CommSeconds;
  FrameStatistics& st = this->Out->Stats;
  st.Rank = this->Rank;
  st.Mode = this->Options.Mode;
  st.Integration = this->Options.Sampling.Integration;
  st.Threshold = this->Classify.Threshold;
  st.Depth = this->Assess.Depth;
  st.AutoSamples = this->Assess.AutoSamples;
  st.Samples = this->Assess.Samples;
  st.TargetError = this->Options.AutoSamples.TargetError;
  st.Width = this->W;
  st.Height = this->H;
  st.PerRank.assign(1, row);
  if (this->Ranks > 1)
  {
    Bytes mine;
    PackRaw(MessageKind::Stats, 1, &row, sizeof(row), mine);
    std::vector<Bytes> all;
    this->Gather(mine, all, -1);
    st.PerRank.assign(all.size(), RankStatistics());
    for (size_t s = 0; s < all.size(); ++s)
    {
      const uint8_t* p;
      size_t bytes;
      uint32_t count;
      std::string e;
      if (UnpackRaw(all[s].data(), all[s].size(), MessageKind::Stats, p, bytes, count, e) &&
        bytes == sizeof(RankStatistics))
      {
        std::memcpy(&st.PerRank[s], p, sizeof(RankStatistics));
      }
      else
      {
        this->Fail(
          "statistics from rank " + std::to_string(s) + ": " + (e.empty() ? "wrong size" : e));
      }
    }
    double failed = this->Failed ? 1.0 : 0.0;
    this->Reduce(&failed, 1, ReduceOp::Max);
    this->Out->Ok = failed == 0.0;
  }
  else
  {
    this->Out->Ok = !this->Failed;
  }
  double busyMax = 0, busySum = 0;
  for (const RankStatistics& r : st.PerRank)
  {
    busyMax = std::max(busyMax, r.BusySeconds);
    busySum += r.BusySeconds;
  }
  st.LoadImbalance = busySum > 0 ? busyMax / (busySum / st.PerRank.size()) : 1.0;
  st.StatisticsSeconds = Now() - t0;
}

bool Frame::End()
{
  FrameResult& r = *this->Out;
  r.Aborted = this->Stopped;
  if (r.Aborted)
  {
    r.RGBA.clear();
  }
  else if (this->Options.Progress)
  {
    this->Options.Progress(1.0);
  }
  r.Error = this->Failed ? this->Error
                         : (r.Ok ? std::string() : std::string("the frame failed on another rank"));
  return r.Ok;
}

bool RenderFrame(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const ParallelFor& pfor,
  FrameResult& result)
{
  SelfCommunicator self;
  FrameOptions fo;
  fo.Sampling = options;
  Frame frame;
  return frame.Render(mesh, view, tf, fo, self, pfor, result);
}
} // namespace hvr
