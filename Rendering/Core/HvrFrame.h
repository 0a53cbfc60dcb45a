// One frame of the renderer (paper sections 3-4) on any hvr::Communicator. One process is the
// same frame on a one-rank communicator, with the exchanges skipped.
//
// Render() runs the steps in this order; each is timed as the statistics row of its name:
//   AssessCells         3.1    every rank culls its own cells (frustum, transfer-function
//                              opacity, invalid cells) and finds their screen bounds and depth
//                              ranges; the depth range is reduced over the ranks so that every
//                              rank samples the same depths            -> Assessment
//   ClassifyCells       3.1    (Hybrid, several ranks) a visible cell is large if it covers more
//                              estimated samples than the threshold (fixed, or chosen by the
//                              cost model from every rank's histogram) -> Classification
//   AssignTiles         3.4    image blocks are dealt to the ranks by the reduced estimated
//                              image-order cost (HvrCostModel.h)       -> TileAssignment
//   SampleSmallCells    3.3.1  small cells are sampled where they live, in object order, into
//                              partial composites                      -> SmallPartials
//   ExchangeLargeCells  3.4    large cells go, with their vertices and scalars, to the owner of
//                              every tile their screen bounds touch (direct send)
//   SampleLargeCells    3.5.1  owners sample the large cells they received, only inside their
//                              tiles                                   -> LargePartials
//   ExchangePartials    3.4    small cells' partials go to the owner of their pixel (direct send)
//   CompositePixels     3.5.2  each owner orders its pixels' partials by depth and composites
//                              them front to back (eq. 3)              -> this rank's tiles
//   CollectImage        3.5.3  tiles are gathered on a root, on all ranks, or left in place
//   GatherStatistics           every rank's row on every rank, the load imbalance and the
//                              frame's verdict
// Every rank makes every collective call whatever its piece (empty, all culled, a message it
// cannot unpack), so a frame never deadlocks. The ranks first agree on everything that shapes
// the messages (image size, mode, samples per ray, tile size, collection); a frame they
// disagree on, or a malformed message, fails on every rank with the failing rank's message.
#ifndef HvrFrame_h
#define HvrFrame_h

