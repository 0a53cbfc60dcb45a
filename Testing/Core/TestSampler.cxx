#include "HvrFrame.h"
#include "HvrSampler.h"
#include "HvrTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
hvr::TransferFunction ConstantTF(float opacity, float unit, float r = 1, float g = 1, float b = 1)
{
  hvr::TransferFunction tf;
  std::vector<float> rgb = { r, g, b, r, g, b };
  tf.Set(0, 1, rgb, { opacity, opacity }, unit);
  return tf;
}

// Axis-aligned block for the exactness tests. With ParallelScale 1 and a 128 x 128 image the
// pixel centres sit at odd multiples of 1/128 from the axis; the block [-98/128, 98/128]^2 x
// [0, 196/128] is 4 x 4 x 4 hexahedra of edge 49/128: the internal faces at +-49/128 contain
// pixel centres (rays lie inside face planes) and, with 98 samples of 1/64 over the depth,
// samples 24 and 73 lie exactly on the internal faces z = 49/128 and 147/128.
constexpr double H = 49.0 / 128.0;
hvrtest::OwnedMesh AlignedBlock(bool shuffle)
{
  const double lo[3] = { -2 * H, -2 * H, 0 }, hi[3] = { 2 * H, 2 * H, 4 * H };
  return hvrtest::HexBlock(
    4, lo, hi, [](double, double, double) { return 0.5; }, shuffle, 11);
}

hvr::Camera AxisCamera()
{
  hvr::Camera cam;
  cam.Position[0] = 0;
  cam.Position[1] = 0;
  cam.Position[2] = -2;
  cam.FocalPoint[0] = 0;
  cam.FocalPoint[1] = 0;
  cam.FocalPoint[2] = 0;
  cam.ViewUp[0] = 0;
  cam.ViewUp[1] = 1;
  cam.ViewUp[2] = 0;
  cam.Parallel = true;
  cam.ParallelScale = 1.0;
  cam.Near = 0.5;
  cam.Far = 10;
  return cam;
}

hvr::SamplerOptions NoTermination(int samples)
{
  hvr::SamplerOptions o;
  o.SamplesPerRay = samples;
  o.TerminationOpacity = 2.f;
  return o;
}
} // namespace

TEST(Sampler, EverySampleOfAnAlignedHexBlockIsTakenExactlyOnce)
{
  for (bool shuffle : { false, true })
  {
    const auto mesh = AlignedBlock(shuffle);
    hvr::View view;
    ASSERT_TRUE(view.Set(AxisCamera(), 128, 128));
    const auto tf = ConstantTF(0.5f, 1.f);
    hvr::FrameResult res;
    for (int threads : { 1, 2 })
    {
      ASSERT_TRUE(
        hvr::RenderFrame(mesh.View(), view, tf, NoTermination(98), hvr::ThreadFor(threads), res));
      const auto& st = res.Stats;
      const hvr::RankStatistics counts = st.Totals();
      // The sampled depth range is the block's: [2, 2 + 196/128], 98 samples of 1/64.
      EXPECT_EQ(st.Depth.Begin, 2.0);
      EXPECT_EQ(st.Depth.Step, 1.0 / 64);
      // Pixel centres inside: odd multiples of 1/128 in (-98/128, 98/128): 98 per axis.
      EXPECT_EQ(counts.Sampling.Samples, 98LL * 98 * 98) << "shuffle " << shuffle;
      EXPECT_GT(counts.Sampling.ExactTests, 0); // the degenerate cases did go through them
      EXPECT_EQ(counts.OverlappingPartials, 0);
      EXPECT_EQ(counts.Cells.Total, 64 * 12);
      EXPECT_EQ(counts.Cells.Invalid, 0);
    }
  }
}

