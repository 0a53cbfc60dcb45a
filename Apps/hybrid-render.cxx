// hybrid-render: renders an unstructured mesh (generated or read from a file) with
// vtkHybridUnstructuredVolumeMapper to an image and prints the per-phase timing table.
// Run with --help for the flags. The steps: ParseOptions (HvrRenderOptions), LoadMesh (a
// generated mesh or ReadMeshFile of HvrMeshInput, split among ranks), BuildScene (transfer
// function, mapper, volume, renderer, camera), RenderFrames, then the image, the printed
// tables and the statistics JSON.
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDummyController.h"
#include "vtkEnzoLikeSource.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkImageWriter.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkOpenGLProjectedTetrahedraMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtk_mpi.h"

#include "HvrAccuracyStudy.h"
#include "HvrCLIError.h"
#include "HvrCameraPresets.h"
#include "HvrImageOutput.h"
#include "HvrMeshInput.h"
#include "HvrMeshSplit.h"
#include "HvrParaViewColorMap.h"
#include "HvrRenderOptions.h"
#include "HvrTransferFunctionPresets.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using hvr::CLIError;
using hvr::RenderOptions;

vtkMultiProcessController* Controller = nullptr;

int Rank()
{
  return Controller ? Controller->GetLocalProcessId() : 0;
}

int Ranks()
{
  return Controller ? Controller->GetNumberOfProcesses() : 1;
}

[[noreturn]] void Fail(const std::string& msg, int code)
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

vtkSmartPointer<vtkMultiProcessController> InitializeController(int* argc, char*** argv)
{
  vtkSmartPointer<vtkMultiProcessController> controller;
  if (LaunchedByMPI())
  {
    auto mpi = vtkSmartPointer<vtkMPIController>::New();
    mpi->Initialize(argc, argv);
    controller = mpi;
  }
  else
  {
    controller = vtkSmartPointer<vtkDummyController>::New();
    controller->Initialize(argc, argv);
  }
  vtkMultiProcessController::SetGlobalController(controller);
  Controller = controller;
  return controller;
}

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---- Loading.

struct LoadedMesh
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid; ///< this rank's piece
  std::string Name;                          ///< "enzo" or the file name
  hvr::ScalarChoice Scalars;
  double Range[2] = { 0, 1 };              ///< of the scalars over all ranks
  double Bounds[6] = { 0, 1, 0, 1, 0, 1 }; ///< over all ranks
  long long InputCells = 0;                ///< cells of the input (all ranks), before splitting
  double LoadSeconds = 0;
  double DistributeSeconds = 0;
};

/// The generated Enzo-like mesh: only this rank's piece when split spatially (then
/// `split` is false), else all of it.
vtkSmartPointer<vtkUnstructuredGrid> GenerateEnzo(const RenderOptions& opt, bool& split)
{
  vtkNew<vtkEnzoLikeSource> src;
  if (opt.Cells > 0)
  {
    src->SetNumberOfCells(opt.Cells);
  }
  if (opt.Seed >= 0)
  {
    src->SetSeed(opt.Seed);
  }
  split = opt.SplitMode != hvr::Split::Spatial;
  if (!split)
  {
    src->UpdatePiece(Rank(), Ranks(), 0);
  }
  else
  {
    src->Update();
  }
  return src->GetOutput();
}

/// The whole input file (every rank reads it and keeps its part).
vtkSmartPointer<vtkUnstructuredGrid> ReadInput(const RenderOptions& opt)
{
  std::vector<std::string> notes;
  vtkSmartPointer<vtkUnstructuredGrid> grid = hvr::ReadMeshFile(opt.Input, notes);
  for (const auto& n : notes)
  {
    if (Rank() == 0)
    {
      std::printf("hybrid-render: %s\n", n.c_str());
    }
  }
  return grid;
}

/// Global range of the array's component (-1: its magnitude) over all ranks ([0, 1] when
/// empty everywhere).
void GlobalRange(vtkDataArray* array, int component, double range[2])
{
  if (array)
  {
    array->GetRange(range, component);
  }
  if (!array || array->GetNumberOfTuples() == 0)
  {
    range[0] = VTK_DOUBLE_MAX;
    range[1] = -VTK_DOUBLE_MAX;
  }
  double mine[2] = { range[0], -range[1] }, all[2];
  Controller->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
  range[0] = all[0];
  range[1] = -all[1];
  if (!(range[0] <= range[1]))
  {
    range[0] = 0;
    range[1] = 1;
  }
}

