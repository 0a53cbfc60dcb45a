#include "HvrParaViewColorMap.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtk_jsoncpp.h"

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

} // namespace hvr
