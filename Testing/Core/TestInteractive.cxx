// The choice of an interactive frame's image sample distance, and the reduced image's
// mapping onto the full one (HvrInteractive.h).
#include "HvrInteractive.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
hvr::FrameCost Cost(double seconds, double pixelSeconds, double distance, int samples = 128)
{
  hvr::FrameCost c;
  c.Valid = true;
  c.Seconds = seconds;
  c.PixelSeconds = pixelSeconds;
  c.ImageSampleDistance = distance;
  c.SamplesPerRay = samples;
  c.Interactive = true;
  return c;
}

// A target whose samples per ray are fixed at 128: only the distance varies.
hvr::InteractiveTarget FixedSamples(double seconds, double maxDistance)
{
  hvr::InteractiveTarget t;
  t.Seconds = seconds;
  t.MaximumDistance = maxDistance;
  t.StillSamplesPerRay = 128;
  t.MaximumSamplesPerRay = 128;
  t.MinimumSamplesPerRay = 128;
  return t;
}

double Distance(const hvr::FrameCost& last, const hvr::InteractiveTarget& target)
{
  return hvr::ChooseInteractiveQuality(last, target).ImageSampleDistance;
}
}

TEST(Interactive, DistanceMakesTheModelTakeTheTarget)
{
  // 0.1 s fixed, 1.5 s of rays at full resolution: a 0.2 s frame has 0.1 s for the rays,
  // 15 times fewer, at sqrt(15) pixels across.
  const double d = Distance(Cost(1.6, 1.5, 1.0), FixedSamples(0.2, 32));
  EXPECT_NEAR(d, std::sqrt(15.0), 1e-6);
}

TEST(Interactive, ALaterFrameRefinesFromItsOwnDistance)
{
  // The last frame at distance 4 took 0.3 s, 0.25 s of it rays: at distance 4 sqrt(0.25/0.15)
  // they take the 0.15 s the 0.2 s target leaves them.
  const hvr::InteractiveTarget target = FixedSamples(0.2, 8);
  EXPECT_NEAR(Distance(Cost(0.3, 0.25, 4.0), target), 4.0 * std::sqrt(0.25 / 0.15), 1e-5);
  // A frame faster than the target makes the next one finer (the model: 4 sqrt(0.08/0.18),
  // 2.67), but by at most 1.25.
  EXPECT_EQ(Distance(Cost(0.1, 0.08, 4.0), target), 4.0 / 1.25);
  // Coarser at once.
  EXPECT_NEAR(Distance(Cost(1.1, 1.0, 1.0), target), std::sqrt(10.0), 1e-5);
}

TEST(Interactive, AnInteractionStartsCoarseUnlessTheFullViewIsCheap)
{
  const hvr::InteractiveTarget target = FixedSamples(0.2, 8);
  hvr::FrameCost still = Cost(1.6, 1.5, 1.0);
  still.Interactive = false;
  EXPECT_EQ(Distance(still, target), 8.0);
  still = Cost(0.15, 0.1, 1.0);
  still.Interactive = false;
  EXPECT_EQ(Distance(still, target), 1.0);
}

TEST(Interactive, SamplesFollowTheDistanceWithinTheirRange)
{
  hvr::InteractiveTarget t;
  t.StillSamplesPerRay = 512;
  t.MaximumSamplesPerRay = 128;
  t.MinimumSamplesPerRay = 16;
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 1.0), 128);
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 8.0), 64);
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 3.0), 128);
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 5.0), 103); // ceil(102.4)
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 64.0), 16);
  t.MaximumSamplesPerRay = 8; // below the minimum: the maximum rules
  EXPECT_EQ(hvr::InteractiveSamplesPerRay(t, 64.0), 8);
}

