// The renderer at the edges of its parameter space (issue 17, sections 1, 2 and 4): optical
// extremes (transparent, opaque, nearly opaque with long steps, unit distances 1e-9 and 1e9
// relative to the mesh, colours exactly 0 and 1, hundreds of control points, a transfer
// function whose range misses the data), sampling and precision (1, 2, 10^5 and the maximum
// samples per ray, 10^5 faint samples and segments against a long-double reference, early
// termination within its threshold) and data extremes (NaN, infinite and huge scalars, a
// constant field, cell data, duplicate and unused points, more tetrahedra than a process can
// index). Every picture is checked against a closed form (Beer-Lambert for a constant block,
// 1 - exp(-tau L) per slab for layered cell data), a brute-force integral written here, or the
// same frame of an equivalent mesh (the same cells without the bad ones, bit for bit); every
// bad input ends in a clear error or in cells left out and counted.
#include "HvrCompositor.h"
#include "HvrExactKernel.h"
#include "HvrFrame.h"
#include "HvrSampleKernel.h"
#include "HvrTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

namespace
{
using hvr::Integration;
constexpr Integration kModes[] = { Integration::Sampled, Integration::Exact };
const char* Name(Integration m)
{
  return m == Integration::Exact ? "exact" : "sampled";
}

// A transfer function over [lo, hi], linear from one end to the other in n table entries.
hvr::TransferFunction Ramp(double lo,
  double hi,
  const float c0[3],
  const float c1[3],
  float a0,
  float a1,
  double unit,
  int n = 2)
{
  hvr::TransferFunction tf;
  std::vector<float> rgb, op;
  for (int i = 0; i < n; ++i)
  {
    const float f = static_cast<float>(i) / static_cast<float>(n - 1);
    for (int c = 0; c < 3; ++c)
    {
      rgb.push_back(c0[c] + f * (c1[c] - c0[c]));
    }
    op.push_back(a0 + f * (a1 - a0));
  }
  EXPECT_TRUE(tf.Set(lo, hi, rgb, op, unit));
  return tf;
}

hvr::TransferFunction
TwoEnds(double lo, double hi, const float c0[3], const float c1[3], float a0, float a1, double unit)
{
  return Ramp(lo, hi, c0, c1, a0, a1, unit, 2);
}

hvr::TransferFunction Constant(float a, double unit, float r = 1, float g = 1, float b = 1)
{
  const float c[3] = { r, g, b };
  return TwoEnds(0, 1, c, c, a, a, unit);
}

// Orthographic view down +z from z = -2: pixel centres at odd multiples of 1/W from the axis
// (ParallelScale 1), the world x of a pixel is -RayA (right = dir x up = -x), its y RayB.
constexpr int kSize = 32;
hvr::View AxisView(int w = kSize, int h = kSize)
{
  hvr::Camera cam;
  cam.Position[2] = -2;
  cam.Parallel = true;
  cam.ParallelScale = 1.0;
  cam.Near = 0.5;
  cam.Far = 100;
  hvr::View view;
  EXPECT_TRUE(view.Set(cam, w, h));
  return view;
}

// The block [-1/2, 1/2]^2 x [0, depth] moved by (kDX, kDY) across the view, of n^3
// hexahedra (5 or 6 tets each) with scalars f(x - kDX, y - kDY, z). The shift keeps every
// pixel's ray out of the planes of the cells' faces (rays in a face plane are section 3's
// case, not this file's): a ray x - y or x + y = k/16 never meets a hexahedron's diagonal plane
// x -+ y = 0.013 -+ 0.007 + m/3.
constexpr double kDX = 0.013, kDY = 0.007;
hvrtest::OwnedMesh Block(int n,
  double depth,
  const std::function<double(double, double, double)>& f,
  bool shuffle = false)
{
  const double lo[3] = { -0.5 + kDX, -0.5 + kDY, 0 }, hi[3] = { 0.5 + kDX, 0.5 + kDY, depth };
  return hvrtest::HexBlock(
    n, lo, hi, [&](double x, double y, double z) { return f(x - kDX, y - kDY, z); }, shuffle, 3);
}

double Half(double, double, double)
{
  return 0.5;
}

// The block's own x and y (centred) of the ray of a pixel of AxisView.
double BlockX(const hvr::View& v, int px)
{
  return -v.RayA(px) - kDX;
}
double BlockY(const hvr::View& v, int py)
{
  return v.RayB(py) - kDY;
}

// Pixels of AxisView whose ray crosses the block's interior: 16 x 16 of 32^2.
bool Inside(const hvr::View& v, int px, int py)
{
  return std::fabs(BlockX(v, px)) < 0.5 && std::fabs(BlockY(v, py)) < 0.5;
}

hvr::SamplerOptions Options(Integration mode, int samples, float stop = 2.f)
{
  hvr::SamplerOptions o;
  o.Integration = mode;
  o.SamplesPerRay = samples;
  o.TerminationOpacity = stop;
  return o;
}

hvr::FrameResult Render(const hvr::TetMesh& mesh,
  const hvr::View& view,
  const hvr::TransferFunction& tf,
  const hvr::SamplerOptions& o)
{
  hvr::FrameResult res;
  EXPECT_TRUE(hvr::RenderFrame(mesh, view, tf, o, hvr::ThreadFor(2), res)) << res.Error;
  return res;
}

// Every value finite, 0 <= A <= 1 and 0 <= R, G, B <= A (premultiplied colours of [0, 1]),
// within a float rounding of A.
void ExpectPhysical(const std::vector<float>& rgba)
{
  for (size_t i = 0; i < rgba.size(); i += 4)
  {
    const float a = rgba[i + 3];
    ASSERT_TRUE(std::isfinite(a) && a >= 0.f && a <= 1.f) << "pixel " << i / 4 << ": A " << a;
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_TRUE(
        std::isfinite(rgba[i + c]) && rgba[i + c] >= 0.f && rgba[i + c] <= a * (1 + 1e-6f) + 1e-30f)
        << "pixel " << i / 4 << " channel " << c << ": " << rgba[i + c] << " over A " << a;
    }
  }
}

int64_t Samples(const hvr::FrameResult& r)
{
  return r.Stats.Totals().Sampling.Samples;
}
int64_t Pieces(const hvr::FrameResult& r)
{
  return r.Stats.Totals().Sampling.Pieces;
}
} // namespace

