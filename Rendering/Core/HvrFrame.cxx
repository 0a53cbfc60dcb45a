#include "HvrFrame.h"

#include <algorithm>
#include <chrono>

namespace hvr
{
namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

DepthSampling MakeDepthSampling(double zmin, double zmax, int samplesPerRay)
{
  DepthSampling ds;
  if (!(zmax > zmin) || samplesPerRay <= 0)
  {
    ds.Count = 0;
    return ds;
  }
  ds.Begin = zmin;
  ds.Count = samplesPerRay;
  ds.Step = (zmax - zmin) / samplesPerRay;
  return ds;
}

bool RenderFrame(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const SamplerOptions& options,
  const ParallelFor& pfor,
  FrameResult& result)
{
  FrameStats& st = result.Stats;
  st = FrameStats();
  result.RGBA.clear();
  if (!view.IsValid())
  {
    return false;
  }
  st.Width = view.Width();
  st.Height = view.Height();
  const double t0 = Now();
  Sampler sampler;
  Rect all;
  all.X1 = view.Width();
  all.Y1 = view.Height();
  sampler.Assess(mesh, view, tf, all, pfor, st.Cells);
  const double t1 = Now();
  st.Depth = MakeDepthSampling(sampler.DepthMin(), sampler.DepthMax(), options.SamplesPerRay);
  PartialImage partials;
  sampler.Sample(mesh, view, tf, st.Depth, options, pfor, partials, st.Sampling);
  const double t2 = Now();
  CompositePartials(partials, pfor, result.RGBA, st.Compositing);
  const double t3 = Now();
  st.Phases = { { "assess", t1 - t0 }, { "sample", t2 - t1 }, { "composite", t3 - t2 } };
  st.TotalSeconds = t3 - t0;
  return true;
}
} // namespace hvr
