// hybrid-render's command line: every option in one struct, parsed and checked up front.
#ifndef HvrRenderOptions_h
#define HvrRenderOptions_h

#include <array>
#include <string>
#include <vector>

namespace hvr
{
/// How a mesh's cells are dealt to MPI ranks.
enum class Split
{
  Spatial, ///< recursive bisection of the cell centres along the longest axis
  Random,  ///< a hash of the cell id
  None     ///< every cell on rank 0
};

struct RenderOptions
{
  bool Help = false;

  // Data: exactly one of Dataset ("enzo") and Input.
  std::string Dataset;
  long long Cells = -1; ///< generated cells (-1: the source's default)
  int Seed = -1;        ///< generator seed (-1: the source's default)
  std::string Input;
  std::string Array; ///< empty: choose one
  bool CellData = false;
  /// --component: which value of a multi-component --array is rendered.
  bool ComponentGiven = false;
  bool Magnitude = false; ///< its magnitude
  int Component = 0;      ///< else this component (0-based)

  // Transfer function: an opacity preset, or a ParaView colour map file.
  std::string OpacityPreset = "medium";
  std::string ColorMapFile;
  double UnitDistance = 0; ///< 0: bounds diagonal / 100

  // Camera: a preset, or position + focal point (+ view up).
  std::string CameraPreset = "zoom-out";
  bool CustomCamera = false;
  std::array<double, 3> Position{ { 0, 0, 0 } };
  std::array<double, 3> FocalPoint{ { 0, 0, 0 } };
  std::array<double, 3> ViewUp{ { 0, 1, 0 } };
  double ViewAngle = 0;     ///< 0: the preset's (30 degrees)
  double ParallelScale = 0; ///< 0: perspective

  // Image and sampling.
  int Width = 1024;
  int Height = 1024;
  int Samples = 512;              ///< 0: auto
  double TargetError = 0.5 / 255; ///< with Samples 0
  int Threads = 0;
  int Frames = 1;
  double Termination = 0.999;
  std::array<double, 3> Background{ { 0, 0, 0 } };

  // Parallel.
  std::string Mode = "hybrid";
  bool ModeGiven = false;
  double Threshold = -1; ///< -1: auto
  bool ThresholdGiven = false;
  hvr::Split SplitMode = hvr::Split::Spatial;
  /// "when-unbalanced", "always" or "never" (the mapper's Redistribute)
  std::string Redistribute = "when-unbalanced";
  std::string Exchange = "mpi";        ///< "mpi" or "pairwise" (the mapper's ExchangeThroughMPI)
  std::string Integration = "sampled"; ///< "sampled" or "exact" (the mapper's IntegrationMode)
  /// Hidden test flag --test-abort-rank R (not in --help): on rank R, an AbortCheckEvent
  /// observer aborts the first frame once the mapper has reported progress, and every rank
  /// prints one line per frame (aborted or complete, its own samples, its seconds).
  int TestAbortRank = -1;

  // Output.
  std::string Output;
  std::string FloatImage;         ///< --float-image: the hybrid mapper's float RGBA
  std::vector<std::string> Study; ///< --accuracy-study configurations
  std::string Stats;
  std::string Mapper = "hybrid";

  /// "medium", or the colour map's file name.
  std::string TransferFunctionName() const;
  /// The preset's name, or "custom".
  std::string CameraName() const;
};

/// The text of --help.
const char* Usage();

/// Parses and checks the whole command line (values, ranges, names of presets, mappers and
/// modes, combinations of options, output types). Throws hvr::CLIError with a message
/// naming the option on any problem. Touches no file.
RenderOptions ParseOptions(const std::vector<std::string>& args);
} // namespace hvr

#endif
