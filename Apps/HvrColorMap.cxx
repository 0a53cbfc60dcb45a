#include "HvrColorMap.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtk_jsoncpp.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace hvr
{
bool ReadColorMapPreset(const std::string& file, ColorMap& map, std::string& error)
{
  std::ifstream in(file);
  if (!in)
  {
    error = "cannot open '" + file + "'";
    return false;
  }
  Json::CharReaderBuilder builder;
  Json::Value root;
  std::string errs;
  if (!Json::parseFromStream(builder, in, &root, &errs))
  {
    error = "'" + file + "' is not valid JSON: " + errs;
    return false;
  }
  std::vector<Json::Value> presets;
  if (root.isArray())
  {
    for (const auto& v : root)
    {
      presets.push_back(v);
    }
  }
  else
  {
    presets.push_back(root);
  }
  for (const auto& p : presets)
  {
    if (!p.isObject() || !p.isMember("RGBPoints") || !p["RGBPoints"].isArray())
    {
      continue;
    }
    map = ColorMap();
    map.Name = p.isMember("Name") && p["Name"].isString() ? p["Name"].asString() : "";
    for (const auto& v : p["RGBPoints"])
    {
      if (!v.isNumeric())
      {
        error = "RGBPoints holds a non-number";
        return false;
      }
      map.RGBPoints.push_back(v.asDouble());
    }
    if (map.RGBPoints.size() < 4 || map.RGBPoints.size() % 4 != 0)
    {
      error = "RGBPoints must hold (x, r, g, b) quadruples";
      return false;
    }
    if (p.isMember("Points") && p["Points"].isArray())
    {
      for (const auto& v : p["Points"])
      {
        if (!v.isNumeric())
        {
          error = "Points holds a non-number";
          return false;
        }
        map.Points.push_back(v.asDouble());
      }
      if (map.Points.size() % 4 != 0)
      {
        error = "Points must hold (x, opacity, midpoint, sharpness) quadruples";
        return false;
      }
    }
    return true;
  }
  error = "no preset with RGBPoints in '" + file + "'";
  return false;
}

void ApplyColorMap(const ColorMap& map,
  const double range[2],
  vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity)
{
  bool normalised = true;
  for (size_t i = 0; i < map.RGBPoints.size(); i += 4)
  {
    normalised = normalised && map.RGBPoints[i] >= 0 && map.RGBPoints[i] <= 1;
  }
  for (size_t i = 0; i < map.Points.size(); i += 4)
  {
    normalised = normalised && map.Points[i] >= 0 && map.Points[i] <= 1;
  }
  auto x = [&](double v) { return normalised ? range[0] + v * (range[1] - range[0]) : v; };
  color->RemoveAllPoints();
  for (size_t i = 0; i < map.RGBPoints.size(); i += 4)
  {
    color->AddRGBPoint(
      x(map.RGBPoints[i]), map.RGBPoints[i + 1], map.RGBPoints[i + 2], map.RGBPoints[i + 3]);
  }
  opacity->RemoveAllPoints();
  if (map.Points.empty())
  {
    opacity->AddPoint(range[0], 0.0);
    opacity->AddPoint(range[1], 1.0);
  }
  for (size_t i = 0; i < map.Points.size(); i += 4)
  {
    opacity->AddPoint(x(map.Points[i]), map.Points[i + 1], map.Points[i + 2], map.Points[i + 3]);
  }
}

bool ApplyOpacityPreset(const std::string& name,
  const double range[2],
  vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity)
{
  double peak;
  if (name == "most-dense")
  {
    peak = 1.0;
  }
  else if (name == "dense")
  {
    peak = 0.6;
  }
  else if (name == "medium")
  {
    peak = 0.3;
  }
  else if (name == "light")
  {
    peak = 0.12;
  }
  else if (name == "most-light")
  {
    peak = 0.05;
  }
  else
  {
    return false;
  }
  const double lo = range[0], hi = range[1] > range[0] ? range[1] : range[0] + 1;
  auto at = [&](double f) { return lo + f * (hi - lo); };
  color->RemoveAllPoints();
  color->AddRGBPoint(at(0.0), 0.0, 0.0, 0.016);
  color->AddRGBPoint(at(0.25), 0.341, 0.063, 0.431);
  color->AddRGBPoint(at(0.5), 0.737, 0.216, 0.329);
  color->AddRGBPoint(at(0.75), 0.976, 0.557, 0.035);
  color->AddRGBPoint(at(1.0), 0.988, 1.0, 0.643);
  opacity->RemoveAllPoints();
  opacity->AddPoint(at(0.0), 0.0);
  opacity->AddPoint(at(0.1), 0.0);
  opacity->AddPoint(at(1.0), peak);
  return true;
}

bool ApplyCameraPreset(const std::string& name, const double b[6], vtkCamera* camera)
{
  double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double dx = b[1] - b[0], dy = b[3] - b[2], dz = b[5] - b[4];
  double radius = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz);
  radius = radius > 0 ? radius : 1.0;
  const double angle = 30.0;
  const double zoomOut = radius / std::sin(0.5 * angle * 3.14159265358979323846 / 180.0);
  double dir[3] = { 0.35, 0.45, 1.0 };
  const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (double& d : dir)
  {
    d /= n;
  }
  double focal[3] = { center[0], center[1], center[2] };
  double dist;
  if (name == "zoom-out")
  {
    dist = zoomOut;
  }
  else if (name == "mid-zoom")
  {
    dist = 0.5 * zoomOut;
  }
  else if (name == "zoom-in")
  {
    focal[0] = b[0] + 0.3 * dx;
    focal[1] = b[2] + 0.35 * dy;
    focal[2] = b[4] + 0.4 * dz;
    dist = 0.22 * zoomOut;
  }
  else
  {
    return false;
  }
  camera->SetFocalPoint(focal);
  camera->SetPosition(focal[0] + dist * dir[0], focal[1] + dist * dir[1], focal[2] + dist * dir[2]);
  camera->SetViewUp(0, 1, 0);
  camera->SetViewAngle(angle);
  camera->ParallelProjectionOff();
  return true;
}
} // namespace hvr