/// Global bounds over all ranks (an empty piece reports an inverted box).
void GlobalBounds(vtkUnstructuredGrid* grid, double bounds[6])
{
  grid->GetBounds(bounds);
  double mine[6], all[6];
  const bool empty = grid->GetNumberOfPoints() == 0;
  for (int k = 0; k < 3; ++k)
  {
    mine[2 * k] = empty ? VTK_DOUBLE_MAX : bounds[2 * k];
    mine[2 * k + 1] = empty ? VTK_DOUBLE_MAX : -bounds[2 * k + 1];
  }
  Controller->AllReduce(mine, all, 6, vtkCommunicator::MIN_OP);
  for (int k = 0; k < 3; ++k)
  {
    bounds[2 * k] = all[2 * k];
    bounds[2 * k + 1] = -all[2 * k + 1];
  }
}

void LoadMesh(const RenderOptions& opt, LoadedMesh& mesh)
{
  const double t0 = Now();
  bool split = true;
  if (!opt.Dataset.empty())
  {
    mesh.Grid = GenerateEnzo(opt, split);
    mesh.Name = opt.Dataset;
  }
  else
  {
    mesh.Grid = ReadInput(opt);
    mesh.Name = opt.Input;
  }
  // Chosen on the whole mesh (or on every rank's generated piece, which have the same
  // arrays), so that every rank renders the same array.
  mesh.Scalars = hvr::ChooseScalars(mesh.Grid,
    opt.Array,
    opt.CellData,
    !opt.ComponentGiven ? -2 : (opt.Magnitude ? -1 : opt.Component));
  if (mesh.Scalars.Chosen && Rank() == 0)
  {
    std::printf("hybrid-render: rendering %s (%s)\n",
      mesh.Scalars.Describe().c_str(),
      mesh.Scalars.Why.c_str());
  }
  const double t1 = Now();
  if (split && Ranks() > 1)
  {
    mesh.Grid = hvr::SplitCells(mesh.Grid, Rank(), Ranks(), opt.SplitMode);
  }
  mesh.DistributeSeconds = Now() - t1;
  mesh.LoadSeconds = t1 - t0;
  GlobalRange(hvr::GetScalars(mesh.Grid, mesh.Scalars), mesh.Scalars.RangeComponent(), mesh.Range);
  GlobalBounds(mesh.Grid, mesh.Bounds);
  double mine = static_cast<double>(mesh.Grid->GetNumberOfCells()), all = 0;
  Controller->AllReduce(&mine, &all, 1, vtkCommunicator::SUM_OP);
  mesh.InputCells = static_cast<long long>(all);
}

// ---- The scene.

struct Scene
{
  vtkNew<vtkHybridUnstructuredVolumeMapper> Hybrid;
  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> Mapper; ///< Hybrid or VTK's
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkRenderer> Renderer;
  /// Only where OpenGL is used (VTK's mappers) or asked for aborts (--test-abort-rank): the
  /// hybrid mapper renders without a window (RenderImage), so it needs no X server.
  vtkSmartPointer<vtkRenderWindow> Window;
  double UnitDistance = 1;
  int Width = 0, Height = 0;
  /// One frame: the hybrid mapper's image, or the window's render with VTK's mapper.
  bool Render()
  {
    if (this->Mapper == this->Hybrid.Get())
    {
      return this->Hybrid->RenderImage(this->Renderer, this->Volume, this->Width, this->Height);
    }
    this->Window->Render();
    return true;
  }
};

void BuildTransferFunction(const RenderOptions& opt, const LoadedMesh& mesh, Scene& scene)
{
  const double* b = mesh.Bounds;
  const double diag = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  scene.UnitDistance = opt.UnitDistance > 0 ? opt.UnitDistance : (diag > 0 ? diag / 100 : 1.0);
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  if (!opt.ColorMapFile.empty())
  {
    std::string err;
    hvr::ColorMap cm;
    if (!hvr::ReadColorMapPreset(opt.ColorMapFile, cm, err))
    {
      throw CLIError("--colormap: " + err, 1);
    }
    hvr::ApplyColorMap(cm, mesh.Range, color, opacity);
  }
  else
  {
    hvr::ApplyOpacityPreset(opt.OpacityPreset, mesh.Range, color, opacity);
  }
  scene.Property->SetColor(color);
  scene.Property->SetScalarOpacity(opacity);
  scene.Property->SetScalarOpacityUnitDistance(scene.UnitDistance);
  scene.Property->SetInterpolationTypeToLinear();
}