// ---- 1. Optical extremes ----------------------------------------------------------------

TEST(Extremes, TransparentTransferFunctionIsTheBackgroundWithoutSampling)
{
  // Opacity 0 everywhere (with colours): every cell is culled by the assessment, so nothing
  // is rasterized, sampled or integrated, and the picture is the background, exactly 0.
  const auto mesh = Block(4, 1.0, [](double x, double, double) { return 0.5 + x; });
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.f, 1.0, 0.3f, 0.6f, 0.9f);
  ASSERT_TRUE(tf.AllTransparent());
  for (Integration mode : kModes)
  {
    SCOPED_TRACE(Name(mode));
    const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, 128));
    const auto t = res.Stats.Totals();
    EXPECT_EQ(t.Cells.CulledOpacity, t.Cells.Total);
    EXPECT_EQ(t.Cells.Visible, 0);
    EXPECT_EQ(t.Sampling.CellsSampled, 0);
    EXPECT_EQ(t.Sampling.Segments, 0);
    EXPECT_EQ(t.Sampling.Samples, 0);
    EXPECT_EQ(t.Sampling.Pieces, 0);
    EXPECT_EQ(t.Sampling.Partials, 0);
    ASSERT_EQ(res.RGBA.size(), 4u * kSize * kSize);
    for (float v : res.RGBA)
    {
      ASSERT_EQ(v, 0.f);
    }
  }
}

TEST(Extremes, OpaqueTransferFunctionShowsTheFirstSurfaceAndStopsThere)
{
  // Opacity 1 at unit distance 1e-6 (tau = 10^6 per unit length: a sample slab of 1/128 has
  // tau L = 7800): every ray is opaque after its first sample or piece. The scalar
  // s = x + 1/2 changes across the image, not along a ray, so the picture is the colour
  // (s, 1 - s, 1/4) of the front face, A = 1 (tolerance: float rounding of the table's
  // interpolation, 1e-6). With early termination at 0.999 each ray takes one sample (one
  // piece) and stops; without it the picture is the same to float rounding.
  const auto mesh = Block(4, 1.0, [](double x, double, double) { return 0.5 + x; });
  const hvr::View view = AxisView();
  const float c0[3] = { 0, 1, 0.25f }, c1[3] = { 1, 0, 0.25f };
  const hvr::TransferFunction tf = TwoEnds(0, 1, c0, c1, 1.f, 1.f, 1e-6);
  for (Integration mode : kModes)
  {
    SCOPED_TRACE(Name(mode));
    const hvr::FrameResult ert = Render(mesh.View(), view, tf, Options(mode, 128, 0.999f));
    const hvr::FrameResult all = Render(mesh.View(), view, tf, Options(mode, 128));
    ExpectPhysical(ert.RGBA);
    ExpectPhysical(all.RGBA);
    int inside = 0;
    for (int py = 0; py < kSize; ++py)
    {
      for (int px = 0; px < kSize; ++px)
      {
        const float* p = &ert.RGBA[4 * (py * kSize + px)];
        const float* q = &all.RGBA[4 * (py * kSize + px)];
        if (!Inside(view, px, py))
        {
          ASSERT_EQ(p[3], 0.f);
          continue;
        }
        ++inside;
        const double s = 0.5 + BlockX(view, px);
        const double want[4] = { s, 1 - s, 0.25, 1 };
        for (int c = 0; c < 4; ++c)
        {
          ASSERT_NEAR(p[c], want[c], 1e-6) << px << "," << py << " channel " << c;
          ASSERT_NEAR(q[c], want[c], 1e-6) << px << "," << py << " channel " << c;
        }
      }
    }
    EXPECT_EQ(inside, 16 * 16);
    const auto t = ert.Stats.Totals().Sampling;
    EXPECT_EQ(t.TerminatedRays, inside);
    EXPECT_EQ(mode == Integration::Exact ? t.Pieces : t.Samples, inside);
    EXPECT_EQ(Samples(all), mode == Integration::Exact ? 0 : inside * 128LL);
  }
}

TEST(Extremes, UnitDistanceFrom1e9BelowTo1e9AboveTheMeshSize)
{
  // A constant block of depth 1 (the mesh's size) with opacity a = 0.7 and colour c at unit
  // distances u = 1e-9 and 1e9: tau L = a L / u per slab from 7e8 (opaque: alpha exactly 1,
  // the colour c exactly, no NaN however long the step) to 7e-10 for the whole ray (faint:
  // alpha = 1 - exp(-a / u), 7e-10, which a float transmittance rounds to 0). Both modes,
  // S = 1 (one step the length of the block), 2 and 64. Tolerance relative to the answer:
  // 1e-5 (the float table's tau a / u and float partials, each a few 6e-8; the faint end
  // must be relative, an absolute 1/255 would accept 0).
  const auto mesh = Block(3, 1.0, Half);
  const hvr::View view = AxisView();
  const float c[3] = { 0.9f, 0.5f, 0.2f };
  for (double u : { 1e-9, 1e9 })
  {
    const hvr::TransferFunction tf = Constant(0.7f, u, c[0], c[1], c[2]);
    const double alpha = -std::expm1(-static_cast<double>(static_cast<float>(0.7 / u)) * 1.0);
    for (Integration mode : kModes)
    {
      for (int S : { 1, 2, 64 })
      {
        SCOPED_TRACE(testing::Message() << Name(mode) << ", u " << u << ", S " << S);
        const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, S));
        ExpectPhysical(res.RGBA);
        double worst = 0;
        for (int py = 0; py < kSize; ++py)
        {
          for (int px = 0; px < kSize; ++px)
          {
            const float* p = &res.RGBA[4 * (py * kSize + px)];
            if (!Inside(view, px, py))
            {
              ASSERT_EQ(p[3], 0.f);
              continue;
            }
            worst = std::max(worst, std::fabs(p[3] - alpha) / alpha);
            for (int k = 0; k < 3; ++k)
            {
              worst = std::max(worst, std::fabs(p[k] - c[k] * alpha) / (c[k] * alpha));
            }
          }
        }
        EXPECT_LE(worst, 1e-5) << "alpha " << alpha;
      }
    }
  }
}

