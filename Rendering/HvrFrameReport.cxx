#include "HvrFrameReport.h"

#include "vtkObject.h"
#include "vtkOutputWindow.h"
#include "vtkTimerLog.h"

#include <cstdio>

namespace
{
// "N samples (S per ray)", or in exact mode "N ray pieces integrated exactly" (no samples).
std::string WorkDone(const nlohmann::ordered_json& j)
{
  char text[120];
  if (j.value("integration", "sampled") == "exact")
  {
    std::snprintf(text, sizeof(text), "%lld ray pieces integrated exactly", j.value("pieces", 0LL));
  }
  else
  {
    std::snprintf(text,
      sizeof(text),
      "%lld samples (%d per ray%s)",
      j["samples"].get<long long>(),
      j["samples_per_ray"].get<int>(),
      j["samples_auto"].is_object() ? ", auto" : "");
  }
  return text;
}

// This rank's phases (setup, the frame's steps, draw) with seconds, the cell counts and
// samples, as lines of text.
std::string SummaryTable(const nlohmann::ordered_json& j)
{
  std::string o = "phase                 seconds\n";
  char line[200];
  for (const auto& p : j["phases"].items())
  {
    std::snprintf(line, sizeof(line), "  %-20s %10.4f\n", p.key().c_str(), p.value().get<double>());
    o += line;
  }
  std::snprintf(line, sizeof(line), "  %-20s %10.4f\n", "total", j["total_seconds"].get<double>());
  o += line;
  const auto& c = j["cells"];
  std::snprintf(line,
    sizeof(line),
    "cells: %lld total, %lld culled (frustum), %lld culled (opacity), %lld invalid, %lld "
    "sampled\n",
    c["total"].get<long long>(),
    c["culled_frustum"].get<long long>(),
    c["culled_opacity"].get<long long>(),
    c["invalid"].get<long long>(),
    c["sampled"].get<long long>());
  o += line;
  std::snprintf(line,
    sizeof(line),
    "%s, partials: %lld, peak sample storage: %.2f MiB\n",
    WorkDone(j).c_str(),
    j["partials"].get<long long>(),
    j["peak_sample_bytes"].get<double>() / 1048576.0);
  o += line;
  if (j.value("aborted", false))
  {
    o += "aborted by the render window's abort check: nothing drawn\n";
  }
  return o;
}

// One line: time, cells, samples, ranks and load imbalance of the frame, and whether it was
// aborted.
std::string SummaryLine(const nlohmann::ordered_json& j)
{
  const auto& c = j["cells"];
  const int ranks = j["ranks"].get<int>();
  char line[300];
  std::snprintf(line,
    sizeof(line),
    "%.4f s, %lld tetrahedra (%lld sampled), %s, %d x %d, %d %s, load imbalance %.3f",
    j["total_seconds"].get<double>(),
    c["total"].get<long long>(),
    c["sampled"].get<long long>(),
    WorkDone(j).c_str(),
    j["image"][0].get<int>(),
    j["image"][1].get<int>(),
    ranks,
    ranks > 1 ? "ranks" : "rank",
    j["load_imbalance"].get<double>());
  std::string out = line;
  if (j.value("interactive", false))
  {
    std::snprintf(line,
      sizeof(line),
      ", interactive (1 ray per %.2f pixels across)",
      j["image_sample_distance"].get<double>());
    out += line;
  }
  return out + (j.value("aborted", false) ? ", aborted" : "");
}

// The core's statistics with the mapper's phases and facts.
nlohmann::ordered_json FrameJSON(const hvr::FrameStatistics& stats, const HvrFrameFacts& f)
{
  nlohmann::ordered_json frame = hvr::StatisticsJSON(stats);
  const double known = frame["total_seconds"].get<double>();
  nlohmann::ordered_json phases;
  phases["setup"] = f.FrameSeconds - known - f.DrawSeconds;
  phases.update(frame["phases"]);
  phases["draw"] = f.DrawSeconds;
  frame["phases"] = phases;
  frame["total_seconds"] = f.FrameSeconds;
  frame["prepare_seconds"] = f.PrepareSeconds;
  frame["threads"] = f.Run.Threads;
  frame["smp_backend"] = f.Run.Backend;
  frame["exchange"] = f.Run.Exchange;
  frame["aborted"] = f.Aborted;
  frame["interactive"] = f.Quality.Interactive;
  frame["image_sample_distance"] = f.Quality.ImageSampleDistance;
  frame["viewport"] = { f.Viewport[0], f.Viewport[1] };
  const HvrBalanceReport& b = f.Balance;
  frame["redistribution"] = { { "mode", b.Mode },
    { "threshold", b.Threshold },
    { "available", b.Available },
    { "redistributed", b.Redistributed },
    { "this_frame", b.RanThisFrame },
    { "seconds", b.Seconds },
    { "imbalance_before", b.ImbalanceBefore },
    { "imbalance_after", b.ImbalanceAfter },
    { "cells_before", b.CellsBefore },
    { "cells_after", b.CellsAfter } };
  return frame;
}
} // namespace