void BuildMapper(const RenderOptions& opt, const LoadedMesh& mesh, Scene& scene)
{
  scene.Mapper = scene.Hybrid.Get();
  if (opt.Mapper == "bunyk")
  {
    auto m = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    m->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
    m->AutoAdjustSampleDistancesOff();
    m->SetImageSampleDistance(1.0);
    if (opt.Threads > 0)
    {
      m->SetNumberOfThreads(opt.Threads);
    }
    scene.Mapper = m;
  }
  else if (opt.Mapper == "projected-tetra")
  {
    scene.Mapper = vtkSmartPointer<vtkOpenGLProjectedTetrahedraMapper>::New();
  }
  scene.Mapper->SetInputData(mesh.Grid);
  const bool cells = mesh.Scalars.CellData;
  if (!mesh.Scalars.Name.empty())
  {
    scene.Mapper->SetScalarMode(
      cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    scene.Mapper->SelectScalarArray(mesh.Scalars.Name.c_str());
  }
  else
  {
    scene.Mapper->SetScalarMode(
      cells ? VTK_SCALAR_MODE_USE_CELL_DATA : VTK_SCALAR_MODE_USE_POINT_DATA);
  }
  vtkHybridUnstructuredVolumeMapper* h = scene.Hybrid;
  h->SetSamplesPerRay(opt.Samples);
  h->SetTargetError(opt.TargetError);
  h->SetNumberOfThreads(opt.Threads);
  h->SetEarlyRayTerminationOpacity(opt.Termination);
  h->SetController(Controller);
  h->SetMode(opt.Mode == "hybrid" ? vtkHybridUnstructuredVolumeMapper::HYBRID
                                  : vtkHybridUnstructuredVolumeMapper::OBJECT_ORDER);
  h->SetThreshold(opt.Threshold);
  if (mesh.Scalars.NumberOfComponents > 1)
  {
    h->SetVectorMode(mesh.Scalars.Component < 0 ? vtkHybridUnstructuredVolumeMapper::MAGNITUDE
                                                : vtkHybridUnstructuredVolumeMapper::COMPONENT);
    h->SetVectorComponent(std::max(0, mesh.Scalars.Component));
  }
  h->SetExchangeThroughMPI(opt.Exchange == "mpi");
  h->SetRedistribute(opt.Redistribute == "always"
      ? vtkHybridUnstructuredVolumeMapper::REDISTRIBUTE_ALWAYS
      : (opt.Redistribute == "never"
            ? vtkHybridUnstructuredVolumeMapper::REDISTRIBUTE_NEVER
            : vtkHybridUnstructuredVolumeMapper::REDISTRIBUTE_WHEN_UNBALANCED));
  h->SetIntegrationMode(opt.Integration == "exact" ? vtkHybridUnstructuredVolumeMapper::EXACT
                                                   : vtkHybridUnstructuredVolumeMapper::SAMPLED);
}

void SetUpCamera(const RenderOptions& opt, const LoadedMesh& mesh, vtkCamera* cam)
{
  if (opt.CustomCamera)
  {
    cam->SetPosition(opt.Position.data());
    cam->SetFocalPoint(opt.FocalPoint.data());
    cam->SetViewUp(opt.ViewUp.data());
  }
  else
  {
    hvr::ApplyCameraPreset(opt.CameraPreset, mesh.Bounds, cam);
  }
  if (opt.ViewAngle > 0)
  {
    cam->SetViewAngle(opt.ViewAngle);
  }
  if (opt.ParallelScale > 0)
  {
    cam->ParallelProjectionOn();
    cam->SetParallelScale(opt.ParallelScale);
  }
}

void BuildScene(const RenderOptions& opt, const LoadedMesh& mesh, Scene& scene)
{
  BuildTransferFunction(opt, mesh, scene);
  BuildMapper(opt, mesh, scene);
  scene.Volume->SetMapper(scene.Mapper);
  scene.Volume->SetProperty(scene.Property);
  scene.Renderer->AddVolume(scene.Volume);
  scene.Renderer->SetBackground(opt.Background.data());
  scene.Width = opt.Width;
  scene.Height = opt.Height;
  if (opt.Mapper != "hybrid" || opt.TestAbortRank >= 0)
  {
    // A window is created (and its X connection opened) only when it is rendered: for the
    // abort test it only carries the AbortCheckEvent.
    scene.Window = vtkSmartPointer<vtkRenderWindow>::New();
    scene.Window->SetOffScreenRendering(1);
    scene.Window->SetSize(opt.Width, opt.Height);
    scene.Window->AddRenderer(scene.Renderer);
  }
  SetUpCamera(opt, mesh, scene.Renderer->GetActiveCamera());
  double bounds[6];
  std::copy(mesh.Bounds, mesh.Bounds + 6, bounds);
  scene.Renderer->ResetCameraClippingRange(bounds); // the same on every rank
}

// ---- Running and the outputs.

using JSON = nlohmann::ordered_json; // keeps the mapper's order of members

/// --test-abort-rank: the first frame is aborted on one rank, as a VTK application's
/// AbortCheckEvent observer would, once the mapper has reported progress.
struct TestAbort
{
  bool Progressed = false;
  bool Armed = true;
  static void OnProgress(vtkObject*, unsigned long, void* self, void* progress)
  {
    static_cast<TestAbort*>(self)->Progressed = *static_cast<double*>(progress) > 0;
  }
  static void OnAbortCheck(vtkObject* window, unsigned long, void* self, void*)
  {
    TestAbort& t = *static_cast<TestAbort*>(self);
    if (t.Armed && t.Progressed)
    {
      static_cast<vtkRenderWindow*>(window)->SetAbortRender(1);
    }
  }
};

/// --test-abort-rank: one line per rank and frame.
void ReportTestFrame(Scene& scene, int frame)
{
  const std::string text = scene.Hybrid->GetLastFrameStatistics();
  if (text.empty())
  {
    std::printf("hybrid-render: frame %d, rank %d of %d: failed\n", frame, Rank(), Ranks());
    return;
  }
  const JSON stats = JSON::parse(text);
  const JSON& mine = stats["per_rank"][static_cast<size_t>(Rank())];
  std::printf("hybrid-render: frame %d, rank %d of %d: %s, %lld samples on this rank, %.4f s\n",
    frame,
    Rank(),
    Ranks(),
    stats.value("aborted", false) ? "aborted" : "complete",
    mine["samples"].get<long long>(),
    stats["total_seconds"].get<double>());
  std::fflush(stdout);
}

/// Renders the frames; returns the window render time of the last one.
double RenderFrames(const RenderOptions& opt, Scene& scene)
{
  // Every rank reports the bounds of the whole mesh, so that VTK's frustum culling makes the
  // same decision everywhere (a rank skipping a collective render would hang the others).
  scene.Hybrid->UpdateGlobalBounds();
  TestAbort abort;
  if (opt.TestAbortRank == Rank())
  {
    vtkNew<vtkCallbackCommand> progress, check;
    progress->SetCallback(&TestAbort::OnProgress);
    progress->SetClientData(&abort);
    check->SetCallback(&TestAbort::OnAbortCheck);
    check->SetClientData(&abort);
    scene.Hybrid->AddObserver(vtkCommand::ProgressEvent, progress);
    scene.Window->AddObserver(vtkCommand::AbortCheckEvent, check);
  }
  double seconds = 0;
  for (int f = 0; f < opt.Frames; ++f)
  {
    const double t0 = Now();
    scene.Render();
    seconds = Now() - t0;
    abort.Armed = false;
    if (opt.TestAbortRank >= 0)
    {
      ReportTestFrame(scene, f + 1);
    }
  }
  scene.Hybrid->RemoveObservers(vtkCommand::ProgressEvent);
  if (scene.Window)
  {
    scene.Window->RemoveObservers(vtkCommand::AbortCheckEvent);
  }
  return seconds;
}

/// The mapper's statistics of the last frame as they are (whatever its phases are called).
JSON FrameStatistics(const RenderOptions& opt, Scene& scene)
{
  if (opt.Mapper != "hybrid")
  {
    // VTK's mappers report no phases: the frame is the window render.
    JSON stats = JSON::object();
    stats["total_seconds"] = 0.0;
    stats["image"] = { opt.Width, opt.Height };
    return stats;
  }
  const std::string text = scene.Hybrid->GetLastFrameStatistics();
  if (text.empty())
  {
    throw CLIError("rendering failed (see the messages above)", 1);
  }
  JSON stats;
  try
  {
    stats = JSON::parse(text);
  }
  catch (const JSON::exception& e)
  {
    throw CLIError(std::string("the mapper's statistics are not valid JSON: ") + e.what(), 1);
  }
  if (!stats.is_object())
  {
    throw CLIError("the mapper's statistics are not a JSON object", 1);
  }
  return stats;
}

void WriteImage(const RenderOptions& opt, Scene& scene)
{
  vtkSmartPointer<vtkImageData> image;
  if (opt.Mapper == "hybrid")
  {
    vtkNew<vtkFloatArray> rgba;
    scene.Hybrid->GetLastImage(rgba);
    image = hvr::ComposeOverBackground(rgba, opt.Width, opt.Height, opt.Background.data());
    if (!image)
    {
      throw CLIError("no image was rendered (see the messages above)", 1);
    }
  }
  else
  {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(scene.Window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff(); // keep the stats of the timed frame
    grab->Update();
    image = grab->GetOutput();
  }
  vtkSmartPointer<vtkImageWriter> writer = hvr::NewImageWriter(opt.Output);
  writer->SetFileName(opt.Output.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    throw CLIError("could not write '" + opt.Output + "'", 1);
  }
}

/// The hybrid mapper's last image as raw float32 RGBA (rank 0 holds the whole image).
void WriteFloatImage(const RenderOptions& opt, Scene& scene)
{
  vtkNew<vtkFloatArray> rgba;
  scene.Hybrid->GetLastImage(rgba);
  std::ofstream out(opt.FloatImage, std::ios::binary);
  out.write(reinterpret_cast<const char*>(rgba->GetPointer(0)),
    static_cast<std::streamsize>(sizeof(float) * 4 * rgba->GetNumberOfTuples()));
  if (!out)
  {
    throw CLIError("could not write '" + opt.FloatImage + "'", 1);
  }
}

void PrintSummary(const RenderOptions& opt,
  const LoadedMesh& mesh,
  Scene& scene,
  const JSON& stats,
  double renderSeconds)
{
  // The input's cells as read; the mapper renders tetrahedra (hexahedra, wedges and
  // pyramids split), which its statistics count as cells.total.
  std::string cells = std::to_string(mesh.InputCells) + " input cells";
  const auto counts = stats.find("cells");
  if (counts != stats.end() && counts->is_object() && counts->contains("total") &&
    counts->at("total").is_number())
  {
    cells += " (" + std::to_string(counts->at("total").get<long long>()) + " tetrahedra rendered)";
  }
  std::string mode = "mapper " + opt.Mapper;
  if (opt.Mapper == "hybrid")
  {
    char threshold[32] = "auto";
    if (opt.Threshold >= VTK_DOUBLE_MAX)
    {
      std::snprintf(threshold, sizeof(threshold), "inf");
    }
    else if (opt.Threshold >= 0)
    {
      std::snprintf(threshold, sizeof(threshold), "%g", opt.Threshold);
    }
    mode = "mode " + opt.Mode +
      (Ranks() > 1 ? std::string(", threshold ") + threshold
                   : std::string(" (mode and threshold have no effect on one process)"));
  }
  const std::string samples = opt.Integration == "exact"
    ? std::string("exact integration, no")
    : (opt.Samples > 0 ? std::to_string(opt.Samples) : std::string("auto"));
  std::printf("hybrid-render: %s, %s, %d x %d, %s samples per ray, tf %s, camera %s, %d %s, %s\n",
    mesh.Name.c_str(),
    cells.c_str(),
    opt.Width,
    opt.Height,
    samples.c_str(),
    opt.TransferFunctionName().c_str(),
    opt.CameraName().c_str(),
    Ranks(),
    Ranks() > 1 ? "ranks" : "rank",
    mode.c_str());
  std::printf("load (apart from the frame): %.4f s", mesh.LoadSeconds);
  if (Ranks() > 1)
  {
    std::printf(", split among ranks: %.4f s", mesh.DistributeSeconds);
  }
  std::printf("\n");
  if (opt.Mapper == "hybrid")
  {
    std::printf("%s", scene.Hybrid->GetLastFrameStatisticsTable());
    if (Ranks() > 1)
    {
      std::printf(
        "per rank (the paper's Table 3):\n%s", scene.Hybrid->GetLastParallelStatisticsTable());
    }
  }
  else
  {
    std::printf("mapper %s: frame = window render below\n", opt.Mapper.c_str());
  }
  if (opt.Mapper == "hybrid")
  {
    std::printf("render (wall, the mapper's RenderImage, no OpenGL): %.4f s\n", renderSeconds);
  }
  else
  {
    std::printf("window render (wall, incl. OpenGL): %.4f s\n", renderSeconds);
  }
}

/// The frame's statistics with hybrid-render's members added, to opt.Stats.
void WriteStatistics(const RenderOptions& opt,
  const LoadedMesh& mesh,
  const Scene& scene,
  JSON stats,
  double renderSeconds)
{
  stats["load_seconds"] = mesh.LoadSeconds;
  stats["distribute_seconds"] = mesh.DistributeSeconds;
  stats["render_window_seconds"] = renderSeconds;
  stats["mapper"] = opt.Mapper;
  stats["dataset"] = opt.Dataset.empty() ? "file" : "enzo";
  stats["input_cells"] = mesh.InputCells;
  stats["transfer_function"] = opt.ColorMapFile.empty() ? opt.OpacityPreset : "colormap";
  stats["camera"] = opt.CameraName();
  stats["unit_distance"] = scene.UnitDistance;
  std::ofstream out(opt.Stats);
  out << stats.dump(2) << "\n";
  if (!out)
  {
    throw CLIError("could not write '" + opt.Stats + "'", 1);
  }
}

void Run(const RenderOptions& opt)
{
  if (Ranks() > 1 && opt.Mapper != "hybrid")
  {
    throw CLIError("--mapper " + opt.Mapper + " renders on one process only", 2);
  }
  if (Rank() == 0)
  {
    // Before the work: a missing folder would fail only at the end (as "out of disk space").
    if (!opt.Output.empty())
    {
      hvr::CheckWritable("--output", opt.Output);
    }
    if (!opt.Stats.empty())
    {
      hvr::CheckWritable("--stats", opt.Stats);
    }
    if (!opt.FloatImage.empty())
    {
      hvr::CheckWritable("--float-image", opt.FloatImage);
    }
  }
  LoadedMesh mesh;
  LoadMesh(opt, mesh);
  Scene scene;
  BuildScene(opt, mesh, scene);
  const double renderSeconds = RenderFrames(opt, scene);
  JSON frameStats = FrameStatistics(opt, scene);
  if (Rank() == 0)
  {
    if (!opt.Output.empty())
    {
      WriteImage(opt, scene);
    }
    if (!opt.FloatImage.empty())
    {
      WriteFloatImage(opt, scene);
    }
    PrintSummary(opt, mesh, scene, frameStats, renderSeconds);
  }
  if (!opt.Study.empty()) // collective; after the timed frame's outputs
  {
    const JSON rows = hvr::RunAccuracyStudy(
      [&scene]() { scene.Render(); }, scene.Hybrid, opt.Study, opt.TargetError, opt.Frames);
    if (Rank() == 0)
    {
      std::printf("%s", hvr::AccuracyStudyTable(rows, opt.TargetError).c_str());
    }
    frameStats["accuracy_study"] = rows;
  }
  if (Rank() == 0 && !opt.Stats.empty())
  {
    WriteStatistics(opt, mesh, scene, frameStats, renderSeconds);
  }
}
} // namespace

int main(int argc, char* argv[])
{
  vtkSmartPointer<vtkMultiProcessController> controller = InitializeController(&argc, &argv);
  try
  {
    const RenderOptions opt = hvr::ParseOptions(std::vector<std::string>(argv + 1, argv + argc));
    if (opt.Help)
    {
      if (Rank() == 0)
      {
        std::cout << hvr::Usage();
      }
    }
    else
    {
      Run(opt);
    }
  }
  catch (const CLIError& e)
  {
    Fail(e.what(), e.Code);
  }
  controller->Finalize();
  return 0;
}