TEST(Extremes, NearlyOpaqueLongStepsStayFiniteAndBounded)
{
  // Opacity 1 - 1e-7 and 1 at unit distances 1e-3 .. 1e-40 with S = 1 and 2 (steps of half
  // the block or all of it: tau L up to 10^40, beyond float's range, so tau itself must not
  // become infinite: inf - inf in the table's interpolation is NaN), and a table entry above
  // 1 (clamped): no NaN, A = 1, colour <= A.
  const auto mesh = Block(3, 1.0, [](double x, double y, double z) { return 0.5 + x * y + z / 3; });
  const hvr::View view = AxisView();
  for (double u : { 1e-3, 1e-9, 1e-30, 1e-40 })
  {
    const float c0[3] = { 1, 1, 1 }, c1[3] = { 1, 0, 0 };
    const hvr::TransferFunction tf = TwoEnds(0, 1.5, c0, c1, 1.f - 1e-7f, 1.5f, u);
    for (Integration mode : kModes)
    {
      for (int S : { 1, 2 })
      {
        SCOPED_TRACE(testing::Message() << Name(mode) << ", u " << u << ", S " << S);
        const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, S));
        ExpectPhysical(res.RGBA);
        for (int py = 0; py < kSize; ++py)
        {
          for (int px = 0; px < kSize; ++px)
          {
            if (Inside(view, px, py))
            {
              ASSERT_NEAR(res.RGBA[4 * (py * kSize + px) + 3], 1.f, u < 1e-6 ? 0.f : 1e-6f);
            }
          }
        }
      }
    }
  }
}

TEST(Extremes, ColoursExactly0And1StayExact)
{
  // Colour (0, 1, 0): red and blue are exactly 0 (not a rounding above), green is the
  // opacity (the same weights summed, to float rounding 1e-6 of A), and A is Beer-Lambert
  // 1 - exp(-a D / u) (1e-5 relative: float tau and partials).
  const auto mesh = Block(3, 1.0, Half);
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.8f, 0.5, 0.f, 1.f, 0.f);
  const double alpha = -std::expm1(-static_cast<double>(0.8f / 0.5f));
  for (Integration mode : kModes)
  {
    for (int S : { 1, 7, 300 })
    {
      SCOPED_TRACE(testing::Message() << Name(mode) << ", S " << S);
      const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, S));
      for (int py = 0; py < kSize; ++py)
      {
        for (int px = 0; px < kSize; ++px)
        {
          const float* p = &res.RGBA[4 * (py * kSize + px)];
          ASSERT_EQ(p[0], 0.f);
          ASSERT_EQ(p[2], 0.f);
          ASSERT_NEAR(p[1], p[3], 1e-6 * p[3]);
          if (Inside(view, px, py))
          {
            ASSERT_NEAR(p[3], alpha, 1e-5 * alpha);
          }
        }
      }
    }
  }
}

namespace
{
// A transfer function of m control points at equidistant scalars 0 .. 1 (the table's
// entries fall on them: 10 entries per interval), opacities zig-zagging between 0.05 and 0.95
// and colours cycling, as nodes for the brute force below and as the renderer's table and
// model.
struct Nodes
{
  std::vector<double> X, V; // V: r, g, b, a per node
  void Eval(double s, double unit, double out[4]) const
  {
    const int m = static_cast<int>(this->X.size());
    s = std::min(std::max(s, 0.0), 1.0);
    const int i = std::min(static_cast<int>(s * (m - 1)), m - 2);
    const double f = (s - this->X[i]) / (this->X[i + 1] - this->X[i]);
    for (int c = 0; c < 4; ++c)
    {
      out[c] = this->V[4 * i + c] + f * (this->V[4 * i + 4 + c] - this->V[4 * i + c]);
    }
    out[3] /= unit;
  }
};

Nodes ZigZag(int m)
{
  Nodes n;
  for (int i = 0; i < m; ++i)
  {
    n.X.push_back(static_cast<double>(i) / (m - 1));
    n.V.insert(n.V.end(),
      { 0.5 + 0.5 * std::sin(0.37 * i),
        0.5 + 0.5 * std::cos(0.23 * i),
        (i % 7) / 6.0,
        i % 2 ? 0.95 : 0.05 });
  }
  return n;
}
} // namespace

TEST(Extremes, HundredsOfControlPointsMatchABruteForceIntegral)
{
  // 401 control points over the scalar range; the scalar is the depth into a block of depth
  // 1, so every ray crosses all 400 intervals. Reference: the ray integral
  // C = int c tau exp(-int tau), A = 1 - exp(-int tau) by the midpoint rule on 4e6 steps in
  // double (error ~1e-9). Exact mode within 2e-5 (float partials, 400 pieces per segment);
  // sampled mode at S = 4000 (10 samples per interval: the midpoint rule's error at the 400
  // kinks of tau and c, measured 2e-4) within 1e-3.
  const Nodes nodes = ZigZag(401);
  const double unit = 0.25;
  const int n = 4001;
  std::vector<float> rgb(3 * n), op(n);
  for (int i = 0; i < n; ++i)
  {
    double v[4];
    nodes.Eval(static_cast<double>(i) / (n - 1), 1.0, v);
    for (int c = 0; c < 3; ++c)
    {
      rgb[3 * i + c] = static_cast<float>(v[c]);
    }
    op[i] = static_cast<float>(v[3]);
  }
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, rgb, op, unit));
  ASSERT_TRUE(tf.SetModel(nodes.X, nodes.V));
  double ref[4] = { 0, 0, 0, 0 }, optical = 0;
  const int steps = 4000000;
  for (int i = 0; i < steps; ++i)
  {
    double v[4];
    nodes.Eval((i + 0.5) / steps, unit, v);
    const double d = v[3] / steps, t = std::exp(-optical) * -std::expm1(-d);
    for (int c = 0; c < 3; ++c)
    {
      ref[c] += t * v[c];
    }
    optical += d;
  }
  ref[3] = -std::expm1(-optical);
  const auto mesh = Block(3, 1.0, [](double, double, double z) { return z; });
  const hvr::View view = AxisView();
  for (Integration mode : kModes)
  {
    SCOPED_TRACE(Name(mode));
    const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, 4000));
    double worst = 0;
    for (int py = 0; py < kSize; ++py)
    {
      for (int px = 0; px < kSize; ++px)
      {
        if (Inside(view, px, py))
        {
          for (int c = 0; c < 4; ++c)
          {
            worst = std::max(worst, std::fabs(res.RGBA[4 * (py * kSize + px) + c] - ref[c]));
          }
        }
      }
    }
    std::printf("401 control points, %s: max error %.3g (A %.4f)\n", Name(mode), worst, ref[3]);
    EXPECT_LT(worst, mode == Integration::Exact ? 2e-5 : 1e-3);
  }
}

