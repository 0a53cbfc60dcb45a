// Samples per ray chosen from the scene for a target error (SamplesPerRay = 0, "auto").
//
// Measured, not modelled: before the frame, three pilot frames render a sparse lattice of the
// image's tiles (one block in PilotStride^2, so a small share of the rays and of the cells'
// work): the exact integration (every ray piece integrated in closed form, the yardstick)
// and the sampled mode at PilotSamples[0] and PilotSamples[1]. Their errors against the exact
// pilot, at the Quantile of the covered pilot pixels (the largest channel error of a pixel),
// give the error of the midpoint rule on this scene and its order p (between 1, where the
// integrand jumps, and 2, where it is smooth): e(S) = e1 (S1 / S)^p. The choice is the
// smallest S with e(S) <= TargetError, clamped to [MinSamples, MaxSamples]. Everything the
// scene holds enters through the pilots: the visible depth range and the cells' depth extents
// along the view, the transfer function's steepest changes over the scalar change between
// samples, the opacity, the mesh's boundary. The pilots are ordinary frames (every rank takes
// part; the root measures and the choice is reduced, so every rank samples the same depths).
// A frame that repeats the last one's view, transfer function, data and options (on every
// rank) reuses its choice without pilots.
// Measured against the exact integration over a set of scenes: docs/AUTO-SAMPLES.md.
#ifndef HvrAutoSamples_h
#define HvrAutoSamples_h

#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{
struct AutoSamplesOptions
{
  double TargetError = 0.5 / 255; ///< largest channel error of a pixel, in [0, 1]
  int MinSamples = 16;
  int MaxSamples = 8192;
  double Quantile = 0.97; ///< of the covered pilot pixels that must meet the target
  int PilotSamples[2] = { 64, 256 };
  int PilotStride = 4;  ///< one image block in PilotStride x PilotStride is a pilot block
  double Margin = 0.85; ///< the fit aims at Margin x TargetError
};

struct SampleChoice
{
  int Samples = 0;
  /// What set S: "target error", "minimum", "maximum", "no visible cells" or
  /// "exact integration" (which needs no samples).
  std::string Bound;
  double EstimatedError = 0; ///< e(S) of the pilots' fit
  double Order = 0;          ///< p of the fit
  double PilotErrors[2] = { 0, 0 };
  double PilotShare = 0; ///< share of the image's blocks the pilots rendered
  bool Reused = false;   ///< the last frame's choice: the same view, data and options
};

/// The pilot blocks of an nx x ny grid of image blocks (row-major, 1: pilot): one in
/// s x s, s the largest stride up to `stride` that leaves at least 16 pilot blocks.
std::vector<uint8_t> PilotBlocks(int nx, int ny, int stride);

/// The choice from the pilots' W x H premultiplied RGBA images (the exact one and the sampled
/// ones at options.PilotSamples): only pixels covered in one of them count.
SampleChoice ChooseFromPilots(const std::vector<float>& exact,
  const std::vector<float>& sampled0,
  const std::vector<float>& sampled1,
  const AutoSamplesOptions& options);
} // namespace hvr

#endif
