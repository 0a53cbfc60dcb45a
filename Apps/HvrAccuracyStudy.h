// hybrid-render --accuracy-study: the speed-accuracy trade of the user's own scene, measured.
// The scene is rendered once in exact integration mode (the yardstick: every ray piece
// integrated in closed form), then once per configuration: "exact", "auto" (samples per ray
// chosen from the scene for the target error) or a fixed number of samples per ray. Each is
// timed (the fastest of `frames` frames, the mapper's own frame time) and compared with the
// exact image in float (before 8-bit rounding): RMSE and largest error over the colour and
// opacity channels, and the share of covered pixels (non-zero opacity in either image) whose
// largest channel error is within the target.
#ifndef HvrAccuracyStudy_h
#define HvrAccuracyStudy_h

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

class vtkHybridUnstructuredVolumeMapper;

namespace hvr
{
/// Parses "exact,auto,64,512": returns false (and a message) for anything else.
bool ParseStudyConfigurations(const std::string& list,
  std::vector<std::string>& configs,
  std::string& error);

/// `render` renders one frame with the mapper (collective: every rank renders every configuration);
/// the rows are meaningful on the rank that collects the image (rank 0): one object per
/// configuration {configuration, samples_per_ray, bound, seconds (the fastest frame), first_seconds
/// (the first: with automatic samples, the one that ran the pilots), rmse, max_error,
/// within_target} (errors in [0, 1]). Before the configurations, the mapper renders the exact
/// yardstick, so the first "auto" frame is a new frame (the pilots run). Leaves the mapper as it
/// found it.
nlohmann::ordered_json RunAccuracyStudy(const std::function<void()>& render,
  vtkHybridUnstructuredVolumeMapper* mapper,
  const std::vector<std::string>& configs,
  double targetError,
  int frames);

/// The rows as a text table (errors in 1/255).
std::string AccuracyStudyTable(const nlohmann::ordered_json& rows, double targetError);
} // namespace hvr

#endif
