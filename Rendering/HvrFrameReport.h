// The reports of one frame (VTK glue): the core's statistics with what only the mapper knows
// (setup and draw time, threads, exchange, quality), as JSON, as tables, as one summary line,
// as events in this process's vtkTimerLog (ParaView's Timer Log) and in VTK's output window.
#ifndef HvrFrameReport_h
#define HvrFrameReport_h

#include "HvrFrameQuality.h"
#include "HvrFrameRun.h"
#include "HvrInputBalance.h"
#include "HvrStatistics.h"

#include <nlohmann/json.hpp>

#include <string>

class vtkObject;

/// What the mapper adds to the core's statistics of a frame.
struct HvrFrameFacts
{
  double FrameSeconds = 0;   ///< the render, the input's preparation excluded
  double PrepareSeconds = 0; ///< the input's preparation and redistribution (0: up to date)
  double DrawSeconds = 0;    ///< drawing the image into the viewport
  HvrFrameRunInfo Run;       ///< threads, backend, exchange
  bool Aborted = false;
  HvrFrameQuality Quality;
  int Viewport[2] = { 0, 0 };
  HvrBalanceReport Balance; ///< what the redistribution of the pieces did
};

/// The reports of one frame, as the mapper's GetLastFrameStatistics (JSON),
/// GetLastFrameStatisticsTable (Table), GetLastParallelStatisticsTable and
/// GetLastFrameSummary return them.
struct HvrFrameReport
{
  nlohmann::ordered_json Frame; ///< the statistics that JSON is the text of
  std::string JSON;
  std::string Table;
  std::string ParallelTable;
  std::string Summary;
};

/// The core's statistics JSON with a "setup" phase first (the frame's time that no step of
/// the core took, the draw excepted) and a "draw" phase last, the total the frame's seconds,
/// and the facts; then the tables and the summary line of it.
HvrFrameReport HvrReportFrame(const hvr::FrameStatistics& stats, const HvrFrameFacts& facts);

/// The frame's phases as timed events in this process's vtkTimerLog (inside the frame's own
/// event, which the caller holds open), the input's preparation first if it took any time,
/// then the summary line.
void HvrInsertTimerLogEvents(const HvrFrameReport& report);

/// The table, and in parallel the per-rank table too (on one process it repeats the phases),
/// in VTK's output window: on rank 0 only.
void HvrDisplayStatistics(const HvrFrameReport& report, const hvr::FrameStatistics& stats);

/// Warns through `object` about this rank's skipped tetrahedra (zero volume, non-finite
/// coordinates or scalars, bad point ids) and overlapping partial composites (overlapping or
/// duplicate cells). Returns whether there was anything to warn about.
bool HvrWarnAboutSkippedCells(vtkObject* object, const hvr::RankStatistics& mine);

#endif