TEST(Interactive, TheChoiceIsTheFinestDistanceWithinTheTarget)
{
  // Samples shrink with the distance, so the model falls faster than 1/d^2; the choice
  // meets the target, and a slightly finer distance would not.
  hvr::InteractiveTarget t;
  t.Seconds = 0.2;
  t.StillSamplesPerRay = 512;
  t.MaximumSamplesPerRay = 128;
  t.MaximumDistance = 8;
  const hvr::FrameCost still = Cost(9.0, 8.9, 1.0, 512); // as if interactive: no step limit
  t.MaximumRefinement = 8;
  const hvr::InteractiveQuality q = hvr::ChooseInteractiveQuality(still, t);
  auto model = [&](double d)
  { return 0.1 + 8.9 / (d * d) * hvr::InteractiveSamplesPerRay(t, d) / 512.0; };
  EXPECT_GT(q.ImageSampleDistance, 1.0);
  EXPECT_LT(q.ImageSampleDistance, 8.0);
  EXPECT_LE(model(q.ImageSampleDistance), 0.2 + 1e-12);
  EXPECT_GT(model(q.ImageSampleDistance * (1 - 1e-6)), 0.2);
  EXPECT_EQ(q.SamplesPerRay, hvr::InteractiveSamplesPerRay(t, q.ImageSampleDistance));
}

TEST(Interactive, DistanceStaysInItsRange)
{
  hvr::InteractiveTarget target = FixedSamples(0.2, 6);
  target.MinimumDistance = 1.5;
  EXPECT_EQ(Distance(Cost(0.01, 0.005, 1.0), target), 1.5);
  EXPECT_EQ(Distance(Cost(100.0, 99.0, 1.0), target), 6.0);
  // The fixed part alone exceeds the target: the coarsest image.
  EXPECT_EQ(Distance(Cost(0.5, 0.1, 1.0), target), 6.0);
  // Nothing measured yet: the coarsest, so that the first interactive frame is quick.
  EXPECT_EQ(Distance(hvr::FrameCost(), target), 6.0);
  // Rays that cost nothing: the finest.
  EXPECT_EQ(Distance(Cost(0.05, 0.0, 3.0), target), 1.5);
}

TEST(Interactive, CostSplitsTheCellPhasesFromTheRayPhases)
{
  nlohmann::ordered_json frame;
  frame["total_seconds"] = 1.0;
  frame["samples_per_ray"] = 64;
  frame["phases"] = { { "setup", 0.05 },
    { "assess", 0.2 },
    { "classify", 0.01 },
    { "sample_small_cells", 0.6 },
    { "composite", 0.1 },
    { "statistics", 0.01 },
    { "draw", 0.03 } };
  const hvr::FrameCost c = hvr::FrameCostFromStatistics(frame, 2.0);
  ASSERT_TRUE(c.Valid);
  EXPECT_DOUBLE_EQ(c.Seconds, 1.0);
  EXPECT_NEAR(c.PixelSeconds, 1.0 - 0.27, 1e-12);
  EXPECT_EQ(c.ImageSampleDistance, 2.0);
  EXPECT_EQ(c.SamplesPerRay, 64);
  EXPECT_FALSE(hvr::FrameCostFromStatistics(nlohmann::ordered_json::object(), 1.0).Valid);
}

TEST(Interactive, ReducedSizeRoundsUp)
{
  EXPECT_EQ(hvr::ReducedImageSize(1024, 1.0), 1024);
  EXPECT_EQ(hvr::ReducedImageSize(1024, 4.0), 256);
  EXPECT_EQ(hvr::ReducedImageSize(700, 3.0), 234);
  EXPECT_EQ(hvr::ReducedImageSize(5, 100.0), 1);
  EXPECT_EQ(hvr::ReducedImageSize(768, 0.5), 768); // never finer than the viewport
}

TEST(Interactive, PointSamplingTakesThePixelUnderEachCentre)
{
  // A 6 x 4 image whose value is its index; reduced to 3 x 2, each reduced pixel covers a
  // 2 x 2 block and takes the block's upper-right pixel (its centre is the block's corner,
  // which belongs to the pixel above and to the right).
  std::vector<float> full(24);
  for (int i = 0; i < 24; ++i)
  {
    full[i] = static_cast<float>(i);
  }
  std::vector<float> reduced;
  hvr::PointSampleImage(full, 6, 4, 3, 2, reduced);
  ASSERT_EQ(reduced.size(), 6u);
  const float expected[6] = { 7, 9, 11, 19, 21, 23 };
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_EQ(reduced[i], expected[i]) << i;
  }
  // The same size: the image itself.
  hvr::PointSampleImage(full, 6, 4, 6, 4, reduced);
  EXPECT_EQ(reduced, full);
  // A full image of the wrong size gives zeros, not a read out of bounds.
  hvr::PointSampleImage(std::vector<float>(3), 6, 4, 3, 2, reduced);
  EXPECT_EQ(reduced, std::vector<float>(6, 0.f));
}
