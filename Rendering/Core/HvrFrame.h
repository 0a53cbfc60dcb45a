// One frame on one process: assess, sample, composite. The VTK mapper and the tests drive
// the core through this; the distributed scheme reuses the same pieces.
#ifndef HvrFrame_h
#define HvrFrame_h

#include "HvrCompositor.h"
#include "HvrSampler.h"

#include <string>
#include <utility>
#include <vector>

namespace hvr
{
struct FrameStats
{
  std::vector<std::pair<std::string, double>> Phases; ///< name -> seconds, in order
  double TotalSeconds = 0;
  AssessStats Cells;
  SampleStats Sampling;
  CompositeStats Compositing;
  DepthSampling Depth;
  int Width = 0, Height = 0;
};

struct FrameResult
{
  std::vector<float> RGBA; ///< premultiplied, 4 floats per pixel, row 0 at the bottom
  FrameStats Stats;
};

/// Renders the mesh on this process alone. Returns false if the view is invalid.
bool RenderFrame(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const ParallelFor& pfor,
  FrameResult& result);

/// The sampling a frame uses for the visible depth range [zmin, zmax] (empty if zmin > zmax).
DepthSampling MakeDepthSampling(double zmin, double zmax, int samplesPerRay);
} // namespace hvr

#endif
