// The fast kernels against the reference ones kept beside them: the SIMD rasterizer must make
// exactly the reference's segments (every sample is decided exactly, so there is no
// tolerance), the SIMD sample kernel the reference's partials within float rounding. And the
// assessment's tight screen bounds must not lose a pixel whose centre a cell covers.
#include "HvrFrame.h"
#include "HvrRasterize.h"
#include "HvrSampleKernel.h"
#include "HvrTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

namespace
{
hvr::View RandomView(std::mt19937& rng, bool ortho, int w, int h)
{
  std::uniform_real_distribution<double> u(-1, 1);
  hvr::Camera cam;
  cam.Position[0] = 0.3 * u(rng);
  cam.Position[1] = 0.3 * u(rng);
  cam.Position[2] = -3 + 0.3 * u(rng);
  cam.FocalPoint[0] = 0.1 * u(rng);
  cam.FocalPoint[1] = 0.1 * u(rng);
  cam.FocalPoint[2] = 0;
  cam.ViewUp[0] = 0.2 * u(rng);
  cam.ViewUp[1] = 1;
  cam.ViewUp[2] = 0;
  cam.Parallel = ortho;
  cam.ParallelScale = 1.2;
  cam.ViewAngle = 40;
  cam.WindowCenter[0] = 0.2 * u(rng);
  cam.WindowCenter[1] = 0.2 * u(rng);
  cam.Near = 0.5;
  cam.Far = 10;
  hvr::View v;
  EXPECT_TRUE(v.Set(cam, w, h));
  return v;
}

using SegmentKey = std::tuple<uint32_t, int32_t, int32_t, float, float>;
std::vector<SegmentKey> Keys(const std::vector<hvr::Segment>& s)
{
  std::vector<SegmentKey> k;
  for (const auto& g : s)
  {
    k.emplace_back(g.Pixel, g.First, g.Last, g.Value, g.Slope);
  }
  std::sort(k.begin(), k.end());
  return k;
}

// Rasterizes every cell of `mesh` over the whole image (one tile) with both rasterizers.
void CompareRasterizers(const hvrtest::OwnedMesh& mesh,
  const hvr::View& view,
  int samples,
  std::mt19937& rng,
  int64_t& segments)
{
  const hvr::TetMesh m = mesh.View();
  std::vector<double> vp(mesh.Points.size());
  for (size_t i = 0; i < vp.size(); i += 3)
  {
    view.ToView(&mesh.Points[i], &vp[i]);
  }
  const hvr::DepthSampling ds = hvr::MakeDepthSampling(1.5, 4.5, samples);
  hvr::RasterTile tile;
  tile.W = view.Width();
  tile.H = view.Height();
  std::vector<int32_t> last(static_cast<size_t>(tile.W) * tile.H + hvr::RasterPadding, -1);
  std::uniform_int_distribution<int> lim(-1, samples - 1);
  for (size_t i = 0; i + hvr::RasterPadding < last.size(); ++i)
  {
    last[i] = rng() % 4 == 0 ? lim(rng) : samples - 1; // some rays stop at opaque geometry
  }
  tile.LastSample = last.data();
  std::vector<double> ra(tile.W + hvr::RasterPadding), rb(tile.H);
  for (int x = 0; x < tile.W + hvr::RasterPadding; ++x)
  {
    ra[x] = view.RayA(std::min(x, tile.W - 1));
  }
  for (int y = 0; y < tile.H; ++y)
  {
    rb[y] = view.RayB(y);
  }
  tile.RayA = ra.data();
  tile.RayB = rb.data();
  for (int64_t c = 0; c < m.NumberOfTets; ++c)
  {
    hvr::TetSetup t;
    if (!t.Init(m, vp.data(), c))
    {
      continue;
    }
    hvr::RasterCell rc;
    rc.X0 = 0;
    rc.Y0 = 0;
    rc.X1 = tile.W - 1;
    rc.Y1 = tile.H - 1;
    rc.K0 = rng() % 8;
    rc.K1 = samples - 1 - rng() % 8;
    std::vector<hvr::Segment> ref, fast;
    int64_t exactRef = 0, exactFast = 0;
    hvr::RasterizeCellReference(view, ds, t, rc, tile, ref, exactRef);
    hvr::RasterizeCell(view, ds, t, rc, tile, fast, exactFast);
    ASSERT_EQ(Keys(ref), Keys(fast)) << "cell " << c;
    segments += static_cast<int64_t>(ref.size());
  }
}
} // namespace