HvrFrameReport HvrReportFrame(const hvr::FrameStatistics& stats, const HvrFrameFacts& facts)
{
  HvrFrameReport r;
  r.Frame = FrameJSON(stats, facts);
  r.JSON = r.Frame.dump(2) + "\n";
  r.Table = SummaryTable(r.Frame);
  r.ParallelTable = hvr::StatisticsTable(stats);
  r.Summary = SummaryLine(r.Frame);
  return r;
}

void HvrInsertTimerLogEvents(const HvrFrameReport& r)
{
  // The steps were timed by the core: their durations go into this process's timer log,
  // inside the frame's event (ParaView's Timer Log shows every process's, pvserver ranks
  // too), then the frame's summary.
  const nlohmann::ordered_json& frame = r.Frame;
  if (frame["prepare_seconds"].get<double>() > 0)
  {
    vtkTimerLog::InsertTimedEvent(
      "Hybrid Volume: prepare input", frame["prepare_seconds"].get<double>(), 0);
  }
  for (const auto& p : frame["phases"].items())
  {
    vtkTimerLog::InsertTimedEvent(
      ("Hybrid Volume: " + p.key()).c_str(), p.value().get<double>(), 0);
  }
  vtkTimerLog::InsertTimedEvent(
    ("Hybrid Volume: summary: " + r.Summary).c_str(), frame["total_seconds"].get<double>(), 0);
}

void HvrDisplayStatistics(const HvrFrameReport& r, const hvr::FrameStatistics& stats)
{
  if (stats.Rank == 0)
  {
    const bool parallel = stats.PerRank.size() > 1;
    vtkOutputWindowDisplayText(
      (r.Table + (parallel ? "\n" + r.ParallelTable : std::string())).c_str());
  }
}

bool HvrWarnAboutSkippedCells(vtkObject* object, const hvr::RankStatistics& mine)
{
  const hvr::AssessStats& cells = mine.Cells;
  if (cells.Invalid > 0)
  {
    vtkWarningWithObjectMacro(object,
      "Skipped " << cells.Invalid << " tetrahedra: " << cells.Degenerate << " with zero volume, "
                 << cells.NonFinite
                 << " with non-finite coordinates or scalars (or scalars beyond float's range, "
                    "+-3.4e38), "
                 << cells.BadIds << " with bad point ids.");
  }
  if (mine.OverlappingPartials > 0)
  {
    vtkWarningWithObjectMacro(object,
      << mine.OverlappingPartials
      << " partial composites overlapped others of their pixel: the mesh has "
         "overlapping or duplicate cells, whose samples are composited twice.");
  }
  return cells.Invalid > 0 || mine.OverlappingPartials > 0;
}
