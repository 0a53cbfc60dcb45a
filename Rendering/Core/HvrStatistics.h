// Statistics of a frame: one row per rank (the paper's Table 3), the same on one process and
// on N: the time of every step of the frame, the time spent busy (not waiting in the
// communicator), and the counters. Written as JSON (nlohmann::json) and as a text table.
#ifndef HvrStatistics_h
#define HvrStatistics_h

#include "HvrAutoSamples.h"
#include "HvrSampler.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{
enum class Mode
{
  ObjectOrder,
  Hybrid
};
const char* ModeName(Mode mode); ///< "object-order", "hybrid"

/// The steps of a frame, in order (HvrFrame.h); their names are the statistics' phases.
enum class Step
{
  Assess,
  Classify,
  AssignTiles,
  SampleSmallCells,
  ExchangeLargeCells,
  SampleLargeCells,
  ExchangePartials,
  Composite,
  Collect,
  Count
};
constexpr int StepCount = static_cast<int>(Step::Count);
/// "assess", "classify", "assign_tiles", "sample_small_cells", "exchange_large_cells",
/// "sample_large_cells", "exchange_partials", "composite", "collect".
const char* StepName(Step step);

/// One rank's row. Plain data of fixed size: it travels as bytes between ranks.
struct RankStatistics
{
  double Seconds[StepCount] = {}; ///< per step, waiting in the communicator included
  double TotalSeconds = 0;        ///< the frame up to the statistics step
  double BusySeconds = 0;         ///< TotalSeconds minus the time spent in the communicator
  AssessStats Cells;              ///< this rank's input cells and what the assessment made of them
  int64_t SmallCells = 0, LargeCells = 0;
  SampleStats Sampling; ///< small and large cells together; PeakSampleBytes is the max
  /// Of Sampling.Samples, those taken in SampleLargeCells: of the large cells this rank
  /// received for its tiles (its own large cells that fall in its own tiles included).
  int64_t LargeCellSamples = 0;
  int64_t PartialsSent = 0, PartialsReceived = 0;
  int64_t LargeCellsSent = 0, LargeCellsReceived = 0;
  int64_t BytesSent = 0, BytesReceived = 0;
  int64_t OwnedPixels = 0;
  /// Partials of a pixel whose runs overlapped: the mesh has overlapping or duplicate cells
  /// (their samples are composited twice); 0 for a conforming mesh.
  int64_t OverlappingPartials = 0;
};

struct FrameStatistics
{
  std::vector<RankStatistics> PerRank; ///< every rank's row, on every rank
  int Rank = 0;                        ///< this rank
  hvr::Mode Mode = Mode::Hybrid;
  hvr::Integration Integration = Integration::Sampled;
  double Threshold = 0;         ///< estimated samples above which a cell was large (inf: none)
  double LoadImbalance = 1;     ///< slowest busy time / average busy time
  double StatisticsSeconds = 0; ///< this rank's time in the statistics step
  DepthSampling Depth;
  bool AutoSamples = false; ///< samples per ray chosen from the scene (HvrAutoSamples.h)
  SampleChoice Samples;     ///< with AutoSamples: the choice and what set it
  double TargetError = 0;   ///< with AutoSamples
  int Width = 0, Height = 0;

  /// Sums over the ranks (PeakSampleBytes and the step times: the maximum).
  RankStatistics Totals() const;
  /// This rank's row (an empty row before the first frame).
  const RankStatistics& Mine() const;
};

/// The frame's members: phases (this rank's steps and "statistics"), total_seconds, cells
/// {total, culled_frustum, culled_opacity, invalid, visible, small, large, sampled}, samples,
/// pieces (exact integration), segments, partials, exact_tests, terminated_rays,
/// peak_sample_bytes, overlapping_partials, integration ("sampled" or "exact"),
/// image [W, H],
/// samples_per_ray, samples_auto (null for a fixed S, else {target_error, bound,
/// estimated_error, order, pilot_errors, pilot_share, reused}), depth_range, mode, ranks,
/// load_imbalance, bytes_sent, threshold (null: none), per_rank [{rank, phases {steps..., total},
/// busy_seconds, cells {total, small, large, culled}, samples, segments, partials_made,
/// partials_sent, partials_received, large_cells_sent, large_cells_received,
/// large_cell_samples, bytes_sent, bytes_received, owned_pixels}].
nlohmann::ordered_json StatisticsJSON(const FrameStatistics& stats);

/// Per-rank text table (one column per rank) of the steps and counters, the load imbalance
/// and the threshold.
std::string StatisticsTable(const FrameStatistics& stats);
} // namespace hvr

#endif