TEST(Kernels, SIMDRasterizerMakesTheReferenceSegments)
{
  std::mt19937 rng(7);
  const double lo[3] = { -0.8, -0.7, -0.6 }, hi[3] = { 0.7, 0.8, 0.9 };
  const auto mesh = hvrtest::HexBlock(
    3,
    lo,
    hi,
    [](double x, double y, double z) { return 0.5 + 0.3 * std::sin(3 * x + y - z); },
    true,
    5);
  int64_t segments = 0;
  for (bool ortho : { false, true })
  {
    for (int trial = 0; trial < 4; ++trial)
    {
      const hvr::View view = RandomView(rng, ortho, 37 + trial, 29);
      CompareRasterizers(mesh, view, 200 + 50 * trial, rng, segments);
    }
  }
  // Rays inside face planes (the aligned block seen along its axis): the exact tests decide.
  hvr::Camera cam;
  cam.Position[2] = -3;
  cam.Parallel = true;
  cam.ParallelScale = 1.0;
  cam.Near = 0.5;
  cam.Far = 10;
  hvr::View axis;
  ASSERT_TRUE(axis.Set(cam, 32, 32));
  const double blo[3] = { -0.5, -0.5, -0.5 }, bhi[3] = { 0.5, 0.5, 0.5 };
  CompareRasterizers(hvrtest::HexBlock(4, blo, bhi, [](double, double, double) { return 0.5; }),
    axis,
    64,
    rng,
    segments);
  EXPECT_GT(segments, 10000);
}

TEST(Kernels, SIMDSampleKernelMatchesTheReference)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  hvr::TransferFunction tf;
  const int n = 1024;
  std::vector<float> rgb(3 * n), op(n);
  for (int i = 0; i < n; ++i)
  {
    const float s = i / float(n - 1);
    rgb[3 * i] = s;
    rgb[3 * i + 1] = 0.5f + 0.5f * std::sin(20 * s);
    rgb[3 * i + 2] = 1 - s;
    op[i] = s > 0.3f ? 0.9f * s : 0.f;
  }
  ASSERT_TRUE(tf.Set(-1, 2, rgb, op, 0.05));
  double worst = 0;
  int64_t samples = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    // Segments of 1 .. 300 samples, contiguous or with gaps, the scalar rising or falling.
    std::vector<hvr::Segment> segs;
    int32_t k = static_cast<int32_t>(rng() % 50);
    const int count = 1 + static_cast<int>(rng() % 12);
    for (int i = 0; i < count; ++i)
    {
      const int32_t len = 1 + static_cast<int32_t>(rng() % (i % 3 == 0 ? 300 : 8));
      segs.push_back({ 0, k, k + len - 1, 3 * u(rng) - 1, (u(rng) - 0.5f) * 0.02f });
      k += len + (rng() % 4 == 0 ? 1 + static_cast<int32_t>(rng() % 5) : 0);
    }
    const float stop = trial % 2 ? 0.999f : 2.f;
    hvr::RayState a, b;
    a.Length = b.Length = 0.01f + 0.1f * u(rng);
    a.Samples = b.Samples = 8000;
    std::vector<hvr::Partial> pa, pb;
    const int64_t na = hvr::SampleRayReference(tf, segs.data(), count, stop, a, pa);
    const int64_t nb = hvr::SampleRay(tf, segs.data(), count, stop, b, pb);
    hvr::CloseRay(a, pa);
    hvr::CloseRay(b, pb);
    // A stop within rounding of the threshold may move by one sample.
    ASSERT_LE(std::abs(na - nb), 1) << "trial " << trial;
    ASSERT_EQ(pa.size(), pb.size()) << "trial " << trial;
    for (size_t i = 0; i < pa.size(); ++i)
    {
      EXPECT_EQ(pa[i].ZStart, pb[i].ZStart);
      EXPECT_LE(std::fabs(pa[i].ZEnd - pb[i].ZEnd), 1.f / a.Samples + 1e-7f);
      for (float hvr::Partial::*c :
        { &hvr::Partial::R, &hvr::Partial::G, &hvr::Partial::B, &hvr::Partial::A })
      {
        worst = std::max(worst, static_cast<double>(std::fabs(pa[i].*c - pb[i].*c)));
      }
    }
    samples += na;
  }
  std::cout << "SIMD kernel (" << hvr::SampleKernelTarget() << "): max difference " << worst
            << " over " << samples << " samples\n";
  EXPECT_LT(worst, 2e-5); // float rounding of exp and of the transmittance product
}

