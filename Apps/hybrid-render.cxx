// hybrid-render: renders an unstructured mesh (generated or read from a file) with
// vtkHybridUnstructuredVolumeMapper to a PNG and prints the per-phase timing table.
// Run with --help for the flags.
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDummyController.h"
#include "vtkEnzoLikeSource.h"
#include "vtkExtractCells.h"
#include "vtkIdList.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkOpenGLProjectedTetrahedraMapper.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtkXMLPUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtk_mpi.h"

#include "HvrCameraPresets.h"
#include "HvrParaViewColorMap.h"
#include "HvrTransferFunctionPresets.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const char* Usage = R"(usage: hybrid-render [options]
Data (one of):
  --dataset enzo [--cells N] [--seed K]   generated Enzo-like mesh (N approx. tets, default 1000000)
  --input FILE                            .vtu (inline/binary, not appended), .pvtu or legacy .vtk
  --array NAME                            scalar array to render (default: the active scalars)
  --cell-data                             take --array from the cell data (default point data)
Transfer function (one of; default --tf medium):
  --tf most-dense|dense|medium|light|most-light   the paper's five opacities, over the scalar range
  --colormap FILE.json                    ParaView colour-map preset (RGBPoints, Points for opacity)
  --unit-distance U                       ScalarOpacityUnitDistance (default: bounds diagonal / 100)
Camera (default --camera zoom-out):
  --camera zoom-out|mid-zoom|zoom-in      presets relative to the bounds (the paper's Figure 4)
  --camera-position x,y,z --focal-point x,y,z [--view-up x,y,z] [--view-angle DEG]
  --parallel-scale S                      orthographic projection with this half height
Image and sampling:
  --size WxH (default 1024x1024)  --samples S (default 512)  --threads N (default 0 = all)
  --termination A (early ray termination opacity, default 0.999; 1 = off)
  --background r,g,b (default 0,0,0)
Parallel (under mpiexec -n N; every rank keeps its own piece):
  --mode hybrid|object-order (default hybrid)   --threshold N|auto|inf (default auto)
  --split spatial|random|none (default spatial): how cells are dealt to ranks (a generated
        dataset is generated piece by piece when spatial; files are split at load time;
        none leaves every cell on rank 0 and the other ranks empty)
Output:
  --output FILE.png  --stats FILE.json  --frames N (render N frames, report the last; default 1)
  (rank 0 writes the files and prints the tables)
Comparison (benchmarks):
  --mapper hybrid|bunyk|projected-tetra   render with this mapper instead (default hybrid): VTK's
                                          vtkUnstructuredGridVolumeRayCastMapper (Bunyk, linear
                                          ray integrator) or vtkProjectedTetrahedraMapper
)";

vtkMultiProcessController* Controller = nullptr;

int Rank()
{
  return Controller ? Controller->GetLocalProcessId() : 0;
}

int Ranks()
{
  return Controller ? Controller->GetNumberOfProcesses() : 1;
}