TEST(Extremes, TransferFunctionRangeMissingTheDataClampsToItsEnd)
{
  // Data 0.5 everywhere, transfer functions over [10, 11] and [-3, -2]: every scalar maps to
  // the end it lies beyond (VTK's clamping), so the block is Beer-Lambert of that end's
  // opacity and colour (1e-5 relative) in both modes; where that end is transparent (the
  // table's lower half), every cell is culled and nothing is sampled.
  const auto mesh = Block(3, 1.0, Half);
  const hvr::View view = AxisView();
  const float lo[3] = { 0.2f, 0.4f, 0.6f }, hi[3] = { 1, 0, 0 };
  struct Case
  {
    double Lo, Hi;
    float A0, A1;
    const float* C;
    float A;
  };
  for (const Case& k : { Case{ 10, 11, 0.6f, 0.f, lo, 0.6f },
         Case{ -3, -2, 0.f, 0.3f, hi, 0.3f },
         Case{ 10, 11, -1.f, 1.f, lo, 0.f } })
  {
    const hvr::TransferFunction tf = Ramp(k.Lo, k.Hi, lo, hi, k.A0, k.A1, 1.0, 64);
    const double alpha = -std::expm1(-static_cast<double>(k.A));
    for (Integration mode : kModes)
    {
      SCOPED_TRACE(testing::Message() << Name(mode) << ", range " << k.Lo << " .. " << k.Hi);
      const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, 50));
      if (k.A == 0)
      {
        EXPECT_EQ(res.Stats.Totals().Cells.Visible, 0);
        EXPECT_EQ(Samples(res) + Pieces(res), 0);
      }
      for (int py = 0; py < kSize; ++py)
      {
        for (int px = 0; px < kSize; ++px)
        {
          const float* p = &res.RGBA[4 * (py * kSize + px)];
          const double a = Inside(view, px, py) ? alpha : 0.0;
          ASSERT_NEAR(p[3], a, 1e-5 * a);
          for (int c = 0; c < 3; ++c)
          {
            ASSERT_NEAR(p[c], k.C[c] * a, 1e-5 * a);
          }
        }
      }
    }
  }
}

// ---- 2. Sampling and precision ------------------------------------------------------------

TEST(Extremes, OneTwoAndAHundredThousandSamplesPerRayUpToTheMaximum)
{
  // A constant block spanning the frame's depth range: whatever S, the slabs tile the block
  // and the picture is Beer-Lambert 1 - exp(-tau D) (1e-5: float tau, and the float weights
  // of S samples composited in double). The sample storage stays within the bound of
  // Sampler.SampleStorageDoesNotGrowWithSamplesPerRay at S = 10^5; S = MaxSamplesPerRay
  // renders (on one pixel), one more is a clear error.
  const auto mesh = Block(3, 1.0, Half);
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.9f, 0.4, 0.5f, 0.25f, 1.f);
  const double alpha = -std::expm1(-static_cast<double>(0.9f / 0.4f));
  const int64_t bound = 2LL * 32 * 32 * 128 * 20 + 32 * 32 * 64;
  for (int S : { 1, 2, 100000 })
  {
    SCOPED_TRACE(testing::Message() << "S " << S);
    const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(Integration::Sampled, S));
    EXPECT_EQ(Samples(res), 256LL * S);
    EXPECT_LE(res.Stats.Totals().Sampling.PeakSampleBytes, bound);
    for (int py = 0; py < kSize; ++py)
    {
      for (int px = 0; px < kSize; ++px)
      {
        const double a = Inside(view, px, py) ? alpha : 0.0;
        ASSERT_NEAR(res.RGBA[4 * (py * kSize + px) + 3], a, 1e-5) << px << "," << py;
        ASSERT_NEAR(res.RGBA[4 * (py * kSize + px)], 0.5 * a, 1e-5) << px << "," << py;
      }
    }
  }
  const hvr::View one = AxisView(1, 1);
  const hvr::FrameResult most =
    Render(mesh.View(), one, tf, Options(Integration::Sampled, hvr::MaxSamplesPerRay));
  EXPECT_EQ(Samples(most), hvr::MaxSamplesPerRay);
  EXPECT_NEAR(most.RGBA[3], alpha, 1e-5);
  for (Integration mode : kModes)
  {
    hvr::FrameResult res;
    EXPECT_FALSE(hvr::RenderFrame(
      mesh.View(), one, tf, Options(mode, hvr::MaxSamplesPerRay + 1), hvr::SequentialFor(), res));
    EXPECT_NE(res.Error.find("at most 1000000 samples per ray"), std::string::npos) << res.Error;
  }
}

namespace
{
// The front-to-back composite of samples (r, g, b, alpha) in long double: the reference the
// kernels' float weights and double accumulation are held to.
struct LongComposite
{
  long double C[3] = { 0, 0, 0 }, T = 1;
  void Add(const float c[3], long double alpha)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->C[k] += this->T * alpha * c[k];
    }
    this->T *= 1 - alpha;
  }
  long double A() const { return 1 - this->T; }
};

// Worst absolute and relative differences of (R, G, B, A) from the reference.
void Compare(const float got[4], const LongComposite& ref, double& absolute, double& relative)
{
  const long double want[4] = { ref.C[0], ref.C[1], ref.C[2], ref.A() };
  for (int c = 0; c < 4; ++c)
  {
    const double e = static_cast<double>(std::fabs(got[c] - want[c]));
    absolute = std::max(absolute, e);
    relative = std::max(relative, static_cast<double>(e / want[c]));
  }
}