TEST(Kernels, BoundsCoverPixelCentresOnTheBoxEdges)
{
  // Tets with an edge along the (parallel) view direction a billionth of a world unit outside
  // a pixel centre, the rest of the tet on the centre's side: that pixel's ray runs inside the
  // tet along the whole edge, while the edge's screen position, rounded to float, falls on
  // the centre. The tight screen bounds (HvrAssess.cxx) must still include the pixel: the
  // sampler takes every sample a brute-force exact test over all pixels finds.
  hvr::Camera cam; // looking down -z: view x is world x
  cam.Position[2] = 4;
  cam.Parallel = true;
  cam.ParallelScale = 1.0;
  cam.Near = 0.5;
  cam.Far = 10;
  const int W = 64, H = 64;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, W, H));
  const double px = 2.0 / W;                                  // a pixel in world units
  auto centre = [&](int i) { return (2.0 * i + 1) / W - 1; }; // pixel centre i
  hvrtest::OwnedMesh m;
  auto tet = [&](const double(*v)[3])
  {
    for (int k = 0; k < 4; ++k)
    {
      m.Points.insert(m.Points.end(), v[k], v[k] + 3);
      m.Scalars.push_back(0.5f);
      m.Tets.push_back(static_cast<int64_t>(m.Tets.size()));
    }
  };
  for (int t = 0; t < 8; ++t)
  {
    const double x = centre(10 + 5 * t), y = centre(12 + 4 * t), e = 1e-9, z = -0.5 + 0.05 * t;
    // The edge just left, right, below or above the centre; the tet on the centre's side.
    const double sx = t % 4 == 0 ? 1 : (t % 4 == 1 ? -1 : 0);
    const double sy = t % 4 == 2 ? 1 : (t % 4 == 3 ? -1 : 0);
    const double ex = x - sx * e, ey = y - sy * e;
    const double v[4][3] = { { ex, ey, z },
      { ex, ey, z + 1 },
      { ex + sx * 3 * px + sy * 2 * px, ey + sy * 3 * px - sx * 2 * px, z + 0.5 },
      { ex + sx * 3 * px - sy * 2 * px, ey + sy * 3 * px + sx * 2 * px, z + 0.5 } };
    tet(v);
  }
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, std::vector<float>(6, 1.f), { 0.001f, 0.001f }, 1.0));
  hvr::SamplerOptions so;
  so.SamplesPerRay = 100;
  so.TerminationOpacity = 2.f;
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(m.View(), view, tf, so, hvr::SequentialFor(), res)) << res.Error;
  const hvr::DepthSampling& ds = res.Stats.Depth;
  std::vector<double> vp(m.Points.size());
  for (size_t i = 0; i < vp.size(); i += 3)
  {
    view.ToView(&m.Points[i], &vp[i]);
  }
  int64_t expected = 0, onEdges = 0;
  for (int64_t c = 0; c < m.View().NumberOfTets; ++c)
  {
    hvr::TetSetup t;
    ASSERT_TRUE(t.Init(m.View(), vp.data(), c));
    for (int py = 0; py < H; ++py)
    {
      for (int px2 = 0; px2 < W; ++px2)
      {
        for (int k = 0; k < ds.Count; ++k)
        {
          const double p[3] = { view.RayA(px2), view.RayB(py), ds.Depth(k) };
          const bool in = t.ExactInside(p);
          expected += in;
          onEdges += in && px2 == 10 + 5 * c && py == 12 + 4 * c;
        }
      }
    }
  }
  EXPECT_GT(onEdges, 8 * 30); // the rays just inside the edges do hold samples
  EXPECT_EQ(res.Stats.Totals().Sampling.Samples, expected);
}

