// The distributed scheme on in-process ranks (threads): same picture as one process, for
// both modes, several rank counts, spatial and random splits, seams on sample positions,
// empty pieces, a rank with everything culled, and malformed messages.
#include "HvrFrame.h"
#include "HvrTestUtil.h"
#include "HvrThreadComm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace
{
using hvrtest::OwnedMesh;

// The tets of `m` for which keep(t) is true, with points renumbered (each piece has its own
// numbering, as on separate ranks) in a shuffled order.
OwnedMesh Piece(const OwnedMesh& m, const std::function<bool(size_t)>& keep, unsigned seed)
{
  OwnedMesh p;
  p.CellScalars = m.CellScalars;
  std::map<int64_t, int64_t> renum;
  std::vector<int64_t> used;
  const size_t nt = m.Tets.size() / 4;
  for (size_t t = 0; t < nt; ++t)
  {
    if (!keep(t))
    {
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      const int64_t id = m.Tets[4 * t + k];
      if (!renum.count(id))
      {
        renum[id] = 0;
        used.push_back(id);
      }
    }
  }
  std::mt19937 rng(seed);
  std::shuffle(used.begin(), used.end(), rng);
  for (size_t i = 0; i < used.size(); ++i)
  {
    renum[used[i]] = static_cast<int64_t>(i);
    for (int c = 0; c < 3; ++c)
    {
      p.Points.push_back(m.Points[3 * used[i] + c]);
    }
    if (!m.CellScalars)
    {
      p.Scalars.push_back(m.Scalars[used[i]]);
    }
  }
  for (size_t t = 0; t < nt; ++t)
  {
    if (!keep(t))
    {
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      p.Tets.push_back(renum[m.Tets[4 * t + k]]);
    }
    if (m.CellScalars)
    {
      p.Scalars.push_back(m.Scalars[t]);
    }
  }
  return p;
}

double CentroidX(const OwnedMesh& m, size_t t)
{
  double x = 0;
  for (int k = 0; k < 4; ++k)
  {
    x += m.Points[3 * m.Tets[4 * t + k]];
  }
  return x / 4;
}

hvr::TransferFunction RampTF(float peak, float unit)
{
  hvr::TransferFunction tf;
  const int n = 256;
  std::vector<float> rgb(3 * n), op(n);
  for (int i = 0; i < n; ++i)
  {
    const float s = i / float(n - 1);
    rgb[3 * i] = s;
    rgb[3 * i + 1] = 0.5f;
    rgb[3 * i + 2] = 1 - s;
    op[i] = peak * s;
  }
  tf.Set(0, 1, rgb, op, unit);
  return tf;
}

struct RunResult
{
  std::vector<float> Image;
  double Samples = 0;
  double LoadImbalance = 0;
  int64_t Overlaps = 0;
  bool Ok = true;
  std::vector<std::string> Errors;
};

RunResult Distributed(const std::vector<OwnedMesh>& pieces,
  const hvr::View& view,
  const hvr::TransferFunction& tf,
  const hvr::SamplerOptions& so,
  hvr::FrameOptions dopt,
  const std::function<void(int, int, std::vector<uint8_t>&)>& corrupt = nullptr)
{
  RunResult run;
  const int n = static_cast<int>(pieces.size());
  std::vector<hvr::FrameResult> res(n);
  dopt.Sampling = so;
  hvrtest::RunRanks(
    n,
    [&](int rank, hvrtest::ThreadComm& comm)
    {
      hvr::Frame frame;
      frame.Render(pieces[rank].View(), view, tf, dopt, comm, hvr::SequentialFor(), res[rank]);
    },
    corrupt);
  run.Image = res[0].RGBA;
  for (int r = 0; r < n; ++r)
  {
    run.Ok = run.Ok && res[r].Ok;
    run.Errors.push_back(res[r].Error);
  }
  run.Samples = static_cast<double>(res[0].Stats.Totals().Sampling.Samples);
  run.LoadImbalance = res[0].Stats.LoadImbalance;
  run.Overlaps = res[0].Stats.Totals().OverlappingPartials;
  return run;
}

double MaxDiff(const std::vector<float>& a, const std::vector<float>& b)
{
  if (a.size() != b.size())
  {
    return 1e9;
  }
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    d = std::max(d, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return d;
}

hvr::Camera Perspective(double dist, const double focal[3])
{
  hvr::Camera c;
  c.FocalPoint[0] = focal[0];
  c.FocalPoint[1] = focal[1];
  c.FocalPoint[2] = focal[2];
  c.Position[0] = focal[0] + 0.35 * dist;
  c.Position[1] = focal[1] + 0.45 * dist;
  c.Position[2] = focal[2] + 1.0 * dist;
  c.ViewAngle = 30;
  c.Near = 0.01;
  c.Far = 100;
  return c;
}
} // namespace

TEST(Distributed, SamePictureAsOneProcess)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  auto f = [](double x, double y, double z)
  { return 0.5 + 0.4 * std::sin(5 * x) * std::cos(4 * y) * std::sin(3 * z + 1); };
  const OwnedMesh mesh = hvrtest::HexBlock(6, lo, hi, f);
  const auto tf = RampTF(0.8f, 0.1f);
  hvr::SamplerOptions so;
  so.SamplesPerRay = 200;
  so.TileSize = 16;
  const double centre[3] = { 0.5, 0.5, 0.5 }, corner[3] = { 0.3, 0.35, 0.4 };
  const std::vector<std::pair<std::string, hvr::Camera>> cams = { { "zoom-out",
                                                                    Perspective(3.3, centre) },
    { "mid-zoom", Perspective(1.7, centre) },
    { "zoom-in", Perspective(0.6, corner) } };
  double worst = 0;
  for (const auto& cam : cams)
  {
    hvr::View view;
    ASSERT_TRUE(view.Set(cam.second, 72, 64));
    hvr::FrameResult serial;
    ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, so, hvr::SequentialFor(), serial));
    for (int n : { 1, 2, 3, 4 })
    {
      for (bool randomSplit : { false, true })
      {
        std::vector<OwnedMesh> pieces;
        for (int r = 0; r < n; ++r)
        {
          pieces.push_back(Piece(
            mesh,
            [&](size_t t)
            {
              return randomSplit ? static_cast<int>((t * 2654435761u) % n) == r
                                 : std::min(n - 1, static_cast<int>(CentroidX(mesh, t) * n)) == r;
            },
            17 + r));
        }
        for (auto mode : { hvr::Mode::ObjectOrder, hvr::Mode::Hybrid })
        {
          for (double threshold : { -1.0, 0.0, std::numeric_limits<double>::infinity() })
          {
            if (mode == hvr::Mode::ObjectOrder && threshold != -1.0)
            {
              continue;
            }
            hvr::FrameOptions d;
            d.Mode = mode;
            d.Threshold = threshold;
            const RunResult run = Distributed(pieces, view, tf, so, d);
            ASSERT_TRUE(run.Ok) << run.Errors[0];
            EXPECT_EQ(run.Overlaps, 0);
            const double diff = MaxDiff(run.Image, serial.RGBA);
            worst = std::max(worst, diff);
            EXPECT_LE(diff, 2.0 / 255) << cam.first << " n=" << n << " random=" << randomSplit
                                       << " mode=" << int(mode) << " T=" << threshold;
          }
        }
      }
    }
  }
  std::cout << "max channel difference to one process: " << worst * 255 << "/255\n";
}

