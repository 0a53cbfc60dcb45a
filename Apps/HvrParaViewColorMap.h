// ParaView colour-map presets (the JSON that ParaView's "Export" of a colour map writes):
// reading them and turning them into VTK transfer functions.
#ifndef HvrParaViewColorMap_h
#define HvrParaViewColorMap_h

#include <string>
#include <vector>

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
} // namespace hvr

#endif