// One partial's colour and opacity as a float[4].
void Pixel(const std::vector<hvr::Partial>& partials, float out[4])
{
  std::vector<hvr::Partial> p = partials;
  out[0] = out[1] = out[2] = out[3] = 0;
  hvr::CompositePixel(p.data(), p.data() + p.size(), out);
}
} // namespace

TEST(Extremes, AHundredThousandFaintSamplesAgainstALongDoubleReference)
{
  // 10^5 one-sample segments of tau L between 1e-9 and 6e-8 each (alpha below float's
  // resolution at 1: 1 - exp(-tau L) in float is 0 or one ulp), through both sample kernels:
  //  a) contiguous (one partial),                       total opacity ~3e-3;
  //  b) behind a first sample of opacity 1/2 (a float opacity of 1/2 cannot take a weight
  //     below 3e-8: all 10^5 would be lost, 0.38/255 here),
  //  c) with a gap after every segment (10^5 partials composited by CompositePixel), alone
  //     and behind the first sample of opacity 1/2 (a partial of its own: the compositor's
  //     sum must take the faint partials' shares behind it).
  // Against the long-double composite of the same samples (each sample's r, g, b, tau as the
  // table gives them, alpha = -expm1(-tau L)): the bound is 0.5/255 accumulated; the
  // faint end is held to 1e-4 of the answer (the float weights' rounding, 6e-8 each, and the
  // double sums are far below; a float transmittance made it 100%).
  const int n = 100000;
  hvr::TransferFunction tf;
  const std::vector<float> rgb = { 1.f, 0.2f, 0.f, 0.f, 0.8f, 1.f };
  ASSERT_TRUE(tf.Set(0, 1, rgb, { 0.f, 1.f }, 1.0)); // tau = s per unit length
  const float length = 6e-8f;                        // tau L = s 6e-8
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(1.f / 60, 1.f);
  struct Case
  {
    const char* Name;
    bool Front, Gaps;
  };
  for (const Case& k : { Case{ "contiguous", false, false },
         Case{ "behind 1/2", true, false },
         Case{ "with gaps", false, true },
         Case{ "with gaps, behind 1/2", true, true } })
  {
    std::vector<hvr::Segment> segs;
    int32_t at = 0;
    if (k.Front)
    {
      // Scalar 1, length ln 2: alpha 1/2 in a segment of its own, just before the faint ones.
      segs.push_back({ 0, at, at, 1.f, 0.f });
      at += k.Gaps ? 2 : 1;
    }
    for (int i = 0; i < n; ++i)
    {
      segs.push_back({ 0, at, at, u(rng), 0.f });
      at += k.Gaps ? 2 : 1;
    }
    for (bool fast : { false, true })
    {
      SCOPED_TRACE(testing::Message() << k.Name << (fast ? ", SampleRay" : ", reference"));
      hvr::RayState ray;
      ray.Samples = at;
      std::vector<hvr::Partial> closed;
      LongComposite want;
      int64_t taken = 0;
      // The front sample is long (a call of its own: one length per call), the rest faint.
      const size_t first = k.Front ? 1 : 0;
      for (size_t i = 0; i < segs.size(); ++i)
      {
        ray.Length = i < first ? static_cast<float>(std::log(2.0)) : length;
        float c[3], tau;
        tf.Lookup(segs[i].Value, c[0], c[1], c[2], tau);
        want.Add(c, -std::expm1(-static_cast<long double>(tau) * ray.Length));
      }
      auto run = [&](size_t from, size_t count)
      {
        const int32_t c = static_cast<int32_t>(count);
        return fast ? hvr::SampleRay(tf, segs.data() + from, c, 2.f, ray, closed)
                    : hvr::SampleRayReference(tf, segs.data() + from, c, 2.f, ray, closed);
      };
      if (first)
      {
        ray.Length = static_cast<float>(std::log(2.0));
        taken += run(0, first);
      }
      ray.Length = length;
      taken += run(first, segs.size() - first);
      hvr::CloseRay(ray, closed);
      EXPECT_EQ(taken, static_cast<int64_t>(segs.size()));
      EXPECT_EQ(closed.size(), k.Gaps ? segs.size() : 1u);
      float got[4];
      Pixel(closed, got);
      double absolute = 0, relative = 0;
      Compare(got, want, absolute, relative);
      // The faint samples' own share, without the front's 1/2: what a lost weight loses.
      const double faint = static_cast<double>(want.A()) - (k.Front ? 0.5 : 0.0);
      std::printf("10^5 faint samples, %s, %s: A %.6g (faint part %.3g), max error %.3g "
                  "(%.3g of the value, %.3g/255)\n",
        k.Name,
        fast ? "SampleRay" : "reference",
        static_cast<double>(want.A()),
        faint,
        absolute,
        relative,
        absolute * 255);
      EXPECT_LT(absolute, 0.5 / 255);
      EXPECT_LT(absolute, 1e-4 * faint);
    }
  }
}