TEST(Distributed, ExactModeSamePictureAsOneRank)
{
  // Integration::Exact split over 1..4 ranks (spatially, where rank boundaries cut rays
  // between cells, and at random, where nearly every cell face along a ray is one), object
  // order and hybrid (automatic threshold, every cell large, none): the rays' pieces on the
  // ranks composite to the one-rank integral. Tolerance 2e-4 (1/20 of 1/255): partials travel
  // with 16-bit fixed-point colour and opacity (HvrWire.h: 7.6e-6 each), and a ray of the
  // random split has up to ~20 of them. Measured max 3.6e-5 (0.009/255).
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  auto f = [](double x, double y, double z)
  { return 0.5 + 0.4 * std::sin(5 * x) * std::cos(4 * y) * std::sin(3 * z + 1); };
  const OwnedMesh mesh = hvrtest::HexBlock(5, lo, hi, f);
  const auto tf = RampTF(0.8f, 0.1f);
  hvr::SamplerOptions so;
  so.Integration = hvr::Integration::Exact;
  so.SamplesPerRay = 64;
  so.TileSize = 16;
  so.TerminationOpacity = 2.f; // every piece of every ray on every rank
  const double centre[3] = { 0.5, 0.5, 0.5 }, corner[3] = { 0.3, 0.35, 0.4 };
  double worst = 0;
  for (const hvr::Camera& cam : { Perspective(1.7, centre), Perspective(0.6, corner) })
  {
    hvr::View view;
    ASSERT_TRUE(view.Set(cam, 56, 48));
    hvr::FrameResult serial;
    ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, so, hvr::SequentialFor(), serial));
    for (int n : { 1, 2, 3, 4 })
    {
      for (bool randomSplit : { false, true })
      {
        std::vector<OwnedMesh> pieces;
        for (int r = 0; r < n; ++r)
        {
          pieces.push_back(Piece(
            mesh,
            [&](size_t t)
            {
              return randomSplit ? static_cast<int>((t * 2654435761u) % n) == r
                                 : std::min(n - 1, static_cast<int>(CentroidX(mesh, t) * n)) == r;
            },
            31 + r));
        }
        for (double threshold : { -2.0, -1.0, 0.0, std::numeric_limits<double>::infinity() })
        {
          hvr::FrameOptions d;
          d.Mode = threshold == -2.0 ? hvr::Mode::ObjectOrder : hvr::Mode::Hybrid;
          d.Threshold = threshold == -2.0 ? -1.0 : threshold;
          const RunResult run = Distributed(pieces, view, tf, so, d);
          ASSERT_TRUE(run.Ok) << run.Errors[0];
          // 0: a ray through a cell edge used to get a ~1-ulp piece in a neighbouring cell,
          // inside the pieces around it, which on another rank made a partial counted as
          // overlapping (once per frame here: n = 2, 4 random, n = 3 spatial, object order).
          EXPECT_EQ(run.Overlaps, 0)
            << "n=" << n << " random=" << randomSplit << " T=" << threshold;
          const double diff = MaxDiff(run.Image, serial.RGBA);
          worst = std::max(worst, diff);
          EXPECT_LE(diff, 2e-4) << "n=" << n << " random=" << randomSplit << " T=" << threshold;
        }
      }
    }
  }
  std::cout << "exact mode: max channel difference to one rank: " << worst << " (" << worst * 255
            << "/255)\n";
}

