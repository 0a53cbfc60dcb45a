// Hybrid mode's load balancing (paper sections 3.1 and 3.4) on in-process ranks: a zoom-in on
// one rank's piece, where object order leaves nearly all the work on that rank. The automatic
// threshold must classify the near cells large, the large cells must travel to the owners of
// the tiles they cover and be sampled there, and the per-rank work must come out balanced.
// Work is counted (samples and segments per rank), not timed, so the test is deterministic.
#include "HvrFrame.h"
#include "HvrTestUtil.h"
#include "HvrThreadComm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

namespace
{
using hvrtest::OwnedMesh;

// The tets of `m` owned by `rank`, with their points renumbered (a piece of its own).
OwnedMesh Piece(const OwnedMesh& m, const std::vector<int>& owner, int rank)
{
  OwnedMesh p;
  std::map<int64_t, int64_t> renum;
  for (size_t t = 0; t < owner.size(); ++t)
  {
    if (owner[t] != rank)
    {
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      const int64_t id = m.Tets[4 * t + k];
      auto it = renum.find(id);
      if (it == renum.end())
      {
        it = renum.emplace(id, static_cast<int64_t>(p.Scalars.size())).first;
        p.Points.insert(p.Points.end(), &m.Points[3 * id], &m.Points[3 * id] + 3);
        p.Scalars.push_back(m.Scalars[id]);
      }
      p.Tets.push_back(it->second);
    }
  }
  return p;
}

// The block [0, 1]^3 of 12^3 hexahedra (20736 tets) in columns over the x-y quadrants:
// n = 2: x < 1/2 on rank 0, the rest on rank 1; n = 3: quadrant (x, y < 1/2) on rank 0,
// x >= 1/2 on rank 1, the last quadrant on rank 2; n = 4: one quadrant each. Rank 0's column
// is the one the camera looks into.
struct Scene
{
  OwnedMesh Mesh;
  hvr::View View;
  hvr::TransferFunction TF;
  Scene()
  {
    const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
    this->Mesh = hvrtest::HexBlock(12,
      lo,
      hi,
      [](double x, double y, double z)
      { return 0.5 + 0.4 * std::sin(5 * x) * std::cos(4 * y) * std::sin(3 * z + 1); });
    // 0.3 above the top face, over the middle of the edge y = 0 of quadrant 0, looking down
    // (slightly off the axes): the block fills the upper half of the picture, nothing is
    // below the edge (so the work is not spread over the image: tiles dealt by area alone
    // would leave it on a few ranks), and what is in view lies within 0.35 of x = 0.25,
    // mostly in rank 0's column.
    hvr::Camera cam;
    cam.FocalPoint[0] = 0.25;
    cam.FocalPoint[1] = 0;
    cam.FocalPoint[2] = 0;
    cam.Position[0] = 0.27;
    cam.Position[1] = 0.03;
    cam.Position[2] = 1.3;
    cam.ViewAngle = 30;
    cam.Near = 0.01;
    cam.Far = 100;
    this->View.Set(cam, 64, 64);
    const int n = 256;
    std::vector<float> rgb(3 * n), op(n);
    for (int i = 0; i < n; ++i)
    {
      const float s = i / float(n - 1);
      rgb[3 * i] = s;
      rgb[3 * i + 1] = 0.5f;
      rgb[3 * i + 2] = 1 - s;
      op[i] = 0.8f * s;
    }
    this->TF.Set(0, 1, rgb, op, 0.1);
  }

  std::vector<OwnedMesh> Pieces(int n) const
  {
    const size_t nt = this->Mesh.Tets.size() / 4;
    std::vector<int> owner(nt);
    for (size_t t = 0; t < nt; ++t)
    {
      double c[2] = { 0, 0 };
      for (int k = 0; k < 4; ++k)
      {
        for (int a = 0; a < 2; ++a)
        {
          c[a] += this->Mesh.Points[3 * this->Mesh.Tets[4 * t + k] + a] / 4;
        }
      }
      const int qx = c[0] >= 0.5, qy = c[1] >= 0.5;
      owner[t] = n == 2 ? qx : n == 3 ? (qx ? 1 : 2 * qy) : qx + 2 * qy;
    }
    std::vector<OwnedMesh> pieces;
    for (int r = 0; r < n; ++r)
    {
      pieces.push_back(Piece(this->Mesh, owner, r));
    }
    return pieces;
  }
};

struct RunResult
{
  hvr::FrameStatistics Stats;
  std::vector<float> Image;
};

// One frame on n threaded ranks, the automatic threshold, 64 samples per ray, 16-pixel tiles.
RunResult Render(const Scene& scene, const std::vector<OwnedMesh>& pieces, hvr::Mode mode)
{
  const int n = static_cast<int>(pieces.size());
  std::vector<hvr::FrameResult> res(n);
  hvrtest::RunRanks(n,
    [&](int rank, hvrtest::ThreadComm& comm)
    {
      hvr::FrameOptions o;
      o.Mode = mode;
      o.Threshold = -1;
      o.Sampling.SamplesPerRay = 64;
      o.Sampling.TileSize = 16;
      hvr::Frame frame;
      frame.Render(
        pieces[rank].View(), scene.View, scene.TF, o, comm, hvr::SequentialFor(), res[rank]);
    });
  for (int r = 0; r < n; ++r)
  {
    EXPECT_TRUE(res[r].Ok) << res[r].Error;
  }
  return { res[0].Stats, res[0].RGBA };
}

// Slowest rank over the average, of a per-rank count.
template<typename Count>
double Imbalance(const hvr::FrameStatistics& st, Count count)
{
  double worst = 0, sum = 0;
  for (const hvr::RankStatistics& r : st.PerRank)
  {
    worst = std::max(worst, static_cast<double>(count(r)));
    sum += static_cast<double>(count(r));
  }
  return sum > 0 ? worst / (sum / st.PerRank.size()) : 1.0;
}

double Samples(const hvr::RankStatistics& r)
{
  return static_cast<double>(r.Sampling.Samples);
}

double Segments(const hvr::RankStatistics& r)
{
  return static_cast<double>(r.Sampling.Segments);
}
} // namespace

