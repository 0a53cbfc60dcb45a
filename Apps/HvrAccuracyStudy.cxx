#include "HvrAccuracyStudy.h"

#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hvr
{
namespace
{
struct Frame
{
  std::vector<float> RGBA;
  double Seconds = 0;      ///< the fastest frame
  double FirstSeconds = 0; ///< the first frame (automatic samples: with the pilots)
  nlohmann::ordered_json Stats;
};

/// Renders `frames` frames with the mapper's current settings; keeps the fastest's time and
/// the last image and statistics.
Frame RenderConfiguration(const std::function<void()>& render,
  vtkHybridUnstructuredVolumeMapper* mapper,
  int frames)
{
  Frame f;
  f.Seconds = -1;
  for (int i = 0; i < std::max(1, frames); ++i)
  {
    render();
    const double s = mapper->GetLastFrameSeconds();
    f.FirstSeconds = i == 0 ? s : f.FirstSeconds;
    f.Seconds = f.Seconds < 0 ? s : std::min(f.Seconds, s);
  }
  vtkNew<vtkFloatArray> rgba;
  mapper->GetLastImage(rgba);
  f.RGBA.assign(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * rgba->GetNumberOfTuples());
  f.Stats = nlohmann::ordered_json::parse(mapper->GetLastFrameStatistics(), nullptr, false);
  return f;
}

void Compare(const std::vector<float>& exact,
  const std::vector<float>& image,
  double target,
  nlohmann::ordered_json& row)
{
  if (exact.empty() || exact.size() != image.size())
  {
    row["rmse"] = row["max_error"] = row["within_target"] = nullptr;
    return;
  }
  double sum = 0, worst = 0;
  int64_t covered = 0, within = 0;
  for (size_t p = 0; p < exact.size(); p += 4)
  {
    double e = 0;
    for (int c = 0; c < 4; ++c)
    {
      const double d = static_cast<double>(image[p + c]) - exact[p + c];
      sum += d * d;
      e = std::max(e, std::fabs(d));
    }
    worst = std::max(worst, e);
    if (exact[p + 3] > 0 || image[p + 3] > 0)
    {
      ++covered;
      within += e <= target ? 1 : 0;
    }
  }
  row["rmse"] = std::sqrt(sum / static_cast<double>(exact.size()));
  row["max_error"] = worst;
  row["within_target"] = covered ? static_cast<double>(within) / covered : 1.0;
}
} // namespace

bool ParseStudyConfigurations(const std::string& list,
  std::vector<std::string>& configs,
  std::string& error)
{
  configs.clear();
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ','))
  {
    char* end = nullptr;
    const long s = std::strtol(item.c_str(), &end, 10);
    const bool number = !item.empty() && *end == '\0' && s >= 1 && s <= 1000000;
    if (item != "exact" && item != "auto" && !number)
    {
      error = "expected a comma-separated list of exact, auto and samples per ray (1 .. 1000000), "
              "got '" +
        item + "'";
      return false;
    }
    configs.push_back(item);
  }
  if (configs.empty())
  {
    error = "expected at least one configuration";
    return false;
  }
  return true;
}

nlohmann::ordered_json RunAccuracyStudy(const std::function<void()>& render,
  vtkHybridUnstructuredVolumeMapper* mapper,
  const std::vector<std::string>& configs,
  double targetError,
  int frames)
{
  const int samples0 = mapper->GetSamplesPerRay(), mode0 = mapper->GetIntegrationMode();
  mapper->SetIntegrationModeToExact();
  const Frame exact = RenderConfiguration(render, mapper, 1);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const std::string& c : configs)
  {
    mapper->SetIntegrationMode(c == "exact" ? vtkHybridUnstructuredVolumeMapper::EXACT
                                            : vtkHybridUnstructuredVolumeMapper::SAMPLED);
    mapper->SetSamplesPerRay(c == "exact" ? samples0 : (c == "auto" ? 0 : std::atoi(c.c_str())));
    const Frame f = RenderConfiguration(render, mapper, frames);
    nlohmann::ordered_json row;
    row["configuration"] = c;
    row["samples_per_ray"] = f.Stats.value("samples_per_ray", 0);
    const nlohmann::ordered_json autoInfo = f.Stats.value("samples_auto", nlohmann::ordered_json());
    row["bound"] = autoInfo.is_object() ? autoInfo.value("bound", "") : "";
    row["seconds"] = f.Seconds;
    row["first_seconds"] = f.FirstSeconds;
    Compare(exact.RGBA, f.RGBA, targetError, row);
    rows.push_back(row);
  }
  mapper->SetSamplesPerRay(samples0);
  mapper->SetIntegrationMode(mode0);
  return rows;
}

std::string AccuracyStudyTable(const nlohmann::ordered_json& rows, double targetError)
{
  std::ostringstream o;
  char line[256];
  std::snprintf(line,
    sizeof(line),
    "accuracy study against the exact integration (errors in 1/255; "
    "within: covered pixels within %.3g/255)\n",
    255 * targetError);
  o << line;
  std::snprintf(line,
    sizeof(line),
    "%-14s %8s %-18s %9s %9s %9s %9s\n",
    "configuration",
    "samples",
    "bound",
    "seconds",
    "rmse",
    "max",
    "within");
  o << line;
  for (const auto& r : rows)
  {
    const bool ok = r["rmse"].is_number();
    std::snprintf(line,
      sizeof(line),
      "%-14s %8d %-18s %9.4f %9.3f %9.3f %8.2f%%\n",
      r["configuration"].get<std::string>().c_str(),
      r["samples_per_ray"].get<int>(),
      r["bound"].get<std::string>().c_str(),
      r["seconds"].get<double>(),
      ok ? 255 * r["rmse"].get<double>() : -1.0,
      ok ? 255 * r["max_error"].get<double>() : -1.0,
      ok ? 100 * r["within_target"].get<double>() : -1.0);
    o << line;
  }
  return o.str();
}
} // namespace hvr