TEST(Sampler, SamplesOnFacePlanesThroughTheEyeAreTakenExactlyOnce)
{
  // Perspective rays that lie in internal face planes through the eye (the hexahedra's
  // diagonal planes): rounding puts their sample points on either side of the
  // plane, so the two cells sharing the face take alternate samples. Every sample inside the
  // block must still be taken exactly once: the count equals an independent count of the
  // sample points inside the box, and no two partials of a pixel overlap.
  const double lo[3] = { -0.5, -0.5, 1.5 }, hi[3] = { 0.5, 0.5, 2.5 };
  const auto mesh = hvrtest::HexBlock(4, lo, hi, [](double, double, double) { return 0.5; });
  hvr::Camera cam;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  cam.ViewAngle = 30;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 96, 96));
  const int S = 16000; // measured: rays near (92, 3) in a diagonal plane took samples twice
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(
    mesh.View(), view, ConstantTF(0.01f, 1.f), NoTermination(S), hvr::SequentialFor(), res))
    << res.Error;
  const hvr::DepthSampling& ds = res.Stats.Depth;
  int64_t inside = 0;
  for (int py = 0; py < 96; ++py)
  {
    for (int px = 0; px < 96; ++px)
    {
      for (int k = 0; k < ds.Count; ++k)
      {
        const double z = ds.Depth(k), x = view.RayA(px) * z, y = view.RayB(py) * z;
        inside += x > lo[0] && x < hi[0] && y > lo[1] && y < hi[1] && z > lo[2] && z < hi[2];
      }
    }
  }
  EXPECT_EQ(res.Stats.Totals().Sampling.Samples, inside);
  EXPECT_EQ(res.Stats.Totals().OverlappingPartials, 0);
}

TEST(Sampler, DuplicateCellsAreRenderedAndReported)
{
  // A mesh with every cell twice (e.g. a .pvtu whose pieces each hold the whole grid) is not
  // conforming: the picture is still made, and the overlap is counted for a warning.
  auto mesh = AlignedBlock(false);
  const size_t n = mesh.Tets.size();
  for (size_t i = 0; i < n; ++i)
  {
    mesh.Tets.push_back(mesh.Tets[i]);
  }
  hvr::View view;
  ASSERT_TRUE(view.Set(AxisCamera(), 128, 128));
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(
    mesh.View(), view, ConstantTF(0.5f, 1.f), NoTermination(98), hvr::SequentialFor(), res))
    << res.Error;
  EXPECT_GE(res.Stats.Totals().OverlappingPartials, 98 * 98);
  EXPECT_EQ(res.Stats.Totals().Sampling.Samples, 2LL * 98 * 98 * 98);
}

TEST(Sampler, OrthographicBlockMatchesBeerLambert)
{
  const auto mesh = AlignedBlock(false);
  hvr::View view;
  ASSERT_TRUE(view.Set(AxisCamera(), 128, 128));
  const float a = 0.8f, u = 0.5f;
  const auto tf = ConstantTF(a, u, 1.0f, 0.5f, 0.25f);
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, NoTermination(98), hvr::ThreadFor(2), res));
  const double L = 4 * H;
  const float expected = static_cast<float>(1 - std::exp(-a / u * L));
  int inside = 0;
  for (int py = 0; py < 128; ++py)
  {
    for (int px = 0; px < 128; ++px)
    {
      const double x = view.RayA(px), y = view.RayB(py);
      const float* p = &res.RGBA[4 * (py * 128 + px)];
      if (std::fabs(x) < 2 * H && std::fabs(y) < 2 * H)
      {
        ++inside;
        ASSERT_NEAR(p[3], expected, 1e-4f) << px << "," << py;
        ASSERT_NEAR(p[0], expected * 1.0f, 1e-4f);
        ASSERT_NEAR(p[1], expected * 0.5f, 1e-4f);
        ASSERT_NEAR(p[2], expected * 0.25f, 1e-4f);
      }
      else
      {
        ASSERT_EQ(p[3], 0.f) << px << "," << py;
      }
    }
  }
  EXPECT_EQ(inside, 98 * 98);
}

namespace
{
// Length of the ray p(z) = (a z, b z, z) (view space, eye at the origin) inside the box,
// counted from view depth zstart on.
double PerspectiveLength(double a, double b, const double lo[3], const double hi[3], double zstart)
{
  const double d[3] = { a, b, 1 };
  double t0 = zstart, t1 = 1e30;
  for (int i = 0; i < 3; ++i)
  {
    if (d[i] == 0)
    {
      if (0 < lo[i] || 0 > hi[i])
      {
        return 0;
      }
      continue;
    }
    double ta = lo[i] / d[i], tb = hi[i] / d[i];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? (t1 - t0) * std::sqrt(a * a + b * b + 1) : 0;
}

void CheckPerspectiveBlock(const hvr::Camera& cam,
  const double lo[3],
  const double hi[3],
  int S,
  double tolerance)
{
  // Block in world = view coordinates (camera at the origin looking down +z, up +y means
  // right = -x: build the view-space box accordingly).
  auto mesh = hvrtest::HexBlock(6, lo, hi, [](double, double, double) { return 0.5; });
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 48, 40));
  const float a = 0.6f, u = 1.f;
  const auto tf = ConstantTF(a, u);
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, NoTermination(S), hvr::ThreadFor(2), res));
  const double vlo[3] = { -hi[0], lo[1], lo[2] }, vhi[3] = { -lo[0], hi[1], hi[2] };
  double worst = 0;
  for (int py = 0; py < 40; ++py)
  {
    for (int px = 0; px < 48; ++px)
    {
      const double L = PerspectiveLength(view.RayA(px), view.RayB(py), vlo, vhi, cam.Near);
      const double expected = 1 - std::exp(-a / u * L);
      worst = std::max(worst, std::fabs(res.RGBA[4 * (py * 48 + px) + 3] - expected));
    }
  }
  EXPECT_LT(worst, tolerance);
}
} // namespace