namespace
{
using ExactKey = std::tuple<uint32_t, int32_t, float, float, float, float>;
std::vector<ExactKey> ExactKeys(const std::vector<hvr::ExactSegment>& s)
{
  std::vector<ExactKey> k;
  for (const auto& g : s)
  {
    k.emplace_back(g.Pixel, g.First, g.ZIn, g.ZOut, g.Value, g.Slope);
  }
  std::sort(k.begin(), k.end());
  return k;
}

// Rasterizes every cell of `mesh` for the exact integration with both rasterizers, into
// tiles of odd sizes (partial vectors at every row's end), some rays done, some stopped at a
// depth; returns the number of pieces.
int64_t CompareExactRasterizers(const hvrtest::OwnedMesh& mesh,
  const hvr::View& view,
  int samples,
  std::mt19937& rng)
{
  const hvr::TetMesh m = mesh.View();
  std::vector<double> vp(mesh.Points.size());
  for (size_t i = 0; i < vp.size(); i += 3)
  {
    view.ToView(&mesh.Points[i], &vp[i]);
  }
  const hvr::DepthSampling ds = hvr::MakeDepthSampling(1.5, 4.5, samples);
  std::vector<double> ra(view.Width() + hvr::RasterPadding), rb(view.Height());
  for (int x = 0; x < view.Width() + hvr::RasterPadding; ++x)
  {
    ra[x] = view.RayA(std::min(x, view.Width() - 1));
  }
  for (int y = 0; y < view.Height(); ++y)
  {
    rb[y] = view.RayB(y);
  }
  int64_t pieces = 0;
  const int T = 13; // tile edge
  for (int ty = 0; ty < view.Height(); ty += T)
  {
    for (int tx = 0; tx < view.Width(); tx += T)
    {
      hvr::RasterTile tile;
      tile.X0 = tx;
      tile.Y0 = ty;
      tile.W = std::min(T, view.Width() - tx);
      tile.H = std::min(T, view.Height() - ty);
      const size_t npix = static_cast<size_t>(tile.W) * tile.H;
      std::vector<int32_t> last(npix + hvr::RasterPadding, -1);
      std::vector<float> depth(npix); // exactly npix: the SIMD one must not read beyond
      std::uniform_real_distribution<float> z(1.0f, 5.0f);
      for (size_t i = 0; i < npix; ++i)
      {
        last[i] = rng() % 5 == 0 ? -1 : samples - 1;
        depth[i] = rng() % 3 == 0 ? z(rng) : std::numeric_limits<float>::infinity();
      }
      tile.LastSample = last.data();
      tile.RayA = ra.data();
      tile.RayB = rb.data();
      for (int64_t c = 0; c < m.NumberOfTets; ++c)
      {
        hvr::TetSetup t;
        if (!t.Init(m, vp.data(), c))
        {
          continue;
        }
        hvr::RasterCell rc;
        rc.X0 = tile.X0 + static_cast<int>(rng() % 3);
        rc.Y0 = tile.Y0;
        rc.X1 = tile.X0 + tile.W - 1;
        rc.Y1 = tile.Y0 + tile.H - 1 - static_cast<int>(rng() % 2);
        rc.K0 = 0;
        rc.K1 = samples - 1;
        const float* limits[2] = { nullptr, depth.data() };
        for (const float* limit : limits)
        {
          std::vector<hvr::ExactSegment> ref, fast;
          hvr::RasterizeCellExactReference(view, ds, t, rc, tile, limit, ref);
          hvr::RasterizeCellExact(view, ds, t, rc, tile, limit, fast);
          EXPECT_EQ(ExactKeys(ref), ExactKeys(fast)) << "cell " << c << " tile " << tx << "," << ty;
          pieces += static_cast<int64_t>(ref.size());
        }
      }
    }
  }
  return pieces;
}
} // namespace

// The SIMD exact rasterizer computes what the reference does, operation for operation: the
// same pieces to the bit (no tolerance), in perspective and parallel projection, on rays in
// the face planes of an aligned block and on the constant-scalar cells.
TEST(Kernels, SIMDExactRasterizerMakesTheReferencePieces)
{
  std::mt19937 rng(11);
  const double lo[3] = { -0.8, -0.7, -0.6 }, hi[3] = { 0.7, 0.8, 0.9 };
  const auto mesh = hvrtest::HexBlock(
    3,
    lo,
    hi,
    [](double x, double y, double z) { return 0.5 + 0.3 * std::sin(3 * x + y - z); },
    true,
    5);
  int64_t pieces = 0;
  for (bool ortho : { false, true })
  {
    for (int trial = 0; trial < 3; ++trial)
    {
      pieces += CompareExactRasterizers(mesh, RandomView(rng, ortho, 37 + trial, 29), 100, rng);
    }
  }
  hvr::Camera cam;
  cam.Position[2] = -3;
  cam.Parallel = true;
  cam.ParallelScale = 1.0;
  cam.Near = 0.5;
  cam.Far = 10;
  hvr::View axis;
  ASSERT_TRUE(axis.Set(cam, 32, 32));
  const double blo[3] = { -0.5, -0.5, -0.5 }, bhi[3] = { 0.5, 0.5, 0.5 };
  pieces += CompareExactRasterizers(
    hvrtest::HexBlock(4, blo, bhi, [](double, double, double) { return 0.5; }), axis, 64, rng);
  EXPECT_GT(pieces, 10000);
}