TEST(Extremes, AHundredThousandFaintPiecesAgainstALongDoubleReference)
{
  // The exact kernel on 10^5 contiguous segments of constant scalar (tau L from 2e-10 to
  // 6e-8 each, random lengths), alone and behind an opaque-ish first segment (alpha 1/2),
  // against the long-double composite of the pieces' alpha = -expm1(-tau L) (the tau and
  // colour of the model at the scalar, the length of the float depths): 1e-4 of the faint
  // part, and 0.5/255.
  const int n = 100000;
  hvr::TransferFunction tf;
  const std::vector<float> rgb = { 1.f, 0.2f, 0.f, 0.f, 0.8f, 1.f };
  ASSERT_TRUE(tf.Set(0, 1, rgb, { 0.f, 1.f }, 1.0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.1f, 1.f), len(0.2f, 1.f);
  for (bool front : { false, true })
  {
    SCOPED_TRACE(front ? "behind 1/2" : "alone");
    std::vector<hvr::ExactSegment> segs;
    float z = 1.f;
    if (front)
    {
      const float z1 = z + static_cast<float>(std::log(2.0));
      segs.push_back({ 0, 0, z, z1, 1.f, 0.f });
      z = z1;
    }
    for (int i = 0; i < n; ++i)
    {
      const float z1 = z + 6e-8f * len(rng) * 64; // 6e-8 .. 6e-8 x 64: whole float steps at 2
      segs.push_back({ 0, i + 1, z, z1, u(rng) / 64, 0.f });
      z = z1;
    }
    LongComposite want;
    for (const hvr::ExactSegment& s : segs)
    {
      double v[4];
      tf.ModelValue(tf.ModelInterval(s.Value), s.Value, v);
      const float c[3] = {
        static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])
      };
      want.Add(c,
        -std::expm1(-static_cast<long double>(v[3]) *
          (static_cast<long double>(s.ZOut) - static_cast<long double>(s.ZIn))));
    }
    hvr::RayState ray;
    ray.Exact = true;
    ray.Length = 1.f;
    ray.DepthBegin = 1.0;
    ray.DepthScale = 1.0 / (z - 1.0);
    std::vector<hvr::Partial> closed;
    hvr::IntegrateRay(tf, segs.data(), static_cast<int32_t>(segs.size()), 2.f, ray, closed);
    hvr::CloseRay(ray, closed);
    ASSERT_EQ(closed.size(), 1u);
    float got[4];
    Pixel(closed, got);
    double absolute = 0, relative = 0;
    Compare(got, want, absolute, relative);
    const double faint = static_cast<double>(want.A()) - (front ? 0.5 : 0.0);
    std::printf("10^5 faint pieces, %s: A %.6g (faint part %.3g), max error %.3g (%.3g/255)\n",
      front ? "behind 1/2" : "alone",
      static_cast<double>(want.A()),
      faint,
      absolute,
      absolute * 255);
    EXPECT_LT(absolute, 0.5 / 255);
    EXPECT_LT(absolute, 1e-4 * faint);
  }
}

TEST(Extremes, EarlyTerminationChangesNoPixelByMoreThanItsThreshold)
{
  // A ray stopped once its opacity reaches t misses what lies behind, at most (1 - t) of
  // light of colour <= 1: every channel of every pixel is within 1 - t of the frame without
  // termination (plus 1e-6 for float rounding), in both modes, for t from 0.5 to 0.999. And
  // termination does happen (most rays stop; some pixel changes).
  const auto mesh = Block(6,
    1.0,
    [](double x, double y, double z)
    { return 0.5 + 0.45 * std::sin(4 * x + 1) * std::cos(3 * y) * std::cos(5 * z); });
  const hvr::View view = AxisView();
  const float c0[3] = { 1, 0.9f, 0.1f }, c1[3] = { 0.1f, 0.3f, 1 };
  const hvr::TransferFunction tf = TwoEnds(0, 1, c0, c1, 0.2f, 1.f, 0.05);
  for (Integration mode : kModes)
  {
    const hvr::FrameResult full = Render(mesh.View(), view, tf, Options(mode, 400));
    for (float t : { 0.5f, 0.9f, 0.99f, 0.999f })
    {
      SCOPED_TRACE(testing::Message() << Name(mode) << ", termination " << t);
      const hvr::FrameResult ert = Render(mesh.View(), view, tf, Options(mode, 400, t));
      double worst = 0;
      for (size_t i = 0; i < full.RGBA.size(); ++i)
      {
        worst = std::max(worst, static_cast<double>(std::fabs(full.RGBA[i] - ert.RGBA[i])));
      }
      std::printf(
        "termination %g, %s: max change %.3g (allowed %.3g)\n", t, Name(mode), worst, 1.0 - t);
      EXPECT_LE(worst, 1.0 - t + 1e-6);
      EXPECT_GT(ert.Stats.Totals().Sampling.TerminatedRays, 200);
      if (t == 0.5f)
      {
        EXPECT_GT(worst, 0.05); // the bound is not met by doing nothing
      }
    }
  }
}

// ---- 4. Data extremes ---------------------------------------------------------------------

namespace
{
// The mesh without the tets for which `drop` is true (the same points).
hvrtest::OwnedMesh Without(const hvrtest::OwnedMesh& m, const std::function<bool(int64_t)>& drop)
{
  hvrtest::OwnedMesh r = m;
  r.Tets.clear();
  r.Scalars = m.Scalars;
  std::vector<float> cells;
  for (size_t t = 0; t < m.Tets.size() / 4; ++t)
  {
    if (!drop(static_cast<int64_t>(t)))
    {
      r.Tets.insert(r.Tets.end(), m.Tets.begin() + 4 * t, m.Tets.begin() + 4 * t + 4);
      if (m.CellScalars)
      {
        cells.push_back(m.Scalars[t]);
      }
    }
  }
  if (m.CellScalars)
  {
    r.Scalars = cells;
  }
  return r;
}

void ExpectSamePicture(const hvr::FrameResult& a, const hvr::FrameResult& b)
{
  ASSERT_EQ(a.RGBA.size(), b.RGBA.size());
  for (size_t i = 0; i < a.RGBA.size(); ++i)
  {
    ASSERT_EQ(a.RGBA[i], b.RGBA[i]) << "value " << i;
  }
}
} // namespace