TEST(Distributed, SeamsOnSamplePositionsAreTakenExactlyOnce)
{
  // The aligned block of the sampler tests, split between ranks exactly on the internal face
  // planes x = -49/128, 0, 49/128 that contain pixel centres and samples.
  const double H = 49.0 / 128.0;
  const double lo[3] = { -2 * H, -2 * H, 0 }, hi[3] = { 2 * H, 2 * H, 4 * H };
  const OwnedMesh mesh = hvrtest::HexBlock(4, lo, hi, [](double, double, double) { return 0.5; });
  hvr::Camera cam;
  cam.Position[2] = -2;
  cam.Parallel = true;
  cam.ParallelScale = 1;
  cam.Near = 0.5;
  cam.Far = 10;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 128, 128));
  hvr::TransferFunction tf;
  tf.Set(0, 1, std::vector<float>(6, 1.f), { 0.3f, 0.3f }, 1.0);
  hvr::SamplerOptions so;
  so.SamplesPerRay = 98;
  so.TerminationOpacity = 2;
  for (int n : { 2, 4 })
  {
    std::vector<OwnedMesh> pieces;
    for (int r = 0; r < n; ++r)
    {
      pieces.push_back(Piece(
        mesh,
        [&](size_t t) {
          return std::min(n - 1, static_cast<int>((CentroidX(mesh, t) + 2 * H) / (4 * H) * n)) == r;
        },
        3 + r));
    }
    for (double threshold : { -1.0, 0.0 })
    {
      hvr::FrameOptions d;
      d.Threshold = threshold;
      const RunResult run = Distributed(pieces, view, tf, so, d);
      ASSERT_TRUE(run.Ok) << run.Errors[0];
      EXPECT_EQ(run.Samples, 98.0 * 98 * 98) << "n=" << n << " T=" << threshold;
      EXPECT_EQ(run.Overlaps, 0);
    }
  }
}

