// Object-order sampler (paper section 3.3.1): cell assessment, sampling of cells into
// per-pixel partial composites, with a bounded sample storage.
//
// One frame, on one process, goes
//   Assess()   (HvrAssess.cxx) parallel over points: view-space coordinates, screen
//              position, frustum outcodes and transfer-function coordinate of every point;
//              then parallel over cells: cull (frustum, transfer-function opacity, invalid
//              cells, cells covering no pixel centre) and record the visible cells' tight
//              screen bounds and depth ranges, written in place (a count pass, a write pass).
//   -- the caller fixes the depth sampling (from the local or the global depth range) --
//   Sample()   (HvrSampler.cxx) cells are binned to screen tiles by the depth chunk of their
//              nearest sample (parallel over cells); then parallel over tiles, each tile walks
//              its chunks front to back: the chunk's cells are rasterized once each into ray
//              segments (pixel, first and last sample, scalar at the first sample and its
//              slope; HvrRasterize.h), and every segment that starts within the chunk is
//              sampled through the transfer function and composited into partials
//              (HvrSampleKernel.h), pixel by pixel in depth order; segments starting deeper
//              wait for their chunk. A tile stops once all its rays are opaque.
// Sample storage is per thread and bounded by TileSize^2 x (cells along a ray) segments,
// whatever the number of samples per ray; nothing of size W x H x S is ever allocated. The
// sampler keeps its buffers from frame to frame.
//
// Exactly-once sampling: a sample point belongs to a cell iff it lies inside it according
// to exact orientation predicates with a symbolic perturbation of the point (see
// HvrPredicates.h). The fast path only decides samples that are farther than a proven
// floating-point error bound from every face; the others go through the exact test.
#ifndef HvrSampler_h
#define HvrSampler_h