#include "HvrAutoSamples.h"
#include "HvrComm.h"
#include "HvrSampler.h"
#include "HvrStatistics.h"
#include "HvrTiles.h"
#include "HvrWire.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hvr
{
struct FrameOptions
{
  /// Samples per ray, early termination, brick sizes, depth limit (the frame sets the masks).
  /// SamplesPerRay <= 0: chosen per frame from the scene for AutoSamples' target error
  /// (HvrAutoSamples.h), the same on every rank.
  SamplerOptions Sampling;
  AutoSamplesOptions AutoSamples;
  /// Optional, one byte per TileSize block of the image (row-major): only the blocks with a
  /// non-zero byte are rendered (the pilot frames of AutoSamples); the others stay empty.
  const std::vector<uint8_t>* OnlyBlocks = nullptr;
  hvr::Mode Mode = Mode::Hybrid;
  /// Estimated samples above which a cell is large; < 0: automatic; +inf: none is large
  /// (identical to ObjectOrder); 0: every cell is large (pure image order). One rank: no cell
  /// is large.
  double Threshold = -1;
  /// Rank that receives the whole image; -1: every rank; -2: none (each rank's image holds
  /// only its own tiles, for an outer compositor such as IceT).
  int CollectRank = 0;
  /// Optional: this rank's progress through the frame (0 .. 1), on the calling thread.
  std::function<void(double)> Progress;
  /// Optional: asked on the calling thread between waves of sampling whether to stop (the
  /// render window's abort check). A frame stopped on one rank stops on all: the ranks agree
  /// after each sampling step, so every rank still makes the same collective calls.
  std::function<bool()> Abort;
};

struct FrameResult
{
  bool Ok = false;
  bool Aborted = false; ///< stopped by FrameOptions::Abort (on some rank): no image
  std::string Error;    ///< this rank's message, or that the frame failed on another rank
  int Width = 0, Height = 0;
  /// W x H premultiplied RGBA floats, row 0 at the bottom: the whole image on the collecting
  /// rank(s), this rank's own tiles (zero elsewhere) on the others.
  std::vector<float> RGBA;
  FrameStatistics Stats;
};

/// What the assessment leaves for the later steps (the cells themselves are in the sampler).
struct Assessment
{
  DepthSampling Depth; ///< the same on every rank
  bool AutoSamples = false;
  SampleChoice Samples; ///< with AutoSamples: what the pilot frames measured
};

struct Classification
{
  std::vector<uint8_t> Small; ///< per visible cell: 1 small, 0 large
  int64_t Large = 0;
  double Threshold = 0; ///< +inf: no cell is large
};

struct TileAssignment
{
  TileGrid Grid;
  std::vector<int> Owner;   ///< rank of every block
  std::vector<uint8_t> Own; ///< per block: owned by this rank
  Rect Bounds;              ///< bounding rectangle of this rank's blocks
};

class Frame
{
public:
  /// Renders one frame: Begin, every step below in order, End. Collective on `comm`.
  /// Returns result.Ok. The Frame keeps its buffers for the next frame.
  bool Render(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const FrameOptions& options,
    Communicator& comm,
    const ParallelFor& pfor,
    FrameResult& result);

  /// @name The steps, in the order Render() calls them.
  ///@{
  void Begin(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const FrameOptions& options,
    Communicator& comm,
    const ParallelFor& pfor,
    FrameResult& result);
  void AssessCells();
  void ClassifyCells();
  void AssignTiles();
  void SampleSmallCells();
  void ExchangeLargeCells();
  void SampleLargeCells();
  void ExchangePartials();
  void CompositePixels();
  void CollectImage();
  void GatherStatistics();
  bool End();
  ///@}

  /// @name Intermediate results of the steps (valid after the step ran).
  ///@{
  const Assessment& Assessed() const { return this->Assess; }
  const Classification& Classes() const { return this->Classify; }
  const TileAssignment& Tiles() const { return this->Assign; }
  const PartialImage& SmallCellPartials() const { return this->SmallPartials; }
  ///@}

private:
  class StepTimer;
  void Fail(const std::string& message);
  std::function<bool(double)> SamplingProgress(double from, double to);
  void AgreeToStop();
  int ChooseSamplesPerRay(double zmin, double zmax);
  std::vector<double> PilotFingerprint(double zmin, double zmax) const;
  bool RenderPilots(double zmin,
    double zmax,
    const std::vector<uint8_t>& blocks,
    std::vector<float> (&rgba)[3]);
  void Reduce(double* values, int n, ReduceOp op);
  bool Exchange(const std::vector<Bytes>& out, std::vector<Bytes>& in, std::string& error);
  void Gather(const Bytes& mine, std::vector<Bytes>& all, int root);
  int OwnerOf(uint32_t pixel) const;

  // Inputs of the frame being rendered.
  const TetMesh* Mesh = nullptr;
  const View* V = nullptr;
  const TransferFunction* TF = nullptr;
  FrameOptions Options;
  Communicator* Comm = nullptr;
  const ParallelFor* For = nullptr;
  FrameResult* Out = nullptr;
  int Rank = 0, Ranks = 1, W = 0, H = 0;
  bool Failed = false, Agreed = true;
  bool StopHere = false, Stopped = false; // asked to stop on this rank / on some rank
  std::string Error;
  double StartSeconds = 0, CommSeconds = 0;
  RankStatistics Row;

  // Intermediate results, kept across frames so that their storage is reused.
  Sampler Cells;
  Assessment Assess;
  Classification Classify;
  TileAssignment Assign;
  PartialImage SmallPartials;
  std::vector<LargeCell> ReceivedCells;
  Sampler LargeCellSampler;
  PartialImage LargePartials;
  std::vector<PixelPartial> ReceivedPartials;
  std::vector<int64_t> OwnOffsets, Cursor;
  std::vector<Partial> OwnPartials;
  TileImage OwnTile;
  std::vector<Bytes> Outbox, Inbox;
  std::unique_ptr<Frame> Pilot; // the pilot frames of automatic samples per ray (parallel)
  PartialImage PilotPartials;   // and their partials (one rank)
  std::vector<double> PilotKey; // what the last choice was made for (PilotFingerprint)
  SampleChoice PilotChoice;
};

/// One process: a Frame on a one-rank communicator.
bool RenderFrame(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const ParallelFor& pfor,
  FrameResult& result);
} // namespace hvr

#endif