TEST(Sampler, PerspectiveBlockMatchesBeerLambert)
{
  hvr::Camera cam;
  cam.ViewAngle = 40;
  cam.Near = 0.1;
  cam.Far = 100;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  const double lo[3] = { -0.7, -0.6, 2 }, hi[3] = { 0.5, 0.55, 3.2 };
  CheckPerspectiveBlock(cam, lo, hi, 4000, 1e-3);
}

TEST(Sampler, CameraInsideTheBlockStartsAtTheNearPlane)
{
  hvr::Camera cam;
  cam.ViewAngle = 60;
  cam.Near = 0.05;
  cam.Far = 100;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  const double lo[3] = { -1, -1.1, -1 }, hi[3] = { 1.2, 1, 1.3 };
  CheckPerspectiveBlock(cam, lo, hi, 4000, 1e-3);
}

TEST(Sampler, ScalarIsInterpolatedLinearlyInWorldSpace)
{
  // s = x + 2y + 3z is reproduced exactly by the piecewise-linear interpolation; a ramp
  // opacity makes the picture depend on it. Compare with Beer-Lambert over the exact
  // integral of tau(s(p)) along each ray.
  const double lo[3] = { -0.5, -0.5, 1.5 }, hi[3] = { 0.5, 0.5, 2.5 };
  auto f = [](double x, double y, double z) { return 0.1 * (x + 2 * y + 3 * z); };
  auto mesh = hvrtest::HexBlock(3, lo, hi, f);
  // Scalars from 0.1*(-1.5 + 4.5) = 0.3 to 0.1*(1.5 + 7.5) = 0.9; opacity = s on [0, 1].
  hvr::TransferFunction tf;
  std::vector<float> rgb(3 * 1001, 1.f), op(1001);
  for (int i = 0; i <= 1000; ++i)
  {
    op[i] = i / 1000.f;
  }
  ASSERT_TRUE(tf.Set(0, 1, rgb, op, 1.0));
  hvr::Camera cam;
  cam.ViewAngle = 30;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  cam.Near = 0.1;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 32, 32));
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, NoTermination(3000), hvr::ThreadFor(2), res));
  double worst = 0;
  for (int py = 0; py < 32; ++py)
  {
    for (int px = 0; px < 32; ++px)
    {
      // Integrate numerically with many steps (view x = -world x).
      const double a = view.RayA(px), b = view.RayB(py);
      double optical = 0;
      const int n = 20000;
      for (int i = 0; i < n; ++i)
      {
        const double z = 1.5 + (i + 0.5) / n;
        const double x = -a * z, y = b * z;
        if (x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1])
        {
          continue;
        }
        optical += f(x, y, z) * std::sqrt(a * a + b * b + 1) / n;
      }
      const double expected = 1 - std::exp(-optical);
      worst = std::max(worst, std::fabs(res.RGBA[4 * (py * 32 + px) + 3] - expected));
    }
  }
  EXPECT_LT(worst, 2e-3);
}

