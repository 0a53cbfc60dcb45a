// Text forms of a frame's statistics: a JSON object and a phase table.
#ifndef HvrStatsReport_h
#define HvrStatsReport_h

#include "HvrFrame.h"

#include <string>
#include <utility>
#include <vector>

namespace hvr
{
/// JSON object with total_seconds, phases, cells {total, culled_frustum, culled_opacity,
/// invalid, sampled}, samples, segments, partials, exact_tests, peak_sample_bytes,
/// image [W, H], samples_per_ray, plus the given extra members (name, raw JSON value) and
/// `rawMembers` (already formatted "name": value pairs separated by commas, no braces).
std::string StatsToJSON(const FrameStats& stats,
  const std::vector<std::pair<std::string, std::string>>& extra = {},
  const std::string& rawMembers = std::string());

/// Human-readable table of the phases and counters.
std::string StatsTable(const FrameStats& stats);

/// JSON string literal (quoted, escaped).
std::string JSONString(const std::string& s);
} // namespace hvr

#endif
