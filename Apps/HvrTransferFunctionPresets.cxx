#include "HvrTransferFunctionPresets.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"

namespace hvr
{
const std::vector<std::string>& OpacityPresetNames()
{
  static const std::vector<std::string> names = {
    "most-dense", "dense", "medium", "light", "most-light"
  };
  return names;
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

} // namespace hvr