TEST(Extremes, NonFiniteScalarsLeaveTheirCellsOutAndCounted)
{
  // NaN, +Inf and -Inf at three interior points (point data) and on three cells (cell
  // data): the tets that use them are counted (NonFinite) and left out, and the picture is,
  // bit for bit, that of the mesh without those tets; no NaN reaches the image.
  const float inf = std::numeric_limits<float>::infinity();
  const float bad[3] = { std::numeric_limits<float>::quiet_NaN(), inf, -inf };
  const auto base =
    Block(4, 1.0, [](double x, double y, double z) { return 0.5 + 0.3 * x * y + 0.2 * z; });
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.6f, 0.3, 0.7f, 0.6f, 0.5f);
  for (bool cellData : { false, true })
  {
    hvrtest::OwnedMesh m = base;
    std::vector<int64_t> badPoints, badCells;
    if (cellData)
    {
      m.CellScalars = true;
      m.Scalars.assign(m.Tets.size() / 4, 0.5f);
      for (int k = 0; k < 3; ++k)
      {
        badCells.push_back(17 + 61 * k);
        m.Scalars[badCells.back()] = bad[k];
      }
    }
    else
    {
      // Interior lattice points (i, j, k) = (1, 2, 2), (2, 2, 1), (3, 1, 2) of the 5^3 grid.
      for (int64_t id : { 2 * 25 + 2 * 5 + 1, 1 * 25 + 2 * 5 + 2, 2 * 25 + 1 * 5 + 3 })
      {
        badPoints.push_back(id);
        m.Scalars[id] = bad[badPoints.size() - 1];
      }
    }
    auto uses = [&](int64_t t)
    {
      if (cellData)
      {
        return std::find(badCells.begin(), badCells.end(), t) != badCells.end();
      }
      for (int k = 0; k < 4; ++k)
      {
        if (std::find(badPoints.begin(), badPoints.end(), m.Tets[4 * t + k]) != badPoints.end())
        {
          return true;
        }
      }
      return false;
    };
    int64_t nbad = 0;
    for (int64_t t = 0; t < static_cast<int64_t>(m.Tets.size() / 4); ++t)
    {
      nbad += uses(t);
    }
    const hvrtest::OwnedMesh good = Without(m, uses);
    for (Integration mode : kModes)
    {
      SCOPED_TRACE(testing::Message() << Name(mode) << (cellData ? ", cell data" : ", point data"));
      const hvr::FrameResult res = Render(m.View(), view, tf, Options(mode, 100));
      const hvr::FrameResult ref = Render(good.View(), view, tf, Options(mode, 100));
      EXPECT_GT(nbad, 2);
      EXPECT_EQ(res.Stats.Totals().Cells.NonFinite, nbad);
      EXPECT_EQ(res.Stats.Totals().Cells.Invalid, nbad);
      ExpectPhysical(res.RGBA);
      ExpectSamePicture(res, ref);
    }
  }
}

TEST(Extremes, HugeScalarsAndRangesAreMappedOrRefused)
{
  // Scalars up to +-3e38 (float's largest finite values) with the transfer function over
  // [-3.4e38, 3.4e38]: the table coordinate must not overflow (s - lo exceeds float's range),
  // so the colour of s is that of its place in the range; opacity constant, colour ramp red
  // -> blue across x, compared with the ramp at the pixel's scalar (1e-5, float rounding).
  const double big = 3e38, top = 3.4e38;
  const hvr::View view = AxisView();
  const float red[3] = { 1, 0, 0 }, blue[3] = { 0, 0, 1 };
  {
    const auto mesh = Block(3, 1.0, [&](double x, double, double) { return 2 * big * x; });
    const hvr::TransferFunction tf = TwoEnds(-top, top, red, blue, 0.5f, 0.5f, 1.0);
    const double alpha = -std::expm1(-0.5);
    for (Integration mode : kModes)
    {
      SCOPED_TRACE(Name(mode));
      const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, 20));
      ExpectPhysical(res.RGBA);
      double worst = 0;
      for (int py = 0; py < kSize; ++py)
      {
        for (int px = 0; px < kSize; ++px)
        {
          if (!Inside(view, px, py))
          {
            continue;
          }
          const double s = 2 * big * BlockX(view, px), f = (s + top) / (2 * top);
          const float* p = &res.RGBA[4 * (py * kSize + px)];
          worst = std::max({ worst,
            std::fabs(p[0] - (1 - f) * alpha),
            std::fabs(p[2] - f * alpha),
            std::fabs(p[3] - alpha) });
        }
      }
      EXPECT_LT(worst, 1e-5);
    }
  }
  // Ranges beyond float's (an end of 1e300, 1e300 wide) or whose scale it cannot hold (1e-300
  // wide), an infinite or NaN end, are refused by TransferFunction::Set (they would map every
  // scalar to NaN, or to one end: a wrong picture without a word), and a frame with a
  // transfer function not set fails with a clear error instead of reading its empty table.
  const auto half = Block(3, 1.0, Half);
  hvr::TransferFunction refused;
  const std::vector<float> rgb(6, 1.f);
  const double inf = std::numeric_limits<double>::infinity();
  const std::pair<double, double> ranges[] = {
    { 0, 1e300 }, { -1e300, 1e300 }, { 0, 1e-300 }, { 0, inf }, { std::nan(""), 1 }
  };
  for (const auto& r : ranges)
  {
    EXPECT_FALSE(refused.Set(r.first, r.second, rgb, { 1.f, 1.f }, 1.0))
      << r.first << " .. " << r.second;
  }
  EXPECT_EQ(refused.Size(), 0);
  for (Integration mode : kModes)
  {
    hvr::FrameResult res;
    EXPECT_FALSE(
      hvr::RenderFrame(half.View(), view, refused, Options(mode, 20), hvr::SequentialFor(), res));
    EXPECT_NE(res.Error.find("transfer function is not set"), std::string::npos) << res.Error;
  }
}

TEST(Extremes, ConstantFieldAndAZeroScalarRange)
{
  // Every scalar the same (0.25, and 3e20, where lo + 1 is lo in double) and the transfer
  // function's range that value alone (a zero range, as the data's range of a constant
  // field): the scalar maps to the first entry, and the block is Beer-Lambert of its
  // opacity and colour (1e-5) in both modes.
  const hvr::View view = AxisView();
  const float c0[3] = { 0.3f, 0.6f, 0.9f }, c1[3] = { 1, 1, 1 };
  const double alpha = -std::expm1(-static_cast<double>(0.7f / 0.5f));
  for (float v : { 0.25f, 3e20f })
  {
    const auto mesh = Block(3, 1.0, [&](double, double, double) { return v; });
    const hvr::TransferFunction tf = TwoEnds(v, v, c0, c1, 0.7f, 0.f, 0.5);
    for (Integration mode : kModes)
    {
      SCOPED_TRACE(testing::Message() << Name(mode) << ", value " << v);
      const hvr::FrameResult res = Render(mesh.View(), view, tf, Options(mode, 64));
      for (int py = 0; py < kSize; ++py)
      {
        for (int px = 0; px < kSize; ++px)
        {
          const float* p = &res.RGBA[4 * (py * kSize + px)];
          const double a = Inside(view, px, py) ? alpha : 0.0;
          ASSERT_NEAR(p[3], a, 1e-5);
          for (int c = 0; c < 3; ++c)
          {
            ASSERT_NEAR(p[c], c0[c] * a, 1e-5);
          }
        }
      }
    }
  }
}

