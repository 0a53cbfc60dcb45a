// The paper's three camera positions (Figure 4) for hybrid-render, the demo and the tests.
#ifndef HvrCameraPresets_h
#define HvrCameraPresets_h

#include <string>
#include <vector>

class vtkCamera;

namespace hvr
{
/// The preset names, in the paper's order: zoom-out, mid-zoom, zoom-in.
const std::vector<std::string>& CameraPresetNames();

/// The paper's three camera positions (Figure 4), relative to the bounds, view angle 30:
/// zoom-out sees the whole bounding sphere; mid-zoom is twice as close to the centre;
/// zoom-in looks at the point at fractions (0.3, 0.35, 0.4) of the bounds from 0.22 of the
/// zoom-out distance (a region that spatial decompositions give to one rank).
/// Returns false (and leaves the camera alone) for an unknown name.
bool ApplyCameraPreset(const std::string& name, const double bounds[6], vtkCamera* camera);
} // namespace hvr

#endif