TEST(Distributed, EmptyPiecesAndAllCulledRanksDoNotDeadlock)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const OwnedMesh mesh = hvrtest::HexBlock(3, lo, hi, [](double x, double, double) { return x; });
  const double centre[3] = { 0.5, 0.5, 0.5 };
  hvr::View view;
  ASSERT_TRUE(view.Set(Perspective(3.3, centre), 40, 40));
  const auto tf = RampTF(0.8f, 0.2f);
  hvr::SamplerOptions so;
  so.SamplesPerRay = 64;
  hvr::FrameResult serial;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, so, hvr::SequentialFor(), serial));
  // Rank 0 and 2 empty, rank 3 holds a copy of the mesh moved far out of view.
  OwnedMesh away = mesh;
  for (size_t i = 0; i < away.Points.size(); i += 3)
  {
    away.Points[i] += 100;
  }
  const std::vector<OwnedMesh> pieces = { OwnedMesh(), mesh, OwnedMesh(), away };
  for (auto mode : { hvr::Mode::ObjectOrder, hvr::Mode::Hybrid })
  {
    hvr::FrameOptions d;
    d.Mode = mode;
    const RunResult run = Distributed(pieces, view, tf, so, d);
    ASSERT_TRUE(run.Ok) << run.Errors[0];
    EXPECT_LE(MaxDiff(run.Image, serial.RGBA), 2.0 / 255);
  }
  // Nothing visible anywhere: every rank empty.
  const RunResult none = Distributed({ OwnedMesh(), OwnedMesh(), OwnedMesh() }, view, tf, so, {});
  ASSERT_TRUE(none.Ok);
  for (float v : none.Image)
  {
    ASSERT_EQ(v, 0.f);
  }
}

TEST(Distributed, MalformedMessagesFailTheFrameEverywhere)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const OwnedMesh mesh = hvrtest::HexBlock(3, lo, hi, [](double x, double, double) { return x; });
  const double centre[3] = { 0.5, 0.5, 0.5 };
  hvr::View view;
  ASSERT_TRUE(view.Set(Perspective(1.0, centre), 40, 40));
  const auto tf = RampTF(0.8f, 0.2f);
  hvr::SamplerOptions so;
  so.SamplesPerRay = 64;
  std::vector<OwnedMesh> pieces;
  for (int r = 0; r < 3; ++r)
  {
    pieces.push_back(Piece(
      mesh, [&](size_t t) { return static_cast<int>(t % 3) == r; }, r));
  }
  hvr::FrameOptions d;
  d.Threshold = 0; // everything large: large-cell and partial messages both travel
  const std::vector<std::pair<std::string, std::function<void(std::vector<uint8_t>&)>>> damage = {
    { "truncated", [](std::vector<uint8_t>& b) { b.resize(b.size() / 2); } },
    { "bad magic",
      [](std::vector<uint8_t>& b)
      {
        if (!b.empty())
          b[0] ^= 0xff;
      } },
    { "bad version",
      [](std::vector<uint8_t>& b)
      {
        if (b.size() > 4)
          b[4] = 9;
      } },
    { "empty", [](std::vector<uint8_t>& b) { b.clear(); } },
    { "extra bytes", [](std::vector<uint8_t>& b) { b.push_back(1); } },
  };
  for (const auto& dmg : damage)
  {
    const RunResult run = Distributed(pieces,
      view,
      tf,
      so,
      d,
      [&](int from, int to, std::vector<uint8_t>& b)
      {
        if (from == 1 && to == 2)
        {
          dmg.second(b);
        }
      });
    EXPECT_FALSE(run.Ok) << dmg.first;
    EXPECT_NE(run.Errors[2].find("rank 2: "), std::string::npos) << run.Errors[2];
    EXPECT_NE(run.Errors[2].find("from rank 1"), std::string::npos) << run.Errors[2];
    EXPECT_FALSE(run.Errors[0].empty());
  }
}

