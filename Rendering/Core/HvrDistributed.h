// The distributed frame (paper sections 3-4), on any hvr::Communicator.
//
//   1. Assess    every rank culls its own cells; the depth range is reduced over all ranks
//                so that every rank samples the same depths.
//   2. Classify  (Hybrid) a visible cell is large if it covers more estimated samples
//                (screen bounding box x depth samples) than the threshold; ObjectOrder treats
//                every cell as small. The automatic threshold minimises a cost model.
//   3. Tiles     the image blocks are dealt to the ranks by the reduced image-order cost.
//   4. SC        small cells are sampled where they live, into partial composites.
//   5. LC xchg   large cells go, with their vertices and scalars, to the owner of every tile
//                their screen bounds touch (direct send).
//   6. LC        owners sample the large cells they received, only inside their tiles.
//   7. PC xchg   partials go to the owner of their pixel (direct send, 20 bytes each).
//   8. Composite owners order each pixel's partials by first sample and composite them.
//   9. Collect   tiles are gathered on a root (or on all ranks, or left in place).
// Every rank makes every collective call whatever its piece (empty, all culled, failing to
// unpack a message), so a frame never deadlocks; a malformed message fails the frame on all
// ranks with the receiving rank's message.
#ifndef HvrDistributed_h
#define HvrDistributed_h

#include "HvrComm.h"
#include "HvrFrame.h"
#include "HvrTiles.h"
#include "HvrWire.h"

#include <string>
#include <vector>

namespace hvr
{
enum class Mode
{
  ObjectOrder,
  Hybrid
};

struct DistributedOptions
{
  hvr::Mode Mode = Mode::Hybrid;
  /// Estimated samples above which a cell is large; < 0: automatic; +inf: none is large
  /// (identical to ObjectOrder); 0: every cell is large (pure image order).
  double Threshold = -1;
  /// Rank that receives the whole image; -1: every rank; -2: none (tiles stay in place).
  int CollectRank = 0;
};

/// Per-rank counters and times of a frame (the paper's Table 3).
struct RankStats
{
  enum Phase
  {
    SCProcessing,
    ExchangeLC,
    LCProcessing,
    ExchangePC,
    Compositing,
    Collect,
    Other,
    Total,
    PhaseCount
  };
  double Seconds[PhaseCount] = { 0 };
  double Busy = 0; ///< Total minus the time spent waiting in communication
  double CellsTotal = 0, CellsSmall = 0, CellsLarge = 0, CellsCulled = 0, CellsInvalid = 0;
  double CulledFrustum = 0, CulledOpacity = 0;
  double CellsSampled = 0; ///< small cells that took a sample + large cells sent to owners
  double Samples = 0, Segments = 0, PartialsMade = 0, PartialsSent = 0, PartialsReceived = 0;
  double CellsSent = 0, CellsReceived = 0, BytesSent = 0, BytesReceived = 0;
  double PeakSampleBytes = 0, OwnedPixels = 0;
  static const char* PhaseName(int p);
};

struct DistributedResult
{
  bool Ok = false;
  std::string Error;
  int Width = 0, Height = 0;
  std::vector<float> RGBA;        ///< the whole image, on the collecting rank(s)
  TileImage Own;                  ///< this rank's tiles
  std::vector<RankStats> PerRank; ///< every rank's statistics (on every rank)
  double LoadImbalance = 1;       ///< slowest busy time / average busy time
  double Threshold = 0;           ///< threshold used (infinity: none)
  DepthSampling Depth;
  AssessStats Cells; ///< this rank's
};

bool RenderDistributed(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const DistributedOptions& dopt,
  Communicator& comm,
  const ParallelFor& pfor,
  DistributedResult& result);

/// Text table of the per-rank statistics in the shape of the paper's Table 3.
std::string DistributedTable(const DistributedResult& r);
/// JSON members (no braces) of the distributed statistics: mode, ranks, load_imbalance,
/// bytes_sent, threshold, per_rank [...].
std::string DistributedJSONMembers(const DistributedResult& r, Mode mode);
} // namespace hvr

#endif