#include "HvrMesh.h"
#include "HvrParallel.h"
#include "HvrPartial.h"
#include "HvrTransferFunction.h"
#include "HvrView.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hvr
{

struct Rect
{
  int X0 = 0, Y0 = 0, X1 = 0, Y1 = 0; ///< pixels [X0, X1) x [Y0, Y1)
  bool Empty() const { return X1 <= X0 || Y1 <= Y0; }
};

/// How a ray's colour is computed: from samples (the paper's method) or by integrating every
/// ray piece through a cell exactly (HvrExactKernel.h).
enum class Integration
{
  Sampled,
  Exact
};

/// The most samples per ray a frame takes (a larger SamplesPerRay is an error): sample indices
/// and counts are 32-bit, partial depths floats (1 / S must stay far above their rounding, see
/// PartialDepthTolerance), and the mapper and hybrid-render clamp or refuse beyond it.
constexpr int MaxSamplesPerRay = 1000000;

struct SamplerOptions
{
  hvr::Integration Integration = Integration::Sampled;
  int SamplesPerRay = 512;
  /// A ray stops once its opacity reaches this value (>= 1 disables early termination).
  float TerminationOpacity = 0.999f;
  int TileSize = 32;    ///< screen tile edge in pixels
  int ChunkDepth = 128; ///< samples per depth chunk
  /// Optional W x H view depths beyond which a ray takes no sample (opaque geometry).
  const float* DepthLimit = nullptr;
  /// Optional, one byte per visible cell of the last Assess() (Visible() order): only
  /// cells with a non-zero byte are sampled (the small cells of the hybrid scheme).
  const std::vector<uint8_t>* CellMask = nullptr;
  /// Optional, one byte per TileSize block of the image (row-major over the whole image):
  /// only blocks with a non-zero byte are sampled (the tiles this rank owns). The region of
  /// the last Assess() must then start on a block corner.
  const std::vector<uint8_t>* TileMask = nullptr;
  /// Optional: called on the calling thread between waves of tiles with the fraction of the
  /// tiles sampled so far; returning false stops the sampling there (SampleStats::Aborted).
  const std::function<bool(double)>* Progress = nullptr;
};

struct AssessStats
{
  int64_t Total = 0;
  int64_t CulledFrustum = 0;
  int64_t CulledOpacity = 0;
  int64_t Invalid = 0; ///< bad point ids, non-finite coordinates or scalars, zero volume
  int64_t Visible = 0;
  int64_t BadIds = 0;
  int64_t NonFinite = 0;
  int64_t Degenerate = 0;
};

struct SampleStats
{
  int64_t CellsSampled = 0;    ///< visible cells that covered at least one sample
  int64_t Samples = 0;         ///< samples evaluated through the transfer function
  int64_t Pieces = 0;          ///< exact mode: ray pieces integrated in closed form
  int64_t Segments = 0;        ///< (pixel, cell) runs
  int64_t Partials = 0;        ///< partial composites produced
  int64_t ExactTests = 0;      ///< samples decided by the exact predicates
  int64_t PeakSampleBytes = 0; ///< sample storage (all threads) at its peak
  int64_t TerminatedRays = 0;
  bool Aborted = false; ///< SamplerOptions::Progress stopped the sampling
};

/// Partial composites of a frame, grouped by pixel, in depth order within a pixel.
struct PartialImage
{
  int Width = 0, Height = 0;
  std::vector<int64_t> Offsets; ///< W*H+1 offsets into Partials
  std::vector<Partial> Partials;
  void Clear(int w, int h);
};

/// A cell that survived the assessment: its screen bounds and depth range (20 bytes).
struct VisibleCell
{
  uint32_t Cell;          ///< tetrahedron of the mesh; bit 31: negatively oriented in view space
  float ZMin, ZMax;       ///< view-depth range, rounded outwards
  int16_t X0, Y0, X1, Y1; ///< inclusive bounds of the pixels whose centre it may cover
  int64_t Tet() const { return static_cast<int64_t>(this->Cell & 0x7fffffffu); }
  /// Orient3D of the vertices in mesh order: +1 or -1.
  int Orientation() const { return (this->Cell >> 31) ? -1 : 1; }
};
static_assert(sizeof(VisibleCell) == 20, "a visible cell is 20 bytes");

/// What the assessment knows of a point (13 bytes, kept apart from its view coordinates).
struct PointInfo
{
  float X, Y;      ///< screen position (pixel centres at i + 0.5); only meaningful in front
  float TF;        ///< transfer-function table coordinate of the point's scalar
  uint8_t Outcode; ///< view-frustum side bits (1 left, 2 right, 4 bottom, 8 top, 16 near,
                   ///< 32 far), 64: non-finite coordinate or scalar
};

class Sampler
{
public:
  Sampler();
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  /// Cull and measure the cells. `region` restricts the image part of interest. Returns
  /// false (with a message, and no visible cell) for a mesh the sampler cannot index (more
  /// than 2^31 - 1 tetrahedra on one process).
  bool Assess(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const Rect& region,
    const ParallelFor& pfor,
    AssessStats& stats,
    std::string& error);

  /// View-depth range covered by the visible cells (empty if none: lo > hi).
  double DepthMin() const { return this->ZMin; }
  double DepthMax() const { return this->ZMax; }

  /// Sample the visible cells with the given depth sampling into partials. Returns false
  /// (with a message, sampling nothing) if the options' masks do not fit this frame.
  bool Sample(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const DepthSampling& depth,
    const SamplerOptions& options,
    const ParallelFor& pfor,
    PartialImage& out,
    SampleStats& stats,
    std::string& error);

  /// The visible cells of the last Assess(), in mesh order.
  const std::vector<VisibleCell>& Visible() const { return this->Cells; }

  /// View-space coordinates of the mesh points (3 per point) of the last Assess().
  const double* ViewPoints() const { return this->Points.data(); }

  /// Bytes the sampler holds between frames (its buffers' capacities).
  int64_t RetainedBytes() const;

  struct Buffers; ///< the buffers kept from frame to frame (HvrSampler.cxx)
  struct Job;     ///< one Sample() call's inputs (HvrSampler.cxx)

private:
  void BinCells(const Job& job);
  void SampleTiles(const Job& job, SampleStats& stats);
  template<class Mode>
  void SampleTilesIn(const Job& job, std::atomic<uint8_t>* touched, SampleStats& stats);
  void GatherPartials(const Job& job, PartialImage& out, SampleStats& stats);
  void ProjectPoints(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const ParallelFor& pfor);
  void CullCells(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const ParallelFor& pfor,
    AssessStats& stats);
  void RecordCells(const TetMesh& mesh, const View& view, const ParallelFor& pfor);

  std::vector<VisibleCell> Cells;
  std::vector<double> Points;
  std::vector<PointInfo> Info;
  std::vector<uint8_t> Verdict;      ///< per tet: why it was culled, or its orientation
  std::vector<int64_t> BlockVisible; ///< visible cells per block of tets (then offsets)
  std::vector<AssessStats> BlockStats;
  std::vector<double> BlockRange;
  Buffers* Kept;
  Rect Region;
  double ZMin = 1, ZMax = 0;
};

} // namespace hvr

#endif
