#include "HvrCompositor.h"
#include "HvrPartial.h"
#include "HvrTransferFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace
{
struct Sample
{
  float r, g, b, a;
};

// Equation 1, directly over samples.
void Direct(const std::vector<Sample>& s, float out[4])
{
  out[0] = out[1] = out[2] = out[3] = 0;
  float t = 1;
  for (const auto& x : s)
  {
    out[0] += t * x.a * x.r;
    out[1] += t * x.a * x.g;
    out[2] += t * x.a * x.b;
    out[3] += t * x.a;
    t *= 1 - x.a;
  }
}

std::vector<Sample> RandomSamples(std::mt19937& rng, int n)
{
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Sample> s(n);
  for (auto& x : s)
  {
    x = { u(rng), u(rng), u(rng), 0.3f * u(rng) };
  }
  return s;
}
} // namespace

TEST(Partials, AnySplitIntoRunsCompositesLikeTheSamples)
{
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial)
  {
    const int n = 1 + trial % 40;
    const auto samples = RandomSamples(rng, n);
    float ref[4];
    Direct(samples, ref);
    // Cut into runs at random, each run a partial (eq. 2), then composite the partials in a
    // shuffled order (the compositor sorts by ZStart, eq. 3). Sample k is the depth slab
    // [k / n, (k + 1) / n].
    std::vector<hvr::Partial> partials;
    hvr::Partial cur;
    cur.ZStart = 0;
    for (int k = 0; k < n; ++k)
    {
      hvr::AddSample(cur, samples[k].r, samples[k].g, samples[k].b, samples[k].a);
      cur.ZEnd = static_cast<float>(k + 1) / n;
      if (k + 1 == n || rng() % 3 == 0)
      {
        partials.push_back(cur);
        cur = hvr::Partial();
        cur.ZStart = static_cast<float>(k + 1) / n;
      }
    }
    std::shuffle(partials.begin(), partials.end(), rng);
    float acc[4] = { 0, 0, 0, 0 };
    EXPECT_EQ(hvr::CompositePixel(partials.data(), partials.data() + partials.size(), acc), 0);
    for (int c = 0; c < 4; ++c)
    {
      EXPECT_NEAR(acc[c], ref[c], 1e-5f);
    }
  }
}

TEST(Partials, ConcatenateIsAssociativeAndIs24Bytes)
{
  static_assert(sizeof(hvr::Partial) == 24, "");
  hvr::Partial a{ 0.1f, 0.2f, 0.3f, 0.4f, 0.f, 0.25f }, b{ 0.2f, 0.1f, 0.0f, 0.5f, 0.25f, 0.75f },
    c{ 0.05f, 0.05f, 0.3f, 0.6f, 0.75f, 1.f };
  const hvr::Partial l = hvr::Concatenate(hvr::Concatenate(a, b), c);
  const hvr::Partial r = hvr::Concatenate(a, hvr::Concatenate(b, c));
  EXPECT_NEAR(l.R, r.R, 1e-7f);
  EXPECT_NEAR(l.A, r.A, 1e-7f);
  EXPECT_EQ(l.ZStart, 0.f);
  EXPECT_EQ(l.ZEnd, 1.f);
}

TEST(Partials, OverlappingRunsAreReportedMeetingOnesAreNot)
{
  // One sample slab of 1/1000 shared: an overlap. Meeting within rounding (exact mode's
  // neighbouring faces): not.
  hvr::Partial p[2] = { { 0, 0, 0, 0.5f, 0.f, 0.006f }, { 0, 0, 0, 0.5f, 0.005f, 0.007f } };
  float acc[4] = { 0, 0, 0, 0 };
  EXPECT_EQ(hvr::CompositePixel(p, p + 2, acc), 1);
  hvr::Partial q[2] = { { 0, 0, 0, 0.5f, 0.f, 0.5f },
    { 0, 0, 0, 0.5f, std::nextafter(0.5f, 0.f), 0.7f } };
  EXPECT_EQ(hvr::CompositePixel(q, q + 2, acc), 0);
}

TEST(Partials, CompositeImageFromCSR)
{
  hvr::PartialImage img;
  img.Clear(2, 1);
  img.Partials = { { 0.5f, 0, 0, 0.5f, 0.5f, 1.f }, { 0, 0.25f, 0, 0.25f, 0.f, 0.5f } };
  img.Offsets = { 0, 2, 2 };
  std::vector<float> rgba;
  hvr::CompositeStats st;
  hvr::CompositePartials(img, hvr::SequentialFor(), rgba, st);
  ASSERT_EQ(rgba.size(), 8u);
  // Front partial is the one starting at 0.
  EXPECT_NEAR(rgba[0], 0.75f * 0.5f, 1e-6f);
  EXPECT_NEAR(rgba[1], 0.25f, 1e-6f);
  EXPECT_NEAR(rgba[3], 0.25f + 0.75f * 0.5f, 1e-6f);
  EXPECT_EQ(rgba[7], 0.f);
}

TEST(OpacityCorrection, SlabOpacityIndependentOfSampleCount)
{
  // tau = a / u; a slab of thickness D sampled with n samples of length D/n each.
  const float a = 0.7f, u = 0.5f, D = 1.3f;
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, std::vector<float>(6, 1.f), std::vector<float>(2, a), u));
  const float exact = 1.f - std::exp(-a / u * D);
  for (int n : { 1, 7, 100, 1000, 10000 })
  {
    hvr::Partial p;
    for (int k = 0; k < n; ++k)
    {
      float r, g, b, tau;
      tf.Lookup(0.5f, r, g, b, tau);
      hvr::AddSample(p, r, g, b, 1.f - std::exp(-tau * D / n));
    }
    EXPECT_NEAR(p.A, exact, 2e-4f) << n;
    EXPECT_NEAR(p.R, exact, 2e-4f) << n;
  }
}

