// Automatic samples per ray (SamplesPerRay 0, HvrAutoSamples.h) through the whole frame:
// the picture it gives meets its target error against the exact integration (an exact
// answer: every ray piece integrated in closed form, itself tested against a brute-force
// integrator in TestExact.cxx); it asks for more samples where the scene needs more; it
// reports its choice; and an empty scene costs the minimum.
#include "HvrFrame.h"
#include "HvrTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{
constexpr int kW = 48, kH = 40;

double Field(double x, double y, double z)
{
  return 0.5 + 0.3 * std::sin(3.1 * x + 0.4) * std::cos(2.3 * y - 0.2) + 0.2 * z * z;
}

/// A table over [0, 1]: opacity ramps up to `peak` over a band of width `width` around 0.55,
/// colours changing across it.
hvr::TransferFunction BandTF(double peak, double width)
{
  const int n = 1024;
  std::vector<float> rgb(3 * n), op(n);
  for (int i = 0; i < n; ++i)
  {
    const double s = static_cast<double>(i) / (n - 1);
    const double d = std::fabs(s - 0.55) / width;
    op[i] = static_cast<float>(0.05 + (d < 1 ? peak * (1 - d) : 0.0));
    rgb[3 * i] = static_cast<float>(s);
    rgb[3 * i + 1] = static_cast<float>(1 - s);
    rgb[3 * i + 2] = static_cast<float>(0.5 + 0.5 * std::sin(9 * s));
  }
  hvr::TransferFunction tf;
  EXPECT_TRUE(tf.Set(0, 1, rgb, op, 0.05));
  return tf;
}

hvr::View TestView()
{
  hvr::Camera cam;
  const double pos[3] = { 2.0, 1.6, 2.4 };
  std::copy(pos, pos + 3, cam.Position);
  std::fill(cam.FocalPoint, cam.FocalPoint + 3, 0.5);
  cam.ViewAngle = 34;
  cam.Near = 0.1;
  cam.Far = 20;
  hvr::View view;
  EXPECT_TRUE(view.Set(cam, kW, kH));
  return view;
}

struct Rendered
{
  hvr::FrameResult Result;
  int Samples() const { return this->Result.Stats.Depth.Count; }
};

Rendered Render(const hvr::TransferFunction& tf,
  hvr::Integration mode,
  int samples,
  double target = 0.5 / 255)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  static const hvrtest::OwnedMesh mesh = hvrtest::HexBlock(7, lo, hi, Field, true, 5);
  hvr::FrameOptions o;
  o.Sampling.Integration = mode;
  o.Sampling.SamplesPerRay = samples;
  o.Sampling.TerminationOpacity = 2.f;
  o.Sampling.TileSize = 16;
  o.AutoSamples.TargetError = target;
  hvr::SelfCommunicator self;
  hvr::Frame frame;
  Rendered r;
  const hvr::View view = TestView();
  EXPECT_TRUE(frame.Render(mesh.View(), view, tf, o, self, hvr::ThreadFor(2), r.Result))
    << r.Result.Error;
  return r;
}

/// Share of the covered pixels whose largest channel error against `exact` is within `e`.
double WithinTarget(const Rendered& a, const Rendered& exact, double e)
{
  int covered = 0, within = 0;
  for (size_t p = 0; p < exact.Result.RGBA.size(); p += 4)
  {
    double worst = 0;
    for (int c = 0; c < 4; ++c)
    {
      worst = std::max(worst, std::fabs(double(a.Result.RGBA[p + c]) - exact.Result.RGBA[p + c]));
    }
    if (exact.Result.RGBA[p + 3] > 0)
    {
      ++covered;
      within += worst <= e;
    }
  }
  return covered ? static_cast<double>(within) / covered : 0.0;
}
} // namespace

TEST(AutoSamples, MeetTheTargetErrorAgainstTheExactIntegration)
{
  for (double width : { 0.3, 0.05 })
  {
    const hvr::TransferFunction tf = BandTF(0.8, width);
    const Rendered exact = Render(tf, hvr::Integration::Exact, 64);
    for (double target : { 2.0 / 255, 0.5 / 255 })
    {
      const Rendered a = Render(tf, hvr::Integration::Sampled, 0, target);
      const double share = WithinTarget(a, exact, target);
      EXPECT_GE(share, 0.95) << "band " << width << ", target " << 255 * target << "/255, S "
                             << a.Samples();
      // Not the trivial answer of the most samples allowed. (The model is conservative: on
      // this mesh a quarter of the chosen S still meets the target; docs/AUTO-SAMPLES.md.)
      EXPECT_LT(a.Samples(), hvr::AutoSamplesOptions().MaxSamples);
    }
  }
}