TEST(Sampler, CullingCountsFrustumOpacityAndInvalidCells)
{
  hvrtest::OwnedMesh m;
  m.Points = {
    0,
    0,
    2,
    0.2,
    0,
    2,
    0,
    0.2,
    2,
    0,
    0,
    2.2, // 0-3: tet 0, in view, visible
    50,
    0,
    2,
    50.2,
    0,
    2,
    50,
    0.2,
    2,
    50,
    0,
    2.2, // 4-7: tet 1, far to the side
    0,
    0,
    3,
    0.2,
    0,
    3,
    0,
    0.2,
    3,
    0,
    0,
    3.2, // 8-11: tet 2, transparent scalar
    0,
    0,
    4,
    0.3,
    0.3,
    4,
    0.6,
    0.6,
    4,
    0.1,
    0.2,
    4, // 12-15: tet 3, flat (zero volume)
    0,
    0,
    2.5 // 16: NaN scalar, used by tet 5
  };
  m.Scalars = { 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, std::nanf("") };
  m.Tets = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 99, 0, 1, 2, 16 };
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, std::vector<float>(12, 1.f), { 0.f, 0.f, 0.f, 1.f }, 1.0));
  hvr::Camera cam;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  cam.ViewAngle = 30;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 64, 64));
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(m.View(), view, tf, NoTermination(100), hvr::SequentialFor(), res));
  const auto& c = res.Stats.Totals().Cells;
  EXPECT_EQ(c.Total, 6);
  EXPECT_EQ(c.CulledFrustum, 1);
  EXPECT_EQ(c.CulledOpacity, 1);
  EXPECT_EQ(c.Degenerate, 1);
  EXPECT_EQ(c.BadIds, 1);
  EXPECT_EQ(c.NonFinite, 1);
  EXPECT_EQ(c.Invalid, 3);
  EXPECT_EQ(c.Visible, 1);
  EXPECT_EQ(res.Stats.Totals().Sampling.CellsSampled, 1);
  EXPECT_GT(res.Stats.Totals().Sampling.Samples, 0);
}

TEST(Sampler, EarlyTerminationAndDepthLimit)
{
  const auto mesh = AlignedBlock(false);
  hvr::View view;
  ASSERT_TRUE(view.Set(AxisCamera(), 128, 128));
  const auto tf = ConstantTF(1.f, 0.05f); // very opaque
  hvr::SamplerOptions o = NoTermination(98);
  hvr::FrameResult full, ert, limited;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, o, hvr::SequentialFor(), full));
  o.TerminationOpacity = 0.99f;
  ASSERT_TRUE(hvr::RenderFrame(mesh.View(), view, tf, o, hvr::SequentialFor(), ert));
  EXPECT_LT(ert.Stats.Totals().Sampling.Samples, full.Stats.Totals().Sampling.Samples / 4);
  EXPECT_EQ(ert.Stats.Totals().Sampling.TerminatedRays, 98 * 98);
  // Opaque geometry at view depth 2.25: only samples with depth <= 2.25 (16 of them).
  std::vector<float> limit(128 * 128, 2.25f);
  o = NoTermination(98);
  o.DepthLimit = limit.data();
  ASSERT_TRUE(
    hvr::RenderFrame(mesh.View(), view, ConstantTF(0.1f, 1.f), o, hvr::SequentialFor(), limited));
  EXPECT_EQ(limited.Stats.Totals().Sampling.Samples, 98LL * 98 * 16);
}

TEST(Sampler, SampleStorageDoesNotGrowWithSamplesPerRay)
{
  const double lo[3] = { -0.5, -0.5, 1.5 }, hi[3] = { 0.5, 0.5, 2.5 };
  auto mesh = hvrtest::HexBlock(4, lo, hi, [](double, double, double) { return 0.5; });
  hvr::Camera cam;
  cam.Position[2] = 0;
  cam.FocalPoint[2] = 1;
  hvr::View view;
  ASSERT_TRUE(view.Set(cam, 96, 96));
  const auto tf = ConstantTF(0.05f, 1.f);
  int64_t bytes[2];
  int i = 0;
  for (int S : { 1000, 16000 })
  {
    hvr::FrameResult res;
    ASSERT_TRUE(
      hvr::RenderFrame(mesh.View(), view, tf, NoTermination(S), hvr::SequentialFor(), res))
      << res.Error;
    bytes[i++] = res.Stats.Totals().Sampling.PeakSampleBytes;
  }
  // Bounded by the brick size (tile^2 x chunk depth segments), not by S.
  const int64_t bound = 2LL * 32 * 32 * 128 * 20 + 32 * 32 * 64;
  EXPECT_LE(bytes[0], bound);
  EXPECT_LE(bytes[1], bound);
}

TEST(Sampler, EmptyMeshAndZeroSizeImage)
{
  hvrtest::OwnedMesh m;
  hvr::View view;
  EXPECT_FALSE(view.Set(AxisCamera(), 0, 10));
  ASSERT_TRUE(view.Set(AxisCamera(), 8, 8));
  hvr::FrameResult res;
  ASSERT_TRUE(hvr::RenderFrame(
    m.View(), view, ConstantTF(1, 1), NoTermination(10), hvr::SequentialFor(), res));
  EXPECT_EQ(res.Stats.Totals().Sampling.Samples, 0);
  ASSERT_EQ(res.RGBA.size(), 8u * 8 * 4);
  for (float v : res.RGBA)
  {
    EXPECT_EQ(v, 0.f);
  }
}
