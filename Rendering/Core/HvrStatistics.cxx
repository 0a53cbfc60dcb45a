#include "HvrStatistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hvr
{
const char* ModeName(Mode mode)
{
  return mode == Mode::Hybrid ? "hybrid" : "object-order";
}

const char* StepName(Step step)
{
  static const char* names[] = { "assess",
    "classify",
    "assign_tiles",
    "sample_small_cells",
    "exchange_large_cells",
    "sample_large_cells",
    "exchange_partials",
    "composite",
    "collect" };
  const int s = static_cast<int>(step);
  return s >= 0 && s < StepCount ? names[s] : "?";
}

RankStatistics FrameStatistics::Totals() const
{
  RankStatistics t;
  for (const RankStatistics& r : this->PerRank)
  {
    for (int s = 0; s < StepCount; ++s)
    {
      t.Seconds[s] = std::max(t.Seconds[s], r.Seconds[s]);
    }
    t.TotalSeconds = std::max(t.TotalSeconds, r.TotalSeconds);
    t.BusySeconds = std::max(t.BusySeconds, r.BusySeconds);
    t.Cells.Total += r.Cells.Total;
    t.Cells.CulledFrustum += r.Cells.CulledFrustum;
    t.Cells.CulledOpacity += r.Cells.CulledOpacity;
    t.Cells.Invalid += r.Cells.Invalid;
    t.Cells.Visible += r.Cells.Visible;
    t.Cells.BadIds += r.Cells.BadIds;
    t.Cells.NonFinite += r.Cells.NonFinite;
    t.Cells.Degenerate += r.Cells.Degenerate;
    t.SmallCells += r.SmallCells;
    t.LargeCells += r.LargeCells;
    t.Sampling.CellsSampled += r.Sampling.CellsSampled;
    t.Sampling.Samples += r.Sampling.Samples;
    t.LargeCellSamples += r.LargeCellSamples;
    t.Sampling.Pieces += r.Sampling.Pieces;
    t.Sampling.Segments += r.Sampling.Segments;
    t.Sampling.Partials += r.Sampling.Partials;
    t.Sampling.ExactTests += r.Sampling.ExactTests;
    t.Sampling.TerminatedRays += r.Sampling.TerminatedRays;
    t.Sampling.PeakSampleBytes = std::max(t.Sampling.PeakSampleBytes, r.Sampling.PeakSampleBytes);
    t.PartialsSent += r.PartialsSent;
    t.PartialsReceived += r.PartialsReceived;
    t.LargeCellsSent += r.LargeCellsSent;
    t.LargeCellsReceived += r.LargeCellsReceived;
    t.BytesSent += r.BytesSent;
    t.BytesReceived += r.BytesReceived;
    t.OwnedPixels += r.OwnedPixels;
    t.OverlappingPartials += r.OverlappingPartials;
  }
  return t;
}

const RankStatistics& FrameStatistics::Mine() const
{
  static const RankStatistics none;
  return this->Rank >= 0 && this->Rank < static_cast<int>(this->PerRank.size())
    ? this->PerRank[this->Rank]
    : none;
}

namespace
{
nlohmann::ordered_json StepsJSON(const RankStatistics& r)
{
  nlohmann::ordered_json phases = nlohmann::ordered_json::object();
  for (int s = 0; s < StepCount; ++s)
  {
    phases[StepName(static_cast<Step>(s))] = r.Seconds[s];
  }
  return phases;
}

nlohmann::ordered_json RankJSON(const RankStatistics& r, size_t rank)
{
  nlohmann::ordered_json j;
  j["rank"] = rank;
  j["phases"] = StepsJSON(r);
  j["phases"]["total"] = r.TotalSeconds;
  j["busy_seconds"] = r.BusySeconds;
  j["cells"] = { { "total", r.Cells.Total },
    { "small", r.SmallCells },
    { "large", r.LargeCells },
    { "culled", r.Cells.CulledFrustum + r.Cells.CulledOpacity } };
  j["samples"] = r.Sampling.Samples;
  j["pieces"] = r.Sampling.Pieces;
  j["segments"] = r.Sampling.Segments;
  j["partials_made"] = r.Sampling.Partials;
  j["partials_sent"] = r.PartialsSent;
  j["partials_received"] = r.PartialsReceived;
  j["large_cells_sent"] = r.LargeCellsSent;
  j["large_cells_received"] = r.LargeCellsReceived;
  j["large_cell_samples"] = r.LargeCellSamples;
  j["bytes_sent"] = r.BytesSent;
  j["bytes_received"] = r.BytesReceived;
  j["owned_pixels"] = r.OwnedPixels;
  return j;
}
} // namespace

nlohmann::ordered_json StatisticsJSON(const FrameStatistics& st)
{
  const RankStatistics t = st.Totals();
  const RankStatistics& me = st.Mine();
  nlohmann::ordered_json j;
  j["total_seconds"] = me.TotalSeconds + st.StatisticsSeconds;
  j["phases"] = StepsJSON(me);
  j["phases"]["statistics"] = st.StatisticsSeconds;
  j["cells"] = { { "total", t.Cells.Total },
    { "culled_frustum", t.Cells.CulledFrustum },
    { "culled_opacity", t.Cells.CulledOpacity },
    { "invalid", t.Cells.Invalid },
    { "visible", t.Cells.Visible },
    { "small", t.SmallCells },
    { "large", t.LargeCells },
    { "sampled", t.Sampling.CellsSampled } };
  j["samples"] = t.Sampling.Samples;
  j["pieces"] = t.Sampling.Pieces;
  j["segments"] = t.Sampling.Segments;
  j["partials"] = t.Sampling.Partials;
  j["exact_tests"] = t.Sampling.ExactTests;
  j["terminated_rays"] = t.Sampling.TerminatedRays;
  j["peak_sample_bytes"] = t.Sampling.PeakSampleBytes;
  j["overlapping_partials"] = t.OverlappingPartials;
  j["image"] = { st.Width, st.Height };
  j["samples_per_ray"] = st.Depth.Count;
  j["samples_auto"] = nlohmann::ordered_json();
  if (st.AutoSamples)
  {
    const SampleChoice& c = st.Samples;
    j["samples_auto"] = { { "target_error", st.TargetError },
      { "bound", c.Bound },
      { "estimated_error", c.EstimatedError },
      { "order", c.Order },
      { "pilot_errors", { c.PilotErrors[0], c.PilotErrors[1] } },
      { "pilot_share", c.PilotShare },
      { "reused", c.Reused } };
  }
  j["depth_range"] = { st.Depth.Begin, st.Depth.Begin + st.Depth.Step * st.Depth.Count };
  j["mode"] = ModeName(st.Mode);
  j["integration"] = st.Integration == Integration::Exact ? "exact" : "sampled";
  j["ranks"] = st.PerRank.size();
  j["load_imbalance"] = st.LoadImbalance;
  j["bytes_sent"] = t.BytesSent;
  j["threshold"] =
    std::isinf(st.Threshold) ? nlohmann::ordered_json() : nlohmann::ordered_json(st.Threshold);
  j["per_rank"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < st.PerRank.size(); ++r)
  {
    j["per_rank"].push_back(RankJSON(st.PerRank[r], r));
  }
  return j;
}

std::string StatisticsTable(const FrameStatistics& st)
{
  std::ostringstream o;
  char buf[256];
  o << "phase (seconds)     ";
  for (size_t i = 0; i < st.PerRank.size(); ++i)
  {
    std::snprintf(buf, sizeof(buf), "   rank %-3zu", i);
    o << buf;
  }
  o << "\n";
  auto row = [&](const char* name, const auto& value, const char* fmt)
  {
    std::snprintf(buf, sizeof(buf), "%-20s", name);
    o << buf;
    for (const RankStatistics& r : st.PerRank)
    {
      std::snprintf(buf, sizeof(buf), fmt, static_cast<double>(value(r)));
      o << buf;
    }
    o << "\n";
  };
  for (int s = 0; s < StepCount; ++s)
  {
    row(
      StepName(static_cast<Step>(s)),
      [s](const RankStatistics& r) { return r.Seconds[s]; },
      " %10.4f");
  }
  row(
    "total", [](const RankStatistics& r) { return r.TotalSeconds; }, " %10.4f");
  row(
    "busy", [](const RankStatistics& r) { return r.BusySeconds; }, " %10.4f");
  row(
    "cells", [](const RankStatistics& r) { return r.Cells.Total; }, " %10.0f");
  row(
    "culled cells",
    [](const RankStatistics& r) { return r.Cells.CulledFrustum + r.Cells.CulledOpacity; },
    " %10.0f");
  row(
    "invalid cells", [](const RankStatistics& r) { return r.Cells.Invalid; }, " %10.0f");
  row(
    "small cells", [](const RankStatistics& r) { return r.SmallCells; }, " %10.0f");
  row(
    "large cells", [](const RankStatistics& r) { return r.LargeCells; }, " %10.0f");
  row(
    "samples", [](const RankStatistics& r) { return r.Sampling.Samples; }, " %10.0f");
  if (st.Integration == Integration::Exact)
  {
    row(
      "pieces", [](const RankStatistics& r) { return r.Sampling.Pieces; }, " %10.0f");
  }
  row(
    "segments", [](const RankStatistics& r) { return r.Sampling.Segments; }, " %10.0f");
  row(
    "partials made", [](const RankStatistics& r) { return r.Sampling.Partials; }, " %10.0f");
  row(
    "partials sent", [](const RankStatistics& r) { return r.PartialsSent; }, " %10.0f");
  row(
    "partials recv", [](const RankStatistics& r) { return r.PartialsReceived; }, " %10.0f");
  row(
    "bytes sent", [](const RankStatistics& r) { return r.BytesSent; }, " %10.0f");
  row(
    "peak sample MiB",
    [](const RankStatistics& r) { return r.Sampling.PeakSampleBytes / 1048576.0; },
    " %10.2f");
  std::snprintf(buf,
    sizeof(buf),
    "%d x %d, %s, mode %s, load imbalance (slowest busy / average busy) %.3f\n",
    st.Width,
    st.Height,
    st.Integration == Integration::Exact
      ? "exact integration"
      : (std::to_string(st.Depth.Count) + " samples per ray" +
          (st.AutoSamples ? " (auto: " + st.Samples.Bound + ")" : std::string()))
          .c_str(),
    ModeName(st.Mode),
    st.LoadImbalance);
  o << buf;
  if (st.PerRank.size() <= 1)
  {
    o << "one process: every cell is small (mode and threshold apply to several ranks)\n";
  }
  else if (std::isinf(st.Threshold))
  {
    o << "threshold: none (object order)\n";
  }
  else
  {
    std::snprintf(buf, sizeof(buf), "threshold: %.0f estimated samples per cell\n", st.Threshold);
    o << buf;
  }
  return o.str();
}
} // namespace hvr
