// The paper's five transfer-function opacities (Figure 5) for hybrid-render, the demo and the
// tests.
#ifndef HvrTransferFunctionPresets_h
#define HvrTransferFunctionPresets_h

#include <string>
#include <vector>

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

namespace hvr
{
/// The preset names, densest first: most-dense, dense, medium, light, most-light.
const std::vector<std::string>& OpacityPresetNames();

/// The paper's five transfer-function opacities (Figure 5): most-dense, dense, medium, light,
/// most-light. Colour: an inferno-like ramp over the range; opacity 0 on the lowest tenth of
/// the range, then a linear ramp to a peak of 1, 0.6, 0.3, 0.12 or 0.05 at the maximum.
/// Returns false (and leaves the functions alone) for an unknown name.
bool ApplyOpacityPreset(const std::string& name,
  const double range[2],
  vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity);
} // namespace hvr

#endif
