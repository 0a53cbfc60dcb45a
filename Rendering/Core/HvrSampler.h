// Object-order sampler (paper section 3.3.1): cell assessment, sampling of cells into
// per-pixel partial composites, with a bounded sample storage.
//
// One frame, on one process, goes
//   Assess()   parallel over cells: cull (frustum, transfer-function opacity, invalid cells),
//              screen bounds and depth range of the visible cells;
//   -- the caller fixes the depth sampling (from the local or the global depth range) --
//   Sample()   cells are binned to screen tiles x depth chunks (parallel over cells), then
//              parallel over tiles, each tile walks its depth chunks front to back: the cells
//              of a chunk are rasterized in object order into ray segments (pixel, first and
//              last sample, scalar at the first sample and its slope), the segments are
//              ordered along each ray, sampled through the transfer function and composited
//              into partials (parallel over pixels, tile by tile).
// Sample storage is per thread and bounded by TileSize^2 * ChunkDepth segments whatever the
// number of samples per ray; nothing of size W x H x S is ever allocated.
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

#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{

struct Rect
{
  int X0 = 0, Y0 = 0, X1 = 0, Y1 = 0; ///< pixels [X0, X1) x [Y0, Y1)
  bool Empty() const { return X1 <= X0 || Y1 <= Y0; }
};

struct SamplerOptions
{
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
  int64_t Segments = 0;        ///< (pixel, cell) runs
  int64_t Partials = 0;        ///< partial composites produced
  int64_t ExactTests = 0;      ///< samples decided by the exact predicates
  int64_t PeakSampleBytes = 0; ///< sample storage (all threads) at its peak
  int64_t TerminatedRays = 0;
};

/// Partial composites of a frame, grouped by pixel, in depth order within a pixel.
struct PartialImage
{
  int Width = 0, Height = 0;
  std::vector<int64_t> Offsets; ///< W*H+1 offsets into Partials
  std::vector<Partial> Partials;
  void Clear(int w, int h);
};

/// A cell that survived the assessment: its screen bounds and depth range.
struct VisibleCell
{
  int64_t Id;             ///< tetrahedron of the mesh
  float ZMin, ZMax;       ///< view-depth range, rounded outwards
  int32_t X0, Y0, X1, Y1; ///< inclusive pixel bounds, clipped to the region
};

class Sampler
{
public:
  /// Cull and measure the cells. `region` restricts the image part of interest.
  void Assess(const TetMesh& mesh,
    const View& view,
    const TransferFunction& tf,
    const Rect& region,
    const ParallelFor& pfor,
    AssessStats& stats);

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

private:
  std::vector<VisibleCell> Cells;
  std::vector<double> Points;
  Rect Region;
  double ZMin = 1, ZMax = 0;
};

} // namespace hvr

#endif