[[noreturn]] void Fail(const std::string& msg, int code = 2)
{
  std::cerr << "hybrid-render" << (Ranks() > 1 ? " (rank " + std::to_string(Rank()) + ")" : "")
            << ": " << msg << "\n";
  if (Ranks() > 1)
  {
    // Other ranks may be waiting in a collective call: end them all.
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  if (Controller)
  {
    Controller->Finalize();
  }
  std::exit(code);
}

// Launched by mpiexec (OpenMPI, MPICH or PMIx)? Only then is MPI initialized, so that a plain
// run needs no MPI environment.
bool LaunchedByMPI()
{
  for (const char* v : { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS" })
  {
    if (std::getenv(v))
    {
      return true;
    }
  }
  return false;
}

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double ParseNumber(const std::string& flag, const std::string& s)
{
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
  {
    Fail(flag + ": '" + s + "' is not a number");
  }
  return v;
}

long long ParseInt(const std::string& flag, const std::string& s, long long lo, long long hi)
{
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
  {
    Fail(flag + ": '" + s + "' must be an integer in [" + std::to_string(lo) + ", " +
      std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> ParseVector(const std::string& flag, const std::string& s, size_t n)
{
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    v.push_back(ParseNumber(flag, item));
  }
  if (v.size() != n)
  {
    Fail(flag + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + s + "'");
  }
  return v;
}

// Cells of `grid` given to `piece` of `pieces`: recursive bisection of the cell centres along
// the longest axis (spatial) or a hash of the cell id (random).
enum class Split
{
  Spatial,
  Random,
  None
};

vtkSmartPointer<vtkUnstructuredGrid> SplitCells(vtkUnstructuredGrid* grid,
  int piece,
  int pieces,
  Split how)
{
  const vtkIdType n = grid->GetNumberOfCells();
  vtkNew<vtkIdList> keep;
  if (how == Split::None)
  {
    // Every cell stays on rank 0, as a reader of a single-piece file leaves them.
    for (vtkIdType c = 0; piece == 0 && c < n; ++c)
    {
      keep->InsertNextId(c);
    }
  }
  else if (how == Split::Spatial)
  {
    std::vector<std::array<double, 3>> centre(n);
    std::vector<vtkIdType> ids(n);
    for (vtkIdType c = 0; c < n; ++c)
    {
      double b[6];
      grid->GetCellBounds(c, b);
      centre[c] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
      ids[c] = c;
    }
    size_t lo = 0, hi = ids.size();
    int p0 = 0, np = pieces;
    while (np > 1)
    {
      double mn[3] = { 1e300, 1e300, 1e300 }, mx[3] = { -1e300, -1e300, -1e300 };
      for (size_t i = lo; i < hi; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          mn[k] = std::min(mn[k], centre[ids[i]][k]);
          mx[k] = std::max(mx[k], centre[ids[i]][k]);
        }
      }
      int axis = 0;
      for (int k = 1; k < 3; ++k)
      {
        axis = (mx[k] - mn[k] > mx[axis] - mn[axis]) ? k : axis;
      }
      const int left = np / 2;
      const size_t mid = lo + (hi - lo) * left / np;
      std::nth_element(ids.begin() + lo,
        ids.begin() + mid,
        ids.begin() + hi,
        [&](vtkIdType a, vtkIdType b) {
          return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
        });
      if (piece < p0 + left)
      {
        hi = mid;
        np = left;
      }
      else
      {
        lo = mid;
        p0 += left;
        np -= left;
      }
    }
    for (size_t i = lo; i < hi; ++i)
    {
      keep->InsertNextId(ids[i]);
    }
  }
  else
  {
    for (vtkIdType c = 0; c < n; ++c)
    {
      if (static_cast<int>((static_cast<uint64_t>(c) * 2654435761u) % pieces) == piece)
      {
        keep->InsertNextId(c);
      }
    }
  }
  vtkNew<vtkExtractCells> extract;
  extract->SetInputData(grid);
  extract->SetCellList(keep);
  extract->Update();
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(extract->GetOutput());
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
} // namespace

int main(int argc, char* argv[])
{
  vtkSmartPointer<vtkMultiProcessController> controller;
  if (LaunchedByMPI())
  {
    auto mpi = vtkSmartPointer<vtkMPIController>::New();
    mpi->Initialize(&argc, &argv);
    controller = mpi;
  }
  else
  {
    controller = vtkSmartPointer<vtkDummyController>::New();
    controller->Initialize(&argc, &argv);
  }
  vtkMultiProcessController::SetGlobalController(controller);
  Controller = controller;
  const int rank = Rank(), ranks = Ranks();
  std::map<std::string, std::string> opt;
  const std::vector<std::string> valued = { "--dataset",
    "--cells",
    "--seed",
    "--input",
    "--array",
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
    "--threads",
    "--termination",
    "--background",
    "--output",
    "--stats",
    "--frames",
    "--mapper",
    "--mode",
    "--threshold",
    "--split" };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      if (rank == 0)
      {
        std::cout << Usage;
      }
      controller->Finalize();
      return 0;
    }
    if (a == "--cell-data")
    {
      opt[a] = "1";
      continue;
    }
    if (std::find(valued.begin(), valued.end(), a) == valued.end())
    {
      Fail("unknown option '" + a + "' (see --help)");
    }
    if (i + 1 >= argc)
    {
      Fail(a + " needs a value");
    }
    opt[a] = argv[++i];
  }
  auto has = [&](const char* k) { return opt.count(k) > 0; };
  if (has("--dataset") == has("--input"))
  {
    Fail("give exactly one of --dataset enzo or --input FILE (see --help)");
  }
  if (has("--tf") && has("--colormap"))
  {
    Fail("give at most one of --tf and --colormap");
  }
  if (has("--camera") && (has("--camera-position") || has("--focal-point")))
  {
    Fail("give either --camera PRESET or --camera-position/--focal-point");
  }
  if (has("--camera-position") != has("--focal-point"))
  {
    Fail("--camera-position and --focal-point go together");
  }

  int width = 1024, height = 1024;
  if (has("--size"))
  {
    const std::string s = opt["--size"];
    const size_t x = s.find('x');
    if (x == std::string::npos)
    {
      Fail("--size: expected WxH, got '" + s + "'");
    }
    width = static_cast<int>(ParseInt("--size", s.substr(0, x), 1, 16384));
    height = static_cast<int>(ParseInt("--size", s.substr(x + 1), 1, 16384));
  }
  const int samples =
    has("--samples") ? static_cast<int>(ParseInt("--samples", opt["--samples"], 1, 1000000)) : 512;
  const int threads =
    has("--threads") ? static_cast<int>(ParseInt("--threads", opt["--threads"], 0, 1024)) : 0;
  const int frames =
    has("--frames") ? static_cast<int>(ParseInt("--frames", opt["--frames"], 1, 1000)) : 1;
  const double termination =
    has("--termination") ? ParseNumber("--termination", opt["--termination"]) : 0.999;
  if (termination <= 0 || termination > 1)
  {
    Fail("--termination must be in (0, 1]");
  }
  std::vector<double> background = { 0, 0, 0 };
  if (has("--background"))
  {
    background = ParseVector("--background", opt["--background"], 3);
  }

  const std::string mode = has("--mode") ? opt["--mode"] : "hybrid";
  if (mode != "hybrid" && mode != "object-order")
  {
    Fail("--mode: expected hybrid or object-order, got '" + mode + "'");
  }
  double threshold = -1;
  if (has("--threshold") && opt["--threshold"] != "auto")
  {
    threshold =
      opt["--threshold"] == "inf" ? VTK_DOUBLE_MAX : ParseNumber("--threshold", opt["--threshold"]);
    if (threshold < 0)
    {
      Fail("--threshold must be a non-negative number, auto or inf");
    }
  }
  const std::string split = has("--split") ? opt["--split"] : "spatial";
  if (split != "spatial" && split != "random" && split != "none")
  {
    Fail("--split: expected spatial, random or none, got '" + split + "'");
  }

  // --- Load (each rank its own piece).
  const double tLoad = Now();
  double distributeSeconds = 0;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  std::string datasetName;
  if (has("--dataset"))
  {
    if (opt["--dataset"] != "enzo")
    {
      Fail("--dataset: only 'enzo' is available");
    }
    vtkNew<vtkEnzoLikeSource> src;
    if (has("--cells"))
    {
      src->SetNumberOfCells(ParseInt("--cells", opt["--cells"], 6, 2000000000LL));
    }
    if (has("--seed"))
    {
      src->SetSeed(static_cast<int>(ParseInt("--seed", opt["--seed"], 0, 1 << 30)));
    }
    if (split == "spatial")
    {
      src->UpdatePiece(rank, ranks, 0);
      grid = src->GetOutput();
    }
    else
    {
      src->Update();
      const double t = Now();
      grid = src->GetOutput();
      if (ranks > 1)
      {
        grid = SplitCells(grid, rank, ranks, split == "none" ? Split::None : Split::Random);
      }
      distributeSeconds = Now() - t;
    }
    datasetName = "enzo";
  }
  else
  {
    const std::string file = opt["--input"];
    if (!std::ifstream(file).good())
    {
      Fail("cannot open input file '" + file + "'", 1);
    }
    vtkSmartPointer<vtkAlgorithm> reader;
    if (EndsWith(file, ".vtu"))
    {
      auto r = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
      r->SetFileName(file.c_str());
      r->Update();
      grid = r->GetOutput();
      reader = r;
    }
    else if (EndsWith(file, ".pvtu"))
    {
      auto r = vtkSmartPointer<vtkXMLPUnstructuredGridReader>::New();
      r->SetFileName(file.c_str());
      r->Update();
      grid = r->GetOutput();
      reader = r;
    }
    else if (EndsWith(file, ".vtk"))
    {
      auto r = vtkSmartPointer<vtkUnstructuredGridReader>::New();
      r->SetFileName(file.c_str());
      if (!r->IsFileUnstructuredGrid())
      {
        Fail("'" + file + "' is not a legacy VTK unstructured grid", 1);
      }
      r->Update();
      grid = r->GetOutput();
      reader = r;
    }
    else
    {
      Fail("--input: unsupported file type (use .vtu, .pvtu or .vtk): '" + file + "'");
    }
    if (!grid || reader->GetErrorCode() != 0 || grid->GetNumberOfPoints() == 0)
    {
      Fail("could not read an unstructured grid from '" + file +
          "' (note: this VTK's XML reader fails on .vtu files with appended data; write them "
          "with inline binary or ASCII data)",
        1);
    }
    if (ranks > 1)
    {
      const double t = Now();
      grid = SplitCells(grid,
        rank,
        ranks,
        split == "spatial" ? Split::Spatial : (split == "none" ? Split::None : Split::Random));
      distributeSeconds = Now() - t;
    }
    datasetName = file;
  }
  const double loadSeconds = Now() - tLoad - distributeSeconds;

  // --- Scalars.
  const bool cellData = has("--cell-data");
  vtkDataArray* array = nullptr;
  if (has("--array"))
  {
    array = cellData ? grid->GetCellData()->GetArray(opt["--array"].c_str())
                     : grid->GetPointData()->GetArray(opt["--array"].c_str());
    if (!array)
    {
      Fail(std::string("no ") + (cellData ? "cell" : "point") + " array named '" + opt["--array"] +
          "'",
        1);
    }
  }
  else
  {
    array = cellData ? grid->GetCellData()->GetScalars() : grid->GetPointData()->GetScalars();
    if (!array)
    {
      Fail(std::string("the input has no active ") + (cellData ? "cell" : "point") +
          " scalars; name one with --array",
        1);
    }
  }
  if (array->GetNumberOfComponents() != 1)
  {
    Fail("array '" + std::string(array->GetName() ? array->GetName() : "") + "' has " +
        std::to_string(array->GetNumberOfComponents()) + " components; need 1",
      1);
  }
  double range[2];
  array->GetRange(range);
  if (array->GetNumberOfTuples() == 0)
  {
    range[0] = VTK_DOUBLE_MAX;
    range[1] = -VTK_DOUBLE_MAX;
  }
  {
    double mine[2] = { range[0], -range[1] }, all[2];
    controller->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
    range[0] = all[0];
    range[1] = -all[1];
    if (!(range[0] <= range[1]))
    {
      range[0] = 0;
      range[1] = 1;
    }
  }

  // --- Transfer function.
  double bounds[6];
  grid->GetBounds(bounds);
  {
    // Global bounds (an empty piece reports an inverted box).
    double mine[6], all[6];
    const bool empty = grid->GetNumberOfPoints() == 0;
    for (int k = 0; k < 3; ++k)
    {
      mine[2 * k] = empty ? VTK_DOUBLE_MAX : bounds[2 * k];
      mine[2 * k + 1] = empty ? VTK_DOUBLE_MAX : -bounds[2 * k + 1];
    }
    controller->AllReduce(mine, all, 6, vtkCommunicator::MIN_OP);
    for (int k = 0; k < 3; ++k)
    {
      bounds[2 * k] = all[2 * k];
      bounds[2 * k + 1] = -all[2 * k + 1];
    }
  }
  const double diag = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  double unit = diag > 0 ? diag / 100 : 1.0;
  if (has("--unit-distance"))
  {
    unit = ParseNumber("--unit-distance", opt["--unit-distance"]);
    if (!(unit > 0))
    {
      Fail("--unit-distance must be positive");
    }
  }
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  std::string tfName;
  if (has("--colormap"))
  {
    std::string err;
    hvr::ColorMap cm;
    if (!hvr::ReadColorMapPreset(opt["--colormap"], cm, err))
    {
      Fail("--colormap: " + err, 1);
    }
    hvr::ApplyColorMap(cm, range, color, opacity);
    tfName = opt["--colormap"];
  }
  else
  {
    tfName = has("--tf") ? opt["--tf"] : "medium";
    if (!hvr::ApplyOpacityPreset(tfName, range, color, opacity))
    {
      Fail("--tf: unknown preset '" + tfName + "' (most-dense, dense, medium, light, most-light)");
    }
  }
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(unit);
  property->SetInterpolationTypeToLinear();

  // --- Mapper, volume, renderer.
  const std::string mapperName = has("--mapper") ? opt["--mapper"] : "hybrid";
  if (mapperName != "hybrid" && mapperName != "bunyk" && mapperName != "projected-tetra")
  {
    Fail("--mapper: unknown mapper '" + mapperName + "' (hybrid, bunyk, projected-tetra)");
  }
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> used = mapper.Get();
  if (mapperName == "bunyk")
  {
    auto m = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    m->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
    m->AutoAdjustSampleDistancesOff();
    m->SetImageSampleDistance(1.0);
    if (threads > 0)
    {
      m->SetNumberOfThreads(threads);
    }
    used = m;
  }
  else if (mapperName == "projected-tetra")
  {
    used = vtkSmartPointer<vtkOpenGLProjectedTetrahedraMapper>::New();
  }
  used->SetInputData(grid);
  if (has("--array"))
  {
    used->SetScalarMode(
      cellData ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    used->SelectScalarArray(opt["--array"].c_str());
  }
  else
  {
    used->SetScalarMode(cellData ? VTK_SCALAR_MODE_USE_CELL_DATA : VTK_SCALAR_MODE_USE_POINT_DATA);
  }
  mapper->SetSamplesPerRay(samples);
  mapper->SetNumberOfThreads(threads);
  mapper->SetEarlyRayTerminationOpacity(termination);
  mapper->SetController(controller);
  mapper->SetMode(mode == "hybrid" ? vtkHybridUnstructuredVolumeMapper::HYBRID
                                   : vtkHybridUnstructuredVolumeMapper::OBJECT_ORDER);
  mapper->SetThreshold(threshold);
  if (ranks > 1 && mapperName != "hybrid")
  {
    Fail("--mapper " + mapperName + " renders on one process only");
  }
  vtkNew<vtkVolume> volume;
  volume->SetMapper(used);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(background[0], background[1], background[2]);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  window->AddRenderer(renderer);

  vtkCamera* cam = renderer->GetActiveCamera();
  std::string cameraName;
  if (has("--camera-position"))
  {
    const auto p = ParseVector("--camera-position", opt["--camera-position"], 3);
    const auto f = ParseVector("--focal-point", opt["--focal-point"], 3);
    const auto u = has("--view-up") ? ParseVector("--view-up", opt["--view-up"], 3)
                                    : std::vector<double>{ 0, 1, 0 };
    cam->SetPosition(p[0], p[1], p[2]);
    cam->SetFocalPoint(f[0], f[1], f[2]);
    cam->SetViewUp(u[0], u[1], u[2]);
    cameraName = "custom";
  }
  else
  {
    cameraName = has("--camera") ? opt["--camera"] : "zoom-out";
    if (!hvr::ApplyCameraPreset(cameraName, bounds, cam))
    {
      Fail("--camera: unknown preset '" + cameraName + "' (zoom-out, mid-zoom, zoom-in)");
    }
  }
  if (has("--view-angle"))
  {
    const double a = ParseNumber("--view-angle", opt["--view-angle"]);
    if (!(a > 0 && a < 180))
    {
      Fail("--view-angle must be in (0, 180)");
    }
    cam->SetViewAngle(a);
  }
  if (has("--parallel-scale"))
  {
    const double s = ParseNumber("--parallel-scale", opt["--parallel-scale"]);
    if (!(s > 0))
    {
      Fail("--parallel-scale must be positive");
    }
    cam->ParallelProjectionOn();
    cam->SetParallelScale(s);
  }
  double fp[3], pos[3];
  cam->GetFocalPoint(fp);
  cam->GetPosition(pos);
  if (fp[0] == pos[0] && fp[1] == pos[1] && fp[2] == pos[2])
  {
    Fail("camera position and focal point coincide");
  }
  renderer->ResetCameraClippingRange(bounds); // the same on every rank

  // Every rank reports the bounds of the whole mesh, so that VTK's frustum culling makes the
  // same decision everywhere (a rank skipping a collective render would hang the others).
  mapper->UpdateGlobalBounds();
  double renderSeconds = 0;
  for (int f = 0; f < frames; ++f)
  {
    const double t0 = Now();
    window->Render();
    renderSeconds = Now() - t0;
  }
  std::string statsJSON;
  if (mapperName == "hybrid")
  {
    statsJSON = mapper->GetLastFrameStatistics();
    if (statsJSON.empty())
    {
      Fail("rendering failed (see the messages above)", 1);
    }
  }
  else
  {
    // VTK's mappers report no phases: the frame is the window render.
    char buf[256];
    std::snprintf(buf,
      sizeof(buf),
      "{\n  \"total_seconds\": %.9g,\n  \"image\": [%d, %d]\n}\n",
      0.0,
      width,
      height);
    statsJSON = buf;
  }

  if (rank == 0 && has("--output"))
  {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff(); // keep the stats of the timed frame
    grab->Update();
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(opt["--output"].c_str());
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    if (writer->GetErrorCode() != 0)
    {
      Fail("could not write '" + opt["--output"] + "'", 1);
    }
  }

  double cellsAll = static_cast<double>(grid->GetNumberOfCells()), cellsSum = 0;
  controller->AllReduce(&cellsAll, &cellsSum, 1, vtkCommunicator::SUM_OP);
  if (rank != 0)
  {
    controller->Finalize();
    return 0;
  }
  std::printf("hybrid-render: %s, %lld cells, %d x %d, %d samples per ray, tf %s, camera %s, "
              "%d rank(s), mode %s\n",
    datasetName.c_str(),
    static_cast<long long>(cellsSum),
    width,
    height,
    samples,
    tfName.c_str(),
    cameraName.c_str(),
    ranks,
    ranks > 1 ? mode.c_str() : "serial");
  std::printf("load (apart from the frame): %.4f s", loadSeconds);
  if (ranks > 1)
  {
    std::printf(", split among ranks: %.4f s", distributeSeconds);
  }
  std::printf("\n");
  if (mapperName == "hybrid")
  {
    std::printf("%s", mapper->GetLastFrameStatisticsTable());
    if (ranks > 1)
    {
      std::printf("per rank (the paper's Table 3):\n%s", mapper->GetLastParallelStatisticsTable());
    }
  }
  else
  {
    std::printf("mapper %s: frame = window render below\n", mapperName.c_str());
  }
  std::printf("window render (wall, incl. OpenGL): %.4f s\n", renderSeconds);

  if (has("--stats"))
  {
    std::string json = statsJSON;
    const size_t close = json.rfind('}');
    char extra[512];
    std::snprintf(extra,
      sizeof(extra),
      ",\n  \"load_seconds\": %.9g,\n  \"distribute_seconds\": %.9g,\n  \"render_window_seconds\": "
      "%.9g,\n  \"mapper\": \"%s\",\n  \"dataset\": \"%s\",\n"
      "  \"input_cells\": %lld,\n  \"transfer_function\": \"%s\",\n  \"camera\": \"%s\",\n"
      "  \"unit_distance\": %.9g\n",
      loadSeconds,
      distributeSeconds,
      renderSeconds,
      mapperName.c_str(),
      has("--dataset") ? "enzo" : "file",
      static_cast<long long>(cellsSum),
      has("--colormap") ? "colormap" : tfName.c_str(),
      cameraName.c_str(),
      unit);
    // Drop the closing newline before '}' and append our members.
    size_t cut = close;
    while (cut > 0 && (json[cut - 1] == '\n' || json[cut - 1] == ' '))
    {
      --cut;
    }
    json = json.substr(0, cut) + extra + "}\n";
    std::ofstream out(opt["--stats"]);
    out << json;
    if (!out)
    {
      Fail("could not write '" + opt["--stats"] + "'", 1);
    }
  }
  controller->Finalize();
  return 0;
}