TEST(Distributed, AnAbortOnOneRankStopsEveryRankWithoutDeadlock)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const OwnedMesh mesh = hvrtest::HexBlock(6, lo, hi, [](double x, double, double) { return x; });
  const double centre[3] = { 0.5, 0.5, 0.5 };
  hvr::View view;
  ASSERT_TRUE(view.Set(Perspective(2.0, centre), 96, 80));
  const auto tf = RampTF(0.8f, 0.2f);
  for (int n : { 1, 3 })
  {
    std::vector<OwnedMesh> pieces;
    for (int r = 0; r < n; ++r)
    {
      pieces.push_back(Piece(
        mesh, [&](size_t t) { return static_cast<int>(t % n) == r; }, r));
    }
    for (double threshold : { -1.0, 0.0 })
    {
      std::vector<hvr::FrameResult> res(n);
      std::vector<std::vector<double>> progress(n);
      hvrtest::RunRanks(n,
        [&](int rank, hvrtest::ThreadComm& comm)
        {
          hvr::FrameOptions o;
          o.Sampling.SamplesPerRay = 64;
          o.Sampling.TileSize = 16;
          o.Threshold = threshold;
          int asked = 0;
          // The last rank asks to stop at its second check; the others never do.
          o.Abort = [&, rank]() { return rank == n - 1 && ++asked >= 2; };
          o.Progress = [&, rank](double f) { progress[rank].push_back(f); };
          hvr::Frame frame;
          frame.Render(pieces[rank].View(), view, tf, o, comm, hvr::SequentialFor(), res[rank]);
        });
      for (int r = 0; r < n; ++r)
      {
        EXPECT_TRUE(res[r].Ok) << res[r].Error;
        EXPECT_TRUE(res[r].Aborted) << "rank " << r << " of " << n << ", threshold " << threshold;
        EXPECT_TRUE(res[r].RGBA.empty());
        EXPECT_TRUE(std::is_sorted(progress[r].begin(), progress[r].end()));
        EXPECT_FALSE(progress[r].empty());
      }
    }
  }
  // Without an abort the progress reaches 1 and the picture is made.
  hvr::FrameOptions o;
  o.Sampling.SamplesPerRay = 64;
  std::vector<double> progress;
  o.Progress = [&](double f) { progress.push_back(f); };
  o.Abort = []() { return false; };
  hvr::SelfCommunicator self;
  hvr::Frame frame;
  hvr::FrameResult r;
  ASSERT_TRUE(frame.Render(mesh.View(), view, tf, o, self, hvr::SequentialFor(), r));
  EXPECT_FALSE(r.Aborted);
  EXPECT_EQ(r.RGBA.size(), 96u * 80 * 4);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back(), 1.0);
  EXPECT_GT(progress.size(), 5u); // waves of tiles in between
}

