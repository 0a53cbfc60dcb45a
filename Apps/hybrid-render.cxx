// hybrid-render: renders an unstructured mesh (generated or read from a file) with
// vtkHybridUnstructuredVolumeMapper to a PNG and prints the per-phase timing table.
// Run with --help for the flags.
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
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

#include "HvrColorMap.h"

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
Output:
  --output FILE.png  --stats FILE.json  --frames N (render N frames, report the last; default 1)
Comparison (benchmarks):
  --mapper hybrid|bunyk|projected-tetra   render with this mapper instead (default hybrid): VTK's
                                          vtkUnstructuredGridVolumeRayCastMapper (Bunyk, linear
                                          ray integrator) or vtkProjectedTetrahedraMapper
)";

[[noreturn]] void Fail(const std::string& msg, int code = 2)
{
  std::cerr << "hybrid-render: " << msg << "\n";
  std::exit(code);
}

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
    .count();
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

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
} // namespace

int main(int argc, char* argv[])
{
  std::map<std::string, std::string> opt;
  const std::vector<std::string> valued = { "--dataset", "--cells", "--seed", "--input", "--array",
    "--tf", "--colormap", "--unit-distance", "--camera", "--camera-position", "--focal-point",
    "--view-up", "--view-angle", "--parallel-scale", "--size", "--samples", "--threads",
    "--termination", "--background", "--output", "--stats", "--frames", "--mapper" };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::cout << Usage;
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
  const int samples = has("--samples") ? static_cast<int>(ParseInt("--samples", opt["--samples"], 1, 1000000)) : 512;
  const int threads = has("--threads") ? static_cast<int>(ParseInt("--threads", opt["--threads"], 0, 1024)) : 0;
  const int frames = has("--frames") ? static_cast<int>(ParseInt("--frames", opt["--frames"], 1, 1000)) : 1;
  const double termination = has("--termination") ? ParseNumber("--termination", opt["--termination"]) : 0.999;
  if (termination <= 0 || termination > 1)
  {
    Fail("--termination must be in (0, 1]");
  }
  std::vector<double> background = { 0, 0, 0 };
  if (has("--background"))
  {
    background = ParseVector("--background", opt["--background"], 3);
  }

  // --- Load.
  const double tLoad = Now();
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
    src->Update();
    grid = src->GetOutput();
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
    datasetName = file;
  }
  const double loadSeconds = Now() - tLoad;

  // --- Scalars.
  const bool cellData = has("--cell-data");
  vtkDataArray* array = nullptr;
  if (has("--array"))
  {
    array = cellData ? grid->GetCellData()->GetArray(opt["--array"].c_str())
                     : grid->GetPointData()->GetArray(opt["--array"].c_str());
    if (!array)
    {
      Fail(std::string("no ") + (cellData ? "cell" : "point") + " array named '" +
          opt["--array"] + "'",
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
    Fail("array '" + std::string(array->GetName() ? array->GetName() : "") +
        "' has " + std::to_string(array->GetNumberOfComponents()) + " components; need 1",
      1);
  }
  double range[2];
  array->GetRange(range);

  // --- Transfer function.
  double bounds[6];
  grid->GetBounds(bounds);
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
    used->SetScalarMode(cellData ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
                                 : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    used->SelectScalarArray(opt["--array"].c_str());
  }
  else
  {
    used->SetScalarMode(cellData ? VTK_SCALAR_MODE_USE_CELL_DATA : VTK_SCALAR_MODE_USE_POINT_DATA);
  }
  mapper->SetSamplesPerRay(samples);
  mapper->SetNumberOfThreads(threads);
  mapper->SetEarlyRayTerminationOpacity(termination);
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
  renderer->ResetCameraClippingRange();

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
    std::snprintf(buf, sizeof(buf), "{\n  \"total_seconds\": %.9g,\n  \"image\": [%d, %d]\n}\n",
      0.0, width, height);
    statsJSON = buf;
  }

  if (has("--output"))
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

  std::printf("hybrid-render: %s, %lld cells, %d x %d, %d samples per ray, tf %s, camera %s\n",
    datasetName.c_str(), static_cast<long long>(grid->GetNumberOfCells()), width, height, samples,
    tfName.c_str(), cameraName.c_str());
  std::printf("load (apart from the frame): %.4f s\n", loadSeconds);
  if (mapperName == "hybrid")
  {
    std::printf("%s", mapper->GetLastFrameStatisticsTable());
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
    std::snprintf(extra, sizeof(extra),
      ",\n  \"load_seconds\": %.9g,\n  \"render_window_seconds\": %.9g,\n  \"mapper\": \"%s\",\n  \"dataset\": \"%s\",\n"
      "  \"input_cells\": %lld,\n  \"transfer_function\": \"%s\",\n  \"camera\": \"%s\",\n"
      "  \"unit_distance\": %.9g\n",
      loadSeconds, renderSeconds, mapperName.c_str(), has("--dataset") ? "enzo" : "file",
      static_cast<long long>(grid->GetNumberOfCells()), has("--colormap") ? "colormap" : tfName.c_str(),
      cameraName.c_str(), unit);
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
  return 0;
}