TEST(Extremes, CellDataLayersCompositeSlabBySlab)
{
  // Cell scalars constant per layer of hexahedra (4 layers along the view, values 0.1, 0.9,
  // 0.4, 0.7): each layer is a slab of depth 1/4 with the table's colour and tau at its
  // value, and the ray is their front-to-back composite of alpha_k = 1 - exp(-tau_k / 4)
  // (closed form, 1e-5). S = 4 x 25: the slabs' samples never straddle a layer.
  hvrtest::OwnedMesh m = Block(4, 1.0, Half);
  const float layer[4] = { 0.1f, 0.9f, 0.4f, 0.7f };
  m.CellScalars = true;
  m.Scalars.clear();
  for (size_t t = 0; t < m.Tets.size() / 4; ++t)
  {
    double z = 0;
    for (int k = 0; k < 4; ++k)
    {
      z += m.Points[3 * m.Tets[4 * t + k] + 2] / 4;
    }
    m.Scalars.push_back(layer[std::min(3, static_cast<int>(z * 4))]);
  }
  const float c0[3] = { 1, 0, 0 }, c1[3] = { 0, 0.5f, 1 };
  const hvr::TransferFunction tf = TwoEnds(0, 1, c0, c1, 0.1f, 1.f, 0.2);
  LongComposite want;
  for (float s : layer)
  {
    float c[3], tau;
    tf.Lookup(s, c[0], c[1], c[2], tau);
    want.Add(c, -std::expm1(-static_cast<long double>(tau) / 4));
  }
  const hvr::View view = AxisView();
  for (Integration mode : kModes)
  {
    SCOPED_TRACE(Name(mode));
    const hvr::FrameResult res = Render(m.View(), view, tf, Options(mode, 100));
    double absolute = 0, relative = 0;
    for (int py = 0; py < kSize; ++py)
    {
      for (int px = 0; px < kSize; ++px)
      {
        if (Inside(view, px, py))
        {
          Compare(&res.RGBA[4 * (py * kSize + px)], want, absolute, relative);
        }
      }
    }
    EXPECT_LT(absolute, 1e-5);
  }
}

TEST(Extremes, DuplicateAndUnusedPointsChangeNothing)
{
  // Every point given a twin (the same coordinates and scalar) that half of the tets use
  // instead (a mesh that is conforming only geometrically), and 1000 unused points, some
  // far away, some NaN, some at 1e300: the same picture, bit for bit, and the same samples
  // (each taken exactly once: the symbolic perturbation depends on the coordinates, not on
  // the ids).
  const auto base =
    Block(4, 1.0, [](double x, double y, double z) { return 0.5 + 0.3 * x - 0.2 * y * z; });
  hvrtest::OwnedMesh m = base;
  const int64_t np = static_cast<int64_t>(base.Points.size() / 3);
  m.Points.insert(m.Points.end(), base.Points.begin(), base.Points.end());
  m.Scalars.insert(m.Scalars.end(), base.Scalars.begin(), base.Scalars.end());
  for (size_t t = 1; t < m.Tets.size() / 4; t += 2)
  {
    for (int k = 0; k < 4; ++k)
    {
      m.Tets[4 * t + k] += np;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 1000; ++i)
  {
    const double far = i % 3 == 0 ? 1e300 : i % 3 == 1 ? nan : 1e6 + i;
    m.Points.insert(m.Points.end(), { far, -far, i % 2 ? far : -3.0 });
    m.Scalars.push_back(i % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.5f);
  }
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.5f, 0.2, 0.4f, 0.8f, 0.3f);
  for (Integration mode : kModes)
  {
    SCOPED_TRACE(Name(mode));
    const hvr::FrameResult a = Render(base.View(), view, tf, Options(mode, 97));
    const hvr::FrameResult b = Render(m.View(), view, tf, Options(mode, 97));
    EXPECT_EQ(b.Stats.Totals().Cells.Invalid, 0);
    EXPECT_EQ(Samples(a), Samples(b));
    EXPECT_EQ(Pieces(a), Pieces(b));
    if (mode == Integration::Sampled)
    {
      EXPECT_EQ(Samples(b), 256 * 97); // every sample of every ray once
    }
    ExpectSamePicture(a, b);
  }
}

TEST(Extremes, MoreTetrahedraThanAProcessCanIndexIsAClearError)
{
  // The sampler keeps a tet's id in 31 bits: a mesh of 2^31 tets on one process is refused
  // with a message before any of its arrays is read (the view below has none: a read would
  // crash), by the sampler and by the frame; point ids beyond 2^31 that point past the
  // points are bad ids, counted, never read.
  hvr::TetMesh huge;
  huge.NumberOfTets = int64_t(1) << 31;
  huge.NumberOfPoints = int64_t(1) << 33;
  const hvr::View view = AxisView();
  const hvr::TransferFunction tf = Constant(0.5f, 1.0);
  hvr::Sampler sampler;
  hvr::AssessStats stats;
  std::string error;
  hvr::Rect all;
  all.X1 = all.Y1 = kSize;
  EXPECT_FALSE(sampler.Assess(huge, view, tf, all, hvr::SequentialFor(), stats, error));
  EXPECT_NE(error.find("at most 2147483647 tetrahedra"), std::string::npos) << error;
  EXPECT_TRUE(sampler.Visible().empty());
  for (Integration mode : kModes)
  {
    hvr::FrameResult res;
    EXPECT_FALSE(hvr::RenderFrame(huge, view, tf, Options(mode, 10), hvr::SequentialFor(), res));
    EXPECT_NE(res.Error.find("at most 2147483647 tetrahedra"), std::string::npos) << res.Error;
  }
  // Ids of 2^31, 2^32 + 1 and 2^40 in a small mesh.
  hvrtest::OwnedMesh m = Block(1, 1.0, Half);
  const int64_t tets = static_cast<int64_t>(m.Tets.size() / 4);
  for (int64_t id : { int64_t(1) << 31, (int64_t(1) << 32) + 1, int64_t(1) << 40 })
  {
    m.Tets.insert(m.Tets.end(), { 0, 1, 2, id });
  }
  for (Integration mode : kModes)
  {
    const hvr::FrameResult res = Render(m.View(), view, tf, Options(mode, 10));
    EXPECT_EQ(res.Stats.Totals().Cells.BadIds, 3);
    EXPECT_EQ(res.Stats.Totals().Cells.Visible, tets);
  }
}
