// Rasterizing one tetrahedron into the ray segments of a screen tile: for every pixel of the
// cell's bounds, the samples k = First .. Last of the pixel's ray that lie inside the cell,
// with the scalar at sample First and its change per sample.
//
// Which samples are inside is decided exactly (HvrTetGeometry.h): for each face the ray's
// depths where the face's plane function is +Delta (surely inside beyond) and -Delta
// (possibly inside beyond) bound a "sure" and a "possible" sample range; samples in the sure
// range are inside, samples outside the possible range are not, and each sample between is
// decided by the exact predicates. The inside samples of a ray need not form an interval (a
// ray in a face plane has sample points that rounding puts on either side of it), so each run
// of inside samples is a segment of its own.
//
// Two implementations produce the same segments: RasterizeCellReference, the per-pixel,
// per-face derivation (four divisions per pixel), and RasterizeCell, which evaluates the face
// bounds as affine functions of the pixel (in 1/z for perspective, in z for parallel
// projection: the divisions move to the cell's set-up) and is the one the sampler runs.
// In exact integration mode (RasterizeCellExactReference, and RasterizeCellExact, its SIMD
// twin) a segment is instead the ray's interval of depth inside the cell, not a run of samples;
// a ray lying in a face's plane (parallel projection along a face, a face plane through the
// eye) is given to one of the face's two cells by the same exact predicates and perturbation
// (detail::GrazesFace).
#ifndef HvrRasterize_h
#define HvrRasterize_h

#include "HvrTetGeometry.h"
#include "HvrView.h"

#include <cstdint>
#include <vector>

namespace hvr
{
struct Segment
{
  uint32_t Pixel;      ///< index in the tile
  int32_t First, Last; ///< samples
  float Value;         ///< scalar at sample First
  float Slope;         ///< scalar change per sample
};

/// A ray's piece through a cell for the exact integration: the view depths where the ray
/// enters and leaves it (clipped to the frame's depth range and the ray's last depth), the
/// scalar at the entry and its change per unit of view depth. First is the sample slab the
/// entry lies in (the order and the chunk of the segment, as for sampled segments).
struct ExactSegment
{
  uint32_t Pixel; ///< index in the tile
  int32_t First;  ///< DepthSampling slab of ZIn
  float ZIn, ZOut;
  float Value, Slope;
};

/// Entries past their end that LastSample and RayA must have (a vector load may start at the
/// last pixel of a row).
constexpr int RasterPadding = 16;

/// The tile a cell is rasterized into.
struct RasterTile
{
  int X0 = 0, Y0 = 0, W = 0, H = 0; ///< pixels [X0, X0 + W) x [Y0, Y0 + H)
  /// Per tile pixel (row-major): the last sample its ray may take (-1: none, e.g. opaque);
  /// W H + RasterPadding entries.
  const int32_t* LastSample = nullptr;
  /// View::RayA of every image column (width + RasterPadding entries) and View::RayB of
  /// every image row: the same values, without a division per pixel.
  const double* RayA = nullptr;
  const double* RayB = nullptr;
};

/// Pixel rectangle (inclusive) of a cell inside the tile, and its sample range.
struct RasterCell
{
  int X0, Y0, X1, Y1; ///< tile-clipped bounds, image coordinates
  int64_t K0, K1;     ///< samples the cell may cover (from its depth range)
};

/// Appends the cell's segments to `out`; `exactTests` counts the samples decided exactly.
void RasterizeCellReference(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  std::vector<Segment>& out,
  int64_t& exactTests);

/// The same segments, faster.
void RasterizeCell(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  std::vector<Segment>& out,
  int64_t& exactTests);

/// Appends the cell's pieces of ray for the exact integration: every pixel of the cell's
/// bounds whose ray meets the cell's interior over a positive length, from the faces' plane
/// functions (no margin: where a piece starts and ends to within rounding does not matter to
/// an integral, unlike which cell a sample belongs to). `lastDepth` (tile pixels, optional)
/// is the view depth beyond which a ray takes nothing (opaque geometry). The per-pixel
/// reference.
void RasterizeCellExactReference(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const float* lastDepth,
  std::vector<ExactSegment>& out);

/// The same pieces, bit for bit, a vector of pixels at a time (HvrRasterizeSIMD.cxx); the one
/// the sampler runs. `lastDepth` needs no padding.
void RasterizeCellExact(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const float* lastDepth,
  std::vector<ExactSegment>& out);
} // namespace hvr

#endif
