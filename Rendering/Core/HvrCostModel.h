// The cost model of the distributed frame, in one place: how many samples a cell is estimated
// to take (small / large classification, paper section 3.1), what a large or small cell costs
// each image tile (tile assignment, section 3.4), and the automatic threshold. Every tuning
// constant is here, with the measurement it comes from.
#ifndef HvrCostModel_h
#define HvrCostModel_h

#include "HvrSampler.h"
#include "HvrTetGeometry.h"
#include "HvrTiles.h"

#include <cstdint>
#include <vector>

namespace hvr
{
namespace cost
{
/// Histogram bins of the automatic threshold: bin b holds the cells with 2^b <= estimated
/// samples < 2^(b+1) (bin 0 also those below 1).
constexpr int ThresholdBins = 64;

/// Sample-equivalents a large cell costs beyond its samples: its set-up on the receiving
/// ranks, its 112 bytes on the wire and the extra partials it splits rays into. An estimate
/// set with the first distributed frame (commit f80ccd9), not fitted to a measurement; with it
/// the 1M-cell zoom-in at 2 ranks goes hybrid at 0.58x the object-order frame (commit 1374637).
constexpr double LargeCellOverhead = 64;

/// The hybrid scheme must be predicted this much faster than object order to be chosen: it
/// pays for exchanges the model does not see, and the estimates (bounding box x depth) are
/// rough. Measured on the 1M-cell scene, mid-zoom at 2 ranks: a predicted gain of a few
/// percent turned into a loss.
constexpr double ObjectOrderPreference = 1.15;

/// Large cells' work per tile is estimated from one ray per CoarseRayStride^2 pixels of their
/// bounding box: a box times the depth range overstated the silhouette blocks' share (1M
/// zoom-in, 2 ranks: owners sampled 44% / 56% of the samples; commit a1eb5f6).
constexpr int CoarseRayStride = 8;

/// Cost, in samples, of testing one bounding-box pixel of a cell against its faces in one
/// depth chunk (the rasterizer does it whether the ray hits the cell or not): four face
/// evaluations, each about a sample's work (commit a1eb5f6).
constexpr double PixelTestCost = 4.0;

/// A small cell's partials per covered pixel, in sample-equivalents of the receiving rank's
/// work: about one partial per covered pixel, unpacked and composited (commit a1eb5f6).
constexpr double SmallCellPartialCost = 0.5;

/// Every tile also costs its area times this (so that empty regions are dealt out too).
constexpr double TileAreaCost = 1.0;

/// Samples visible cell `c` would take: bounding-box pixels x depth samples of its range.
int64_t EstimatedSamples(const VisibleCell& c, const DepthSampling& depth);

/// Histogram bin of an estimate.
int ThresholdBin(double estimatedSamples);

/// Per-rank histogram of estimates: [2 b] sums the estimates of bin b, [2 b + 1] counts cells.
using ThresholdHistogram = std::vector<double>;
void AddToHistogram(ThresholdHistogram& h, double estimatedSamples);
ThresholdHistogram EmptyHistogram();

/// The threshold minimising  max_i small_i + (sum_i large_i + overhead * cells_i) / N  over
/// the ranks' histograms (cells estimated above it are large), or +infinity (object order)
/// unless the best hybrid cost beats object order by ObjectOrderPreference.
double ChooseThreshold(const std::vector<ThresholdHistogram>& perRank, int ranks);

/// Adds to cost[b] (one entry per block of `grid`) the samples large cell `t` (view-space
/// geometry of visible cell `c`) is estimated to take in block b: coarse rays clipped by its
/// faces, plus the pixel tests of its bounding box per depth chunk.
void AddLargeCellCost(const TetSetup& t,
  const VisibleCell& c,
  const View& view,
  const DepthSampling& depth,
  const TileGrid& grid,
  int chunkDepth,
  std::vector<double>& cost);

/// Adds to cost[b] what small cell `c`'s partials cost the owner of block b.
void AddSmallCellCost(const VisibleCell& c, const TileGrid& grid, std::vector<double>& cost);
} // namespace cost
} // namespace hvr

#endif