TEST(AutoSamples, AskForMoreForASmallerTarget)
{
  const hvr::TransferFunction tf = BandTF(0.8, 0.05);
  const int coarse = Render(tf, hvr::Integration::Sampled, 0, 8.0 / 255).Samples();
  // The error of the midpoint rule falls as 1/S^2 (smooth) to 1/S (jumps).
  const int fine = Render(tf, hvr::Integration::Sampled, 0, 2.0 / 255).Samples();
  EXPECT_GE(fine, 1.8 * coarse);
  EXPECT_LE(fine, 4.2 * coarse);
}

TEST(AutoSamples, ReportTheirChoiceAndWhatBoundedIt)
{
  const hvr::TransferFunction tf = BandTF(0.8, 0.1);
  const Rendered a = Render(tf, hvr::Integration::Sampled, 0);
  const hvr::FrameStatistics& st = a.Result.Stats;
  EXPECT_TRUE(st.AutoSamples);
  EXPECT_EQ(st.Samples.Samples, st.Depth.Count);
  EXPECT_FALSE(st.Samples.Bound.empty());
  EXPECT_GT(st.Samples.EstimatedError, 0);
  EXPECT_LE(st.Samples.EstimatedError, 0.5 / 255);
  const nlohmann::ordered_json j = hvr::StatisticsJSON(st);
  EXPECT_EQ(j["samples_auto"]["bound"], st.Samples.Bound);
  EXPECT_EQ(j["samples_per_ray"], st.Depth.Count);
  // A fixed S is reported as fixed, also after an automatic frame.
  const Rendered fixed = Render(tf, hvr::Integration::Sampled, 100);
  EXPECT_FALSE(fixed.Result.Stats.AutoSamples);
  EXPECT_TRUE(hvr::StatisticsJSON(fixed.Result.Stats)["samples_auto"].is_null());
  EXPECT_EQ(fixed.Samples(), 100);
}

TEST(AutoSamples, AnEmptySceneTakesTheMinimum)
{
  const int n = 16;
  std::vector<float> rgb(3 * n, 1.f), op(n, 0.f);
  hvr::TransferFunction clear;
  ASSERT_TRUE(clear.Set(0, 1, rgb, op, 1));
  const Rendered a = Render(clear, hvr::Integration::Sampled, 0);
  EXPECT_TRUE(a.Result.Stats.AutoSamples);
  EXPECT_EQ(a.Result.Stats.Samples.Bound, "no visible cells");
  EXPECT_EQ(a.Result.Stats.Samples.Samples, hvr::AutoSamplesOptions().MinSamples);
}

TEST(AutoSamples, InExactModeChooseNothing)
{
  const Rendered a = Render(BandTF(0.8, 0.1), hvr::Integration::Exact, 0);
  EXPECT_EQ(a.Result.Stats.Samples.Bound, "exact integration");
}

TEST(AutoSamples, AreReusedWhileTheFrameRepeats)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const hvrtest::OwnedMesh mesh = hvrtest::HexBlock(5, lo, hi, Field, true, 7);
  const hvr::TransferFunction smooth = BandTF(0.8, 0.3), steep = BandTF(0.8, 0.05);
  hvr::FrameOptions o;
  o.Sampling.SamplesPerRay = 0;
  o.Sampling.TileSize = 16;
  hvr::SelfCommunicator self;
  hvr::Frame frame;
  const hvr::View view = TestView();
  hvr::FrameResult first, again, other;
  ASSERT_TRUE(frame.Render(mesh.View(), view, smooth, o, self, hvr::ThreadFor(2), first));
  ASSERT_TRUE(frame.Render(mesh.View(), view, smooth, o, self, hvr::ThreadFor(2), again));
  EXPECT_FALSE(first.Stats.Samples.Reused);
  EXPECT_TRUE(again.Stats.Samples.Reused);
  EXPECT_EQ(again.Stats.Depth.Count, first.Stats.Depth.Count);
  EXPECT_EQ(again.RGBA, first.RGBA);
  // Another transfer function, or another target: measured again.
  ASSERT_TRUE(frame.Render(mesh.View(), view, steep, o, self, hvr::ThreadFor(2), other));
  EXPECT_FALSE(other.Stats.Samples.Reused);
  o.AutoSamples.TargetError *= 4;
  ASSERT_TRUE(frame.Render(mesh.View(), view, steep, o, self, hvr::ThreadFor(2), other));
  EXPECT_FALSE(other.Stats.Samples.Reused);
}
