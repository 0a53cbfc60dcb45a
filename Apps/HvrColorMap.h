// Transfer-function and camera presets of hybrid-render (and the demo/benchmarks).
#ifndef HvrColorMap_h
#define HvrColorMap_h

#include <string>
#include <vector>

class vtkCamera;
class vtkColorTransferFunction;
class vtkPiecewiseFunction;

namespace hvr
{
/// A colour map as ParaView exports it: RGBPoints (x, r, g, b)* and optional Points
/// (x, opacity, midpoint, sharpness)*.
struct ColorMap
{
  std::string Name;
  std::vector<double> RGBPoints;
  std::vector<double> Points;
};

/// Reads a ParaView colour-map preset file (a JSON array of presets or one preset object;
/// the first preset with RGBPoints is used). Returns false with a message on error.
bool ReadColorMapPreset(const std::string& file, ColorMap& map, std::string& error);

/// Fills the functions from the preset. Without opacity Points, the opacity is a ramp from 0
/// to 1 over the scalar range. Positions are used as they are (ParaView's presets are
/// usually normalised to [0, 1]: those, i.e. all x in [0, 1], are rescaled to `range`).
void ApplyColorMap(const ColorMap& map,
  const double range[2],
  vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity);

/// The paper's five transfer-function opacities (Figure 5): most-dense, dense, medium, light,
/// most-light. Colour: an inferno-like ramp over the range; opacity 0 on the lowest tenth of
/// the range, then a linear ramp to a peak of 1, 0.6, 0.3, 0.12 or 0.05 at the maximum.
bool ApplyOpacityPreset(const std::string& name,
  const double range[2],
  vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity);

/// The paper's three camera positions (Figure 4), relative to the bounds, view angle 30:
/// zoom-out sees the whole bounding sphere; mid-zoom is twice as close to the centre;
/// zoom-in looks at the point at fractions (0.3, 0.35, 0.4) of the bounds from 0.22 of the
/// zoom-out distance (a region that spatial decompositions give to one rank).
bool ApplyCameraPreset(const std::string& name, const double bounds[6], vtkCamera* camera);
} // namespace hvr

#endif
