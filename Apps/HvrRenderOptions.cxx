#include "HvrRenderOptions.h"

#include "HvrAccuracyStudy.h"
#include "HvrCLIError.h"
#include "HvrCameraPresets.h"
#include "HvrImageOutput.h"
#include "HvrTransferFunctionPresets.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace hvr
{
namespace
{
const char* UsageText = R"(usage: hybrid-render [options]
Data (one of):
  --dataset enzo [--cells N] [--seed K]   generated Enzo-like mesh (N approx. tets, default 1000000)
  --input FILE                            an unstructured grid: VTK XML .vtu or .pvtu, a
                                          collection of them (.vtm, .vtpd, .vtpc: blocks are
                                          merged), legacy .vtk, Exodus II (.e, .exo, .ex2, .exii,
                                          .g, .gen: element blocks merged, first time step)
  --array NAME                            scalar array to render (default: the active scalars,
                                          else the first point, then cell, array that is not
                                          an id or bookkeeping array; the choice is printed)
  --cell-data                             take --array from the cell data (default point data)
  --component N|magnitude                 of a multi-component --array, render component N
                                          (0-based) or the magnitude (default: one-component
                                          arrays only; the transfer function spans the range
                                          of what is rendered)
Transfer function (one of; default --tf medium):
  --tf most-dense|dense|medium|light|most-light   the paper's five opacities, over the scalar range
  --colormap FILE.json                    ParaView colour-map preset (RGBPoints, Points for opacity)
  --unit-distance U                       ScalarOpacityUnitDistance (default: bounds diagonal / 100)
Camera (default --camera zoom-out):
  --camera zoom-out|mid-zoom|zoom-in      presets relative to the bounds (the paper's Figure 4)
  --camera-position x,y,z --focal-point x,y,z [--view-up x,y,z] [--view-angle DEG]
  --parallel-scale S                      orthographic projection with this half height
Image and sampling:
  --size WxH (default 1024x1024)  --samples S|auto (default 512)  --threads N (default 0 = all)
    --target-error E (with --samples auto: the error aimed at, as a fraction of full
        intensity or as N/255; default 0.5/255)
    --termination A (early ray termination opacity, default 0.999; 1 = off)
  --integration sampled|exact (default sampled): samples along the rays, or every ray piece
        through a cell integrated in closed form (then --samples does not change the picture)
  --background r,g,b (default 0,0,0)
Parallel (under mpiexec -n N; every rank keeps its own piece):
  --mode hybrid|object-order (default hybrid)   --threshold N|auto|inf (default auto)
        (on one process, mode and threshold have no effect)
  --split spatial|random|none (default spatial): how cells are dealt to ranks (a generated
        dataset is generated piece by piece when spatial; files are split at load time;
        none leaves every cell on rank 0 and the other ranks empty)
  --redistribute when-unbalanced|always|never (default when-unbalanced): the mapper moves
        the cells with VTK's vtkRedistributeDataSetFilter once when the most cells on a
        rank exceed 1.5 x the mean (e.g. --split none), always, or never
  --exchange mpi|pairwise (default mpi): the ranks' direct sends through MPI's non-blocking
        sends, or pair by pair with blocking sends (the path of a VTK without MPI)
Output:
  --output FILE  image; the type by the extension: .png, .jpg/.jpeg, .tif/.tiff, .bmp, .ppm
  --stats FILE.json  --frames N (render N frames, report the last; default 1)
  --float-image FILE.raw  the hybrid mapper's image before 8-bit rounding: W x H x 4
        little-endian float32, premultiplied RGBA, row 0 at the bottom (for error studies)
  --accuracy-study LIST   after the frame, render the scene once per entry of LIST (e.g.
        exact,auto,64,256,1024: integration exact, samples auto, or a fixed S), each --frames
        times, and print (and add to --stats) its fastest frame time and its error against
        the exact integration (RMSE, largest, share of pixels within --target-error)
  (rank 0 writes the files and prints the tables; their folders must exist)
Comparison (benchmarks):
  --mapper hybrid|bunyk|projected-tetra   render with this mapper instead (default hybrid): VTK's
                                          vtkUnstructuredGridVolumeRayCastMapper (Bunyk, linear
                                          ray integrator) or vtkProjectedTetrahedraMapper
)";

const std::vector<std::string> ValuedOptions = { "--dataset",
  "--cells",
  "--seed",
  "--input",
  "--array",
  "--component",
  "--tf",
  "--colormap",
  "--unit-distance",
  "--camera",
  "--camera-position",
  "--focal-point",
  "--view-up",
  "--view-angle",
  "--parallel-scale",
  "--size",
  "--samples",
  "--target-error",
  "--threads",
  "--termination",
  "--background",
  "--output",
  "--stats",
  "--float-image",
  "--accuracy-study",
  "--frames",
  "--mapper",
  "--mode",
  "--threshold",
  "--split",
  "--redistribute",
  "--exchange",
  "--integration",
  "--test-abort-rank" };

[[noreturn]] void Bad(const std::string& message)
{
  throw CLIError(message, 2);
}

std::string Join(const std::vector<std::string>& names)
{
  std::string s;
  for (const auto& n : names)
  {
    s += (s.empty() ? "" : ", ") + n;
  }
  return s;
}

bool OneOf(const std::string& s, const std::vector<std::string>& names)
{
  return std::find(names.begin(), names.end(), s) != names.end();
}

double ParseNumber(const std::string& flag, const std::string& s)
{
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
  {
    Bad(flag + ": '" + s + "' is not a number");
  }
  return v;
}

long long ParseInt(const std::string& flag, const std::string& s, long long lo, long long hi)
{
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
  {
    Bad(flag + ": '" + s + "' must be an integer in [" + std::to_string(lo) + ", " +
      std::to_string(hi) + "]");
  }
  return v;
}

std::array<double, 3> ParseVector3(const std::string& flag, const std::string& s)
{
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    v.push_back(ParseNumber(flag, item));
  }
  if (v.size() != 3)
  {
    Bad(flag + ": expected 3 comma-separated numbers, got '" + s + "'");
  }
  return { { v[0], v[1], v[2] } };
}

/// The command line as option -> value ("1" for the switch --cell-data).
std::map<std::string, std::string> Collect(const std::vector<std::string>& args, bool& help)
{
  std::map<std::string, std::string> opt;
  for (size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h")
    {
      help = true;
      return opt;
    }
    if (a == "--cell-data")
    {
      opt[a] = "1";
      continue;
    }
    if (!OneOf(a, ValuedOptions))
    {
      Bad("unknown option '" + a + "' (see --help)");
    }
    if (i + 1 >= args.size())
    {
      Bad(a + " needs a value");
    }
    opt[a] = args[++i];
  }
  return opt;
}

void CheckCombinations(const std::map<std::string, std::string>& opt)
{
  auto has = [&](const char* k) { return opt.count(k) > 0; };
  if (has("--dataset") == has("--input"))
  {
    Bad("give exactly one of --dataset enzo or --input FILE (see --help)");
  }
  if (has("--tf") && has("--colormap"))
  {
    Bad("give at most one of --tf and --colormap");
  }
  if (has("--camera") && (has("--camera-position") || has("--focal-point")))
  {
    Bad("give either --camera PRESET or --camera-position/--focal-point");
  }
  if (has("--camera-position") != has("--focal-point"))
  {
    Bad("--camera-position and --focal-point go together");
  }
  if (has("--component") && !has("--array"))
  {
    Bad("--component needs --array NAME (the multi-component array to render)");
  }
  if (has("--component") && has("--mapper") && opt.at("--mapper") != "hybrid")
  {
    Bad("--component works with --mapper hybrid only");
  }
  for (const char* flag : { "--float-image", "--accuracy-study" })
  {
    if (has(flag) && has("--mapper") && opt.at("--mapper") != "hybrid")
    {
      Bad(std::string(flag) + " works with --mapper hybrid only");
    }
  }
  if (has("--test-abort-rank") && has("--mapper") && opt.at("--mapper") != "hybrid")
  {
    Bad("--test-abort-rank works with --mapper hybrid only");
  }
}

void ParseData(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  auto get = [&](const char* k) { return opt.count(k) ? opt.at(k) : std::string(); };
  if (opt.count("--dataset"))
  {
    o.Dataset = get("--dataset");
    if (o.Dataset != "enzo")
    {
      Bad("--dataset: only 'enzo' is available");
    }
  }
  o.Input = get("--input");
  if (opt.count("--cells"))
  {
    o.Cells = ParseInt("--cells", get("--cells"), 6, 2000000000LL);
  }
  if (opt.count("--seed"))
  {
    o.Seed = static_cast<int>(ParseInt("--seed", get("--seed"), 0, 1 << 30));
  }
  o.Array = get("--array");
  o.CellData = opt.count("--cell-data") > 0;
  o.ComponentGiven = opt.count("--component") > 0;
  if (o.ComponentGiven)
  {
    o.Magnitude = get("--component") == "magnitude";
    if (!o.Magnitude)
    {
      const std::string c = get("--component");
      char* end = nullptr;
      const long long v = std::strtoll(c.c_str(), &end, 10);
      if (c.empty() || *end != '\0' || v < 0 || v > 1 << 20)
      {
        Bad("--component: expected a component number (0, 1, ...) or magnitude, got '" + c + "'");
      }
      o.Component = static_cast<int>(v);
    }
  }
}

void ParseTransferFunction(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  if (opt.count("--tf"))
  {
    o.OpacityPreset = opt.at("--tf");
    if (!OneOf(o.OpacityPreset, OpacityPresetNames()))
    {
      Bad("--tf: unknown preset '" + o.OpacityPreset + "' (" + Join(OpacityPresetNames()) + ")");
    }
  }
  if (opt.count("--colormap"))
  {
    o.ColorMapFile = opt.at("--colormap");
  }
  if (opt.count("--unit-distance"))
  {
    o.UnitDistance = ParseNumber("--unit-distance", opt.at("--unit-distance"));
    if (!(o.UnitDistance > 0))
    {
      Bad("--unit-distance must be positive");
    }
  }
}

void ParseCamera(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  if (opt.count("--camera"))
  {
    o.CameraPreset = opt.at("--camera");
    if (!OneOf(o.CameraPreset, CameraPresetNames()))
    {
      Bad("--camera: unknown preset '" + o.CameraPreset + "' (" + Join(CameraPresetNames()) + ")");
    }
  }
  if (opt.count("--camera-position"))
  {
    o.CustomCamera = true;
    o.Position = ParseVector3("--camera-position", opt.at("--camera-position"));
    o.FocalPoint = ParseVector3("--focal-point", opt.at("--focal-point"));
    if (o.Position == o.FocalPoint)
    {
      Bad("camera position and focal point coincide");
    }
  }
  if (opt.count("--view-up"))
  {
    o.ViewUp = ParseVector3("--view-up", opt.at("--view-up"));
  }
  if (opt.count("--view-angle"))
  {
    o.ViewAngle = ParseNumber("--view-angle", opt.at("--view-angle"));
    if (!(o.ViewAngle > 0 && o.ViewAngle < 180))
    {
      Bad("--view-angle must be in (0, 180)");
    }
  }
  if (opt.count("--parallel-scale"))
  {
    o.ParallelScale = ParseNumber("--parallel-scale", opt.at("--parallel-scale"));
    if (!(o.ParallelScale > 0))
    {
      Bad("--parallel-scale must be positive");
    }
  }
}

void ParseImage(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  if (opt.count("--size"))
  {
    const std::string s = opt.at("--size");
    const size_t x = s.find('x');
    if (x == std::string::npos)
    {
      Bad("--size: expected WxH, got '" + s + "'");
    }
    o.Width = static_cast<int>(ParseInt("--size", s.substr(0, x), 1, 16384));
    o.Height = static_cast<int>(ParseInt("--size", s.substr(x + 1), 1, 16384));
  }
  if (opt.count("--samples"))
  {
    const std::string& v = opt.at("--samples");
    o.Samples = v == "auto" ? 0 : static_cast<int>(ParseInt("--samples", v, 1, 1000000));
  }
  if (opt.count("--target-error"))
  {
    const std::string& v = opt.at("--target-error");
    const size_t slash = v.find('/');
    const double e = slash == std::string::npos
      ? ParseNumber("--target-error", v)
      : ParseNumber("--target-error", v.substr(0, slash)) /
        ParseNumber("--target-error", v.substr(slash + 1));
    if (!(e >= 1e-6 && e <= 1))
    {
      Bad("--target-error: expected a value in [1e-6, 1] (e.g. 0.5/255), got '" + v + "'");
    }
    o.TargetError = e;
  }
  if (opt.count("--threads"))
  {
    o.Threads = static_cast<int>(ParseInt("--threads", opt.at("--threads"), 0, 1024));
  }
  if (opt.count("--frames"))
  {
    o.Frames = static_cast<int>(ParseInt("--frames", opt.at("--frames"), 1, 1000));
  }
  if (opt.count("--termination"))
  {
    o.Termination = ParseNumber("--termination", opt.at("--termination"));
    if (o.Termination <= 0 || o.Termination > 1)
    {
      Bad("--termination must be in (0, 1]");
    }
  }
  if (opt.count("--background"))
  {
    o.Background = ParseVector3("--background", opt.at("--background"));
  }
}

void ParseParallel(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  o.ModeGiven = opt.count("--mode") > 0;
  if (o.ModeGiven)
  {
    o.Mode = opt.at("--mode");
    if (o.Mode != "hybrid" && o.Mode != "object-order")
    {
      Bad("--mode: expected hybrid or object-order, got '" + o.Mode + "'");
    }
  }
  o.ThresholdGiven = opt.count("--threshold") > 0;
  if (o.ThresholdGiven && opt.at("--threshold") != "auto")
  {
    const std::string t = opt.at("--threshold");
    o.Threshold = t == "inf" ? DBL_MAX : ParseNumber("--threshold", t);
    if (o.Threshold < 0)
    {
      Bad("--threshold must be a non-negative number, auto or inf");
    }
  }
  if (opt.count("--split"))
  {
    const std::string s = opt.at("--split");
    if (s != "spatial" && s != "random" && s != "none")
    {
      Bad("--split: expected spatial, random or none, got '" + s + "'");
    }
    o.SplitMode = s == "spatial" ? Split::Spatial : (s == "random" ? Split::Random : Split::None);
  }
  if (opt.count("--redistribute"))
  {
    o.Redistribute = opt.at("--redistribute");
    if (o.Redistribute != "when-unbalanced" && o.Redistribute != "always" &&
      o.Redistribute != "never")
    {
      Bad(
        "--redistribute: expected when-unbalanced, always or never, got '" + o.Redistribute + "'");
    }
  }
  if (opt.count("--exchange"))
  {
    o.Exchange = opt.at("--exchange");
    if (o.Exchange != "mpi" && o.Exchange != "pairwise")
    {
      Bad("--exchange: expected mpi or pairwise, got '" + o.Exchange + "'");
    }
  }
  if (opt.count("--integration"))
  {
    o.Integration = opt.at("--integration");
    if (o.Integration != "sampled" && o.Integration != "exact")
    {
      Bad("--integration: expected sampled or exact, got '" + o.Integration + "'");
    }
  }
  if (opt.count("--test-abort-rank"))
  {
    o.TestAbortRank =
      static_cast<int>(ParseInt("--test-abort-rank", opt.at("--test-abort-rank"), 0, 1000000));
  }
}

void ParseOutput(const std::map<std::string, std::string>& opt, RenderOptions& o)
{
  if (opt.count("--mapper"))
  {
    o.Mapper = opt.at("--mapper");
    if (!OneOf(o.Mapper, { "hybrid", "bunyk", "projected-tetra" }))
    {
      Bad("--mapper: unknown mapper '" + o.Mapper + "' (hybrid, bunyk, projected-tetra)");
    }
  }
  o.Output = opt.count("--output") ? opt.at("--output") : "";
  if (!o.Output.empty() && !NewImageWriter(o.Output))
  {
    Bad("--output: unknown image type of '" + o.Output + "' (use " + ImageTypes() + ")");
  }
  o.Stats = opt.count("--stats") ? opt.at("--stats") : "";
  o.FloatImage = opt.count("--float-image") ? opt.at("--float-image") : "";
  if (opt.count("--accuracy-study"))
  {
    std::string error;
    if (!hvr::ParseStudyConfigurations(opt.at("--accuracy-study"), o.Study, error))
    {
      Bad("--accuracy-study: " + error);
    }
  }
}
} // namespace

std::string RenderOptions::TransferFunctionName() const
{
  return this->ColorMapFile.empty() ? this->OpacityPreset : this->ColorMapFile;
}

std::string RenderOptions::CameraName() const
{
  return this->CustomCamera ? "custom" : this->CameraPreset;
}

const char* Usage()
{
  return UsageText;
}

RenderOptions ParseOptions(const std::vector<std::string>& args)
{
  RenderOptions o;
  const auto opt = Collect(args, o.Help);
  if (o.Help)
  {
    return o;
  }
  CheckCombinations(opt);
  ParseData(opt, o);
  ParseTransferFunction(opt, o);
  ParseCamera(opt, o);
  ParseImage(opt, o);
  ParseParallel(opt, o);
  ParseOutput(opt, o);
  return o;
}
} // namespace hvr
