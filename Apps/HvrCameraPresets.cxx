#include "HvrCameraPresets.h"

#include "vtkCamera.h"

#include <cmath>

namespace hvr
{
const std::vector<std::string>& CameraPresetNames()
{
  static const std::vector<std::string> names = { "zoom-out", "mid-zoom", "zoom-in" };
  return names;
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