TEST(HybridBalancing, ZoomInSendsTheNearCellsAsLargeCellsToTheTileOwners)
{
  const Scene scene;
  ASSERT_TRUE(scene.View.IsValid());
  for (int n : { 2, 3, 4 })
  {
    const std::vector<OwnedMesh> pieces = scene.Pieces(n);
    const RunResult oo = Render(scene, pieces, hvr::Mode::ObjectOrder);
    const RunResult hy = Render(scene, pieces, hvr::Mode::Hybrid);
    ASSERT_EQ(static_cast<int>(hy.Stats.PerRank.size()), n);
    // Object order: nothing large, every sample taken on the cells' own rank; rank 0 takes
    // more than 90% of them (measured 97%).
    EXPECT_TRUE(std::isinf(oo.Stats.Threshold));
    EXPECT_EQ(oo.Stats.Totals().LargeCells, 0);
    EXPECT_EQ(oo.Stats.Totals().LargeCellSamples, 0);
    EXPECT_GT(Samples(oo.Stats.PerRank[0]), 0.9 * Samples(oo.Stats.Totals()));
    // Hybrid: the automatic threshold is finite (measured 127, 63, 31 at n = 2, 3, 4) and
    // most of rank 0's visible cells, the near ones, are large (measured 90-98%); some cells stay
    // small (the model does not degenerate into pure image order here).
    const hvr::RankStatistics& owner = hy.Stats.PerRank[0];
    EXPECT_TRUE(std::isfinite(hy.Stats.Threshold)) << "n=" << n;
    EXPECT_GT(owner.LargeCells, owner.Cells.Visible / 2) << "n=" << n;
    EXPECT_GT(hy.Stats.Totals().SmallCells, 0) << "n=" << n;
    EXPECT_GT(owner.LargeCellsSent, 0) << "n=" << n;
    // The samples move: on every other rank most of the work is large cells received for
    // its tiles (measured 99-100%), and rank 0 keeps about its share of the samples
    // (measured 0.56, 0.31 and 0.31 of its object-order samples at n = 2, 3, 4).
    for (int r = 1; r < n; ++r)
    {
      const hvr::RankStatistics& other = hy.Stats.PerRank[r];
      EXPECT_GT(other.LargeCellsReceived, 0) << "n=" << n << " rank " << r;
      EXPECT_GT(other.LargeCellSamples, 0.8 * Samples(other)) << "n=" << n << " rank " << r;
    }
    EXPECT_LT(Samples(owner), (1.5 / n) * Samples(oo.Stats.PerRank[0])) << "n=" << n;
    // Balancing does not change the picture (TestDistributed.cxx: within 2/255).
    ASSERT_EQ(hy.Image.size(), oo.Image.size());
    double diff = 0;
    for (size_t i = 0; i < hy.Image.size(); ++i)
    {
      diff = std::max(diff, static_cast<double>(std::fabs(hy.Image[i] - oo.Image[i])));
    }
    EXPECT_LE(diff, 2.0 / 255) << "n=" << n;
  }
}

TEST(HybridBalancing, ZoomInWorkImbalanceIsFarBelowObjectOrders)
{
  // Imbalance = slowest rank's count / the average, of samples and of segments (the two
  // parts of the sampling work). Object order: about n (measured 1.94, 2.92, 3.89 at
  // n = 2, 3, 4). Hybrid: at most 1.4 (measured 1.06-1.21; with the tiles dealt by area
  // alone, not by the estimated work, 1.73-1.89), and at least 0.5 below object order's
  // (measured 0.85, 1.85, 2.68 below).
  const Scene scene;
  ASSERT_TRUE(scene.View.IsValid());
  for (int n : { 2, 3, 4 })
  {
    const std::vector<OwnedMesh> pieces = scene.Pieces(n);
    const RunResult oo = Render(scene, pieces, hvr::Mode::ObjectOrder);
    const RunResult hy = Render(scene, pieces, hvr::Mode::Hybrid);
    for (const auto& count :
      { std::make_pair("samples", &Samples), std::make_pair("segments", &Segments) })
    {
      const double ooImbalance = Imbalance(oo.Stats, count.second);
      const double hyImbalance = Imbalance(hy.Stats, count.second);
      std::cout << "n=" << n << " " << count.first << " imbalance: object order " << ooImbalance
                << ", hybrid " << hyImbalance << "\n";
      if (count.second == &Samples)
      {
        for (const RunResult* run : { &oo, &hy })
        {
          std::cout << "  samples per rank, " << hvr::ModeName(run->Stats.Mode) << ":";
          for (const hvr::RankStatistics& r : run->Stats.PerRank)
          {
            std::cout << " " << r.Sampling.Samples << " (large " << r.LargeCellSamples << ")";
          }
          std::cout << "\n";
        }
      }
      EXPECT_GT(ooImbalance, 0.9 * n) << "n=" << n << " " << count.first;
      EXPECT_LE(hyImbalance, 1.4) << "n=" << n << " " << count.first;
      EXPECT_LE(hyImbalance, ooImbalance - 0.5) << "n=" << n << " " << count.first;
    }
  }
}