TEST(Wire, RoundTripsAndRejectsBadInput)
{
  std::vector<hvr::PixelPartial> ps = { { 5, { 0.25f, 0.5f, 0.125f, 0.75f, 0.25f, 0.75f } },
    { 99, { 0, 0, 0, 1, 0, 0 } } };
  hvr::Bytes b;
  hvr::PackPartials(ps, b);
  EXPECT_EQ(b.size(), sizeof(hvr::WireHeader) + 2 * hvr::WirePartialBytes);
  EXPECT_LE(hvr::WirePartialBytes, 24u);
  std::vector<hvr::PixelPartial> back;
  std::string err;
  ASSERT_TRUE(hvr::UnpackPartials(b.data(), b.size(), 100, back, err)) << err;
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].Pixel, 5u);
  EXPECT_EQ(back[0].P.ZStart, 0.25f);
  EXPECT_EQ(back[0].P.ZEnd, 0.75f);
  EXPECT_NEAR(back[0].P.G, 0.5f, 1e-5f);
  back.clear();
  EXPECT_FALSE(hvr::UnpackPartials(b.data(), b.size(), 50, back, err)); // pixel 99
  EXPECT_TRUE(back.empty());
  // Depths outside [0, 1], reversed or NaN.
  for (const auto& z : std::vector<std::pair<float, float>>{
         { -0.5f, 0.5f }, { 0.5f, 1.5f }, { 0.75f, 0.25f }, { std::nanf(""), 0.5f } })
  {
    std::vector<hvr::PixelPartial> bad = { { 5,
      { 0.25f, 0.5f, 0.125f, 0.75f, z.first, z.second } } };
    hvr::Bytes bb;
    hvr::PackPartials(bad, bb);
    EXPECT_FALSE(hvr::UnpackPartials(bb.data(), bb.size(), 100, back, err)) << z.first;
  }
  std::vector<hvr::LargeCell> noCells;
  EXPECT_FALSE(hvr::UnpackCells(b.data(), b.size(), noCells, err)); // wrong kind
  // Random bytes and every truncation: never accepted as something else, never a crash.
  std::mt19937 rng(1);
  for (size_t cut = 0; cut < b.size(); ++cut)
  {
    EXPECT_FALSE(hvr::UnpackPartials(b.data(), cut, 100, back, err));
  }
  for (int trial = 0; trial < 2000; ++trial)
  {
    hvr::Bytes junk(rng() % 80);
    for (auto& x : junk)
    {
      x = static_cast<uint8_t>(rng());
    }
    hvr::TileImage t;
    std::vector<hvr::LargeCell> cells;
    hvr::UnpackPartials(junk.data(), junk.size(), 100, back, err);
    hvr::UnpackCells(junk.data(), junk.size(), cells, err);
    hvr::UnpackTile(junk.data(), junk.size(), 10, 10, t, err);
  }
  hvr::TileImage t;
  t.X0 = 2;
  t.Y0 = 1;
  t.X1 = 4;
  t.Y1 = 2;
  t.RGBA = { 1, 2, 3, 4, 5, 6, 7, 8 };
  t.Mask = { 1, 0 };
  b.clear();
  hvr::PackTile(t, b);
  hvr::TileImage u;
  ASSERT_TRUE(hvr::UnpackTile(b.data(), b.size(), 10, 10, u, err)) << err;
  EXPECT_EQ(u.RGBA, t.RGBA);
  EXPECT_EQ(u.Mask, t.Mask);
  EXPECT_FALSE(hvr::UnpackTile(b.data(), b.size(), 3, 10, u, err)); // outside a 3-wide image
}

TEST(Tiles, BalanceTheCostNotTheArea)
{
  hvr::TileGrid g;
  g.Set(256, 256, 32); // 8 x 8 blocks
  std::vector<double> cost(g.Count(), 0.0);
  // All the work in the four blocks of one corner.
  for (int b : { 0, 1, 8, 9 })
  {
    cost[b] = 1e6;
  }
  for (int n : { 2, 3, 4 })
  {
    const auto owner = hvr::AssignTiles(g, cost, n, 1.0);
    std::vector<double> load(n, 0.0);
    std::vector<int> blocks(n, 0);
    for (int b = 0; b < g.Count(); ++b)
    {
      ASSERT_GE(owner[b], 0);
      ASSERT_LT(owner[b], n);
      load[owner[b]] += cost[b];
      ++blocks[owner[b]];
    }
    for (int r = 0; r < n; ++r)
    {
      EXPECT_GE(blocks[r], 1);
    }
    // With 4 heavy blocks and n <= 4 ranks, no rank gets more than ceil(4 / n) of them.
    const double worst = *std::max_element(load.begin(), load.end());
    EXPECT_LE(worst, 1e6 * std::ceil(4.0 / n) + 1e5) << n;
  }
}