TEST(TransferFunction, CullingIsExactForTheInterpolatedTable)
{
  // Opacity zero on [0, 0.5], ramps up after: table of 11 entries over [0, 1].
  std::vector<float> op(11, 0.f), rgb(33, 1.f);
  for (int i = 6; i < 11; ++i)
  {
    op[i] = 0.1f * (i - 5);
  }
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, rgb, op, 1.0));
  EXPECT_FALSE(tf.AnyVisible(0.0, 0.3));
  EXPECT_TRUE(tf.AnyVisible(0.0, 0.7));
  EXPECT_TRUE(tf.AnyVisible(0.9, 1.0));
  EXPECT_TRUE(tf.AnyVisible(2.0, 3.0)); // clamped to the last entry
  EXPECT_FALSE(tf.AnyVisible(-5.0, -1.0));
  float r, g, b, tau;
  tf.Lookup(0.55f, r, g, b, tau);
  EXPECT_NEAR(tau, 0.05f, 1e-6f);
  hvr::TransferFunction bad;
  EXPECT_FALSE(bad.Set(0, 1, rgb, op, 0.0)); // zero unit distance
}

// The model's interval look-up by uniform bins (OwnModelInterval) must give what the binary
// search gives, for clustered and spread breakpoints, scalars on the breakpoints, between
// them, beyond the ends and NaN; ModelTransparent says whether tau is zero over intervals.
TEST(TransferFunction, ModelIntervalIsTheSearchAndTransparencyFollowsTheNodes)
{
  std::mt19937 rng(3);
  std::vector<float> op(4, 1.f), rgb(12, 1.f);
  for (int trial = 0; trial < 20; ++trial)
  {
    const int m = 2 + static_cast<int>(rng() % 40);
    std::vector<double> x(m), rgba(4 * m, 0.5);
    double at = -3 + 0.1 * trial;
    for (int i = 0; i < m; ++i)
    {
      // Mostly tiny steps with a few huge ones: many breakpoints share a bin.
      at += rng() % 4 == 0 ? std::ldexp(1.0, static_cast<int>(rng() % 8)) : 1e-9 * (1 + rng() % 9);
      x[i] = at;
      rgba[4 * i + 3] = i % 3 == 1 ? 0.5 : 0.0;
    }
    hvr::TransferFunction tf;
    ASSERT_TRUE(tf.Set(0, 1, rgb, op, 1.0));
    ASSERT_TRUE(tf.SetModel(x, rgba));
    std::vector<double> probes = { x[0] - 1, x.back() + 1, std::nan("") };
    std::uniform_real_distribution<double> u(x[0] - 0.5, x.back() + 0.5);
    for (int i = 0; i < m; ++i)
    {
      probes.push_back(x[i]);
      probes.push_back(std::nextafter(x[i], -1e300));
      probes.push_back(std::nextafter(x[i], 1e300));
    }
    for (int i = 0; i < 200; ++i)
    {
      probes.push_back(u(rng));
    }
    for (double s : probes)
    {
      const int search = static_cast<int>(std::upper_bound(x.begin(), x.end(), s) - x.begin()) - 1;
      ASSERT_EQ(tf.ModelInterval(s), std::min(std::max(search, 0), m - 2)) << "s = " << s;
    }
    for (int i0 = 0; i0 + 1 < m; ++i0)
    {
      for (int i1 = i0; i1 + 1 < m; ++i1)
      {
        bool zero = true;
        for (int j = i0; j <= i1 + 1; ++j)
        {
          zero = zero && rgba[4 * j + 3] == 0;
        }
        ASSERT_EQ(tf.ModelTransparent(i0, i1), zero) << i0 << " " << i1;
      }
    }
  }
}

// With its own model, a cell is culled when neither the table (sampled mode) nor the model
// (exact mode) has opacity near its scalar range: a cell deep in a transparent stretch of
// both is culled (one model interval of margin culled nothing there), one that only the
// model sees is kept.
TEST(TransferFunction, CullingWithItsOwnModelKeepsWhatTheTableOrTheModelSees)
{
  std::vector<float> op(11, 0.f), rgb(33, 1.f);
  for (int i = 6; i < 11; ++i)
  {
    op[i] = 0.1f * (i - 5); // the table: transparent on [0, 0.5]
  }
  hvr::TransferFunction tf;
  ASSERT_TRUE(tf.Set(0, 1, rgb, op, 1.0));
  // The model: transparent on [0, 0.2], opaque from 0.21 on.
  ASSERT_TRUE(tf.SetModel({ 0.0, 0.2, 0.21, 1.0 },
    std::vector<double>{ 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 0.5, 1, 1, 1, 0.5 }));
  EXPECT_FALSE(tf.AnyVisible(0.0, 0.05)); // both transparent, well inside
  EXPECT_TRUE(tf.AnyVisible(0.22, 0.25)); // the model sees it, the table does not
  EXPECT_TRUE(tf.AnyVisible(0.7, 0.8));   // both see it
  EXPECT_TRUE(tf.AnyVisible(0.1, 0.199)); // within a table spacing of the model's ramp
}
