#include "HvrStatsReport.h"

#include <cstdio>
#include <sstream>

namespace hvr
{
std::string JSONString(const std::string& s)
{
  std::string out = "\"";
  for (const char c : s)
  {
    switch (c)
    {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
        {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        }
        else
        {
          out += c;
        }
    }
  }
  return out + "\"";
}

namespace
{
std::string Num(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}
} // namespace

std::string StatsToJSON(const FrameStats& st,
  const std::vector<std::pair<std::string, std::string>>& extra,
  const std::string& rawMembers)
{
  std::ostringstream o;
  o << "{\n  \"total_seconds\": " << Num(st.TotalSeconds) << ",\n  \"phases\": {";
  for (size_t i = 0; i < st.Phases.size(); ++i)
  {
    o << (i ? ", " : "") << JSONString(st.Phases[i].first) << ": " << Num(st.Phases[i].second);
  }
  o << "},\n  \"cells\": {\"total\": " << st.Cells.Total
    << ", \"culled_frustum\": " << st.Cells.CulledFrustum
    << ", \"culled_opacity\": " << st.Cells.CulledOpacity << ", \"invalid\": " << st.Cells.Invalid
    << ", \"visible\": " << st.Cells.Visible << ", \"sampled\": " << st.Sampling.CellsSampled
    << "},\n  \"samples\": " << st.Sampling.Samples << ",\n  \"segments\": " << st.Sampling.Segments
    << ",\n  \"partials\": " << st.Sampling.Partials
    << ",\n  \"exact_tests\": " << st.Sampling.ExactTests
    << ",\n  \"terminated_rays\": " << st.Sampling.TerminatedRays
    << ",\n  \"peak_sample_bytes\": " << st.Sampling.PeakSampleBytes << ",\n  \"image\": ["
    << st.Width << ", " << st.Height << "],\n  \"samples_per_ray\": " << st.Depth.Count
    << ",\n  \"depth_range\": [" << Num(st.Depth.Begin) << ", "
    << Num(st.Depth.Begin + st.Depth.Step * st.Depth.Count) << "]";
  for (const auto& kv : extra)
  {
    o << ",\n  " << JSONString(kv.first) << ": " << kv.second;
  }
  if (!rawMembers.empty())
  {
    o << ",\n  " << rawMembers;
  }
  o << "\n}\n";
  return o.str();
}

std::string StatsTable(const FrameStats& st)
{
  std::ostringstream o;
  char line[160];
  o << "phase                 seconds\n";
  for (const auto& p : st.Phases)
  {
    std::snprintf(line, sizeof(line), "  %-18s %10.4f\n", p.first.c_str(), p.second);
    o << line;
  }
  std::snprintf(line, sizeof(line), "  %-18s %10.4f\n", "total", st.TotalSeconds);
  o << line;
  std::snprintf(line,
    sizeof(line),
    "cells: %lld total, %lld culled (frustum), %lld culled (opacity), %lld invalid, %lld sampled\n",
    static_cast<long long>(st.Cells.Total),
    static_cast<long long>(st.Cells.CulledFrustum),
    static_cast<long long>(st.Cells.CulledOpacity),
    static_cast<long long>(st.Cells.Invalid),
    static_cast<long long>(st.Sampling.CellsSampled));
  o << line;
  std::snprintf(line,
    sizeof(line),
    "samples: %lld (%d per ray), partials: %lld, peak sample storage: %.2f MiB\n",
    static_cast<long long>(st.Sampling.Samples),
    st.Depth.Count,
    static_cast<long long>(st.Sampling.Partials),
    st.Sampling.PeakSampleBytes / 1048576.0);
  o << line;
  return o.str();
}
} // namespace hvr
