// Samples per ray chosen from the scene for a target error (SamplesPerRay = 0, "auto").
//
// The sampled picture is a midpoint rule along every ray: sample k stands for the slab of
// view depth [z_k - dz/2, z_k + dz/2], of world length h = dz L (L: world length per unit of
// view depth, HvrView.h). Where the integrand (the attenuation tau and the emission c tau of
// the transfer function along the ray) is smooth, the rule's error per ray is of order h^2;
// where it jumps, of order h. Every visible cell adds to a ray's error, in optical units
// (the error of an opacity or a premultiplied colour in [0, 1]):
//   - kinks:   the integrand is linear within a cell and a transfer-function interval and
//              changes slope where the ray crosses a breakpoint of the transfer function
//              (the transfer function's steepest change over the scalar change between
//              samples: |g| times the slope changes met, g the cell's scalar gradient in
//              table entries per world length) or a face (the scalar's rate along the ray
//              changes there by about the spread of the gradients of the cells around: the
//              slope times that spread). A slope change D costs at most h^2 D / 8, seen
//              through the material in front of it (on average (1 - T) / depth of a ray of
//              optical depth `depth` and transmittance T).
//   - opacity: even with tau linear, the transmittance curves: about h^2 tau^2 / 24 on an
//              opaque ray (tau the largest attenuation the ray meets).
//   - jumps:   where the integrand jumps (the ray enters or leaves the mesh where the
//              transfer function is not transparent: the front-most and back-most visible
//              cells of a bin; every face with cell data), the rule's error is up to
//              h |jump| / 2 times what is seen through the ray: moving the entry by d adds
//              or removes a slab of opacity tau d in front of the rest, whose transmittance
//              T = exp(-optical depth of the bin) weighs it (an opaque ray hides its jumps).
// The sums run along the rays: they are accumulated per coarse screen bin (BinsPerSide^2 over
// the image, each cell spread over the bins its screen bounds touch by area, so a bin holds
// the average over its pixels of the sums along their rays) and reduced over the ranks. The
// choice is the smallest S whose estimated error is within the target in the Quantile of the
// covered bins; the cells' depth extents enter through the number of cells a ray crosses
// (their kinks add up) and the visible depth range D through S = D L / h.
// Measured against the exact integration: docs/AUTO-SAMPLES.md.
#ifndef HvrAutoSamples_h
#define HvrAutoSamples_h

#include "HvrComm.h"
#include "HvrMesh.h"
#include "HvrParallel.h"
#include "HvrSampler.h"
#include "HvrTransferFunction.h"
#include "HvrView.h"

#include <functional>
#include <string>
#include <vector>

namespace hvr
{
struct AutoSamplesOptions
{
  double TargetError = 0.5 / 255; ///< in optical units (1: full intensity)
  int MinSamples = 16;
  int MaxSamples = 8192;
  double Quantile = 0.99; ///< of the covered screen bins that must meet the target
};

/// What the visible cells ask of the sampling, per screen bin (BinsPerSide^2 bins,
/// row-major, Fields values each). Reduce() combines the ranks' needs collectively.
struct SampleNeeds
{
  static constexpr int BinsPerSide = 32;
  /// Per bin, summed over the cells by their share of the bin's pixels unless noted:
  enum Field
  {
    Kinks,     ///< |g| x the slope changes at breakpoints in the cell's range (1 / length^2)
    Slope,     ///< steepest slope of the cell's range (per table entry, 1 / length)
    GradX,     ///< Slope x g (a moment of the gradients, for their spread)
    GradY,     ///<
    GradZ,     ///<
    GradNorm,  ///< Slope x |g|^2
    Jumps,     ///< integrand of cells with cell data (1 / length)
    Depth,     ///< optical depth (mean tau x half the depth extent x L)
    Opacity,   ///< largest tau met (maximum)
    Front,     ///< view depth of the front-most cell (minimum)
    FrontJump, ///< integrand where the ray enters the front-most cell
    Back,      ///< view depth of the back-most cell (maximum)
    BackJump,  ///< integrand where the ray leaves the back-most cell
    Fields
  };
  std::vector<double> Bins;
  double& At(int bin, Field f) { return this->Bins[static_cast<size_t>(bin) * Fields + f]; }
  double At(int bin, Field f) const { return this->Bins[static_cast<size_t>(bin) * Fields + f]; }
  void Clear();
  /// Adds `other` (the needs of more cells, on this rank) to these.
  void Merge(const SampleNeeds& other);
};

/// Accumulates the needs of the visible cells of the last Sampler::Assess (its view-space
/// points, the mesh's scalars) into `needs` (cleared first).
void MeasureSampleNeeds(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const Sampler& cells,
  const ParallelFor& pfor,
  SampleNeeds& needs);

/// Combines every rank's needs into every rank's (collective: three reductions through
/// `reduce`, Communicator::AllReduce or a wrapper of it).
void ReduceSampleNeeds(SampleNeeds& needs,
  const std::function<void(double*, int, ReduceOp)>& reduce);

struct SampleChoice
{
  int Samples = 0;
  /// What set S: "transfer function" (kinks), "opacity", "jumps", "minimum", "maximum",
  /// or "no visible cells".
  std::string Bound;
  double EstimatedError = 0; ///< the model's error at the quantile bin with the chosen S
};

/// The smallest S in [MinSamples, MaxSamples] that meets the target, for a visible depth
/// range [zmin, zmax] of view depth and the reduced needs.
SampleChoice ChooseSamples(const SampleNeeds& needs,
  const View& view,
  double zmin,
  double zmax,
  const AutoSamplesOptions& options);
} // namespace hvr

#endif
