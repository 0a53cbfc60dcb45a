// mpiexec -n N HybridVolumeParallelClippingRangeTest [-T DIR]: ranks whose clipping ranges
// differ still render one picture. Each rank's camera gets another slab of the mesh's depth
// as its clipping range (ranks may set their ranges themselves, e.g. ResetCameraClippingRange
// on their own piece; here each range cuts through the mesh), so the ranks' projections map
// different depth ranges to [-1, 1]. The mapper reduces the ranges and every rank rewrites
// its projection's depth mapping with their union, so all ranks clip, cull and sample at the
// same depths. Expected: the picture collected on rank 0 equals the whole mesh rendered on
// one process with the union as its clipping range, within 1/255 (measured 1/255, the same
// as with equal ranges on all ranks: the partial composites of a ray split where the pieces
// meet round differently, see CheckMPI.cmake's 2/255); and the ranks' ranges did differ.
// Without the joining each rank clips its piece to its own slab (measured: 122/255 off).
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkMPIController.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <vector>

namespace
{
constexpr int W = 96, H = 72;

struct Scene
{
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkHybridUnstructuredVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;

  Scene(vtkUnstructuredGrid* grid, const double range[2], vtkMultiProcessController* controller)
  {
    this->Color->AddRGBPoint(range[0], 0.1, 0.2, 1.0);
    this->Color->AddRGBPoint(0.5 * (range[0] + range[1]), 1.0, 0.3, 0.2);
    this->Color->AddRGBPoint(range[1], 1.0, 1.0, 0.3);
    this->Opacity->AddPoint(range[0], 0.02);
    this->Opacity->AddPoint(range[1], 0.9);
    this->Property->SetColor(this->Color);
    this->Property->SetScalarOpacity(this->Opacity);
    this->Property->SetScalarOpacityUnitDistance(0.1);
    this->Mapper->SetInputData(grid);
    this->Mapper->SetController(controller);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
    this->Renderer->SetBackground(0.1, 0.12, 0.2);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetMultiSamples(0);
    this->Window->SetSize(W, H);
    this->Window->AddRenderer(this->Renderer);
  }
};
} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> mpi;
  mpi->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(mpi);
  const int rank = mpi->GetLocalProcessId(), ranks = mpi->GetNumberOfProcesses();
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;

  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(20000);
  src->UpdatePiece(rank, ranks, 0);
  vtkNew<vtkUnstructuredGrid> piece;
  piece->ShallowCopy(src->GetOutput());
  // The scalar range and the bounds of the whole mesh, as minima of (lo, -hi).
  double local[8] = { 1e300, 1e300, 1e300, 1e300, 1e300, 1e300, 1e300, 1e300 };
  if (piece->GetNumberOfPoints() > 0)
  {
    double b[6], r[2];
    piece->GetBounds(b);
    piece->GetPointData()->GetScalars()->GetRange(r);
    for (int k = 0; k < 3; ++k)
    {
      local[2 * k] = b[2 * k];
      local[2 * k + 1] = -b[2 * k + 1];
    }
    local[6] = r[0];
    local[7] = -r[1];
  }
  double global[8];
  mpi->AllReduce(local, global, 8, vtkCommunicator::MIN_OP);
  double bounds[6];
  for (int k = 0; k < 3; ++k)
  {
    bounds[2 * k] = global[2 * k];
    bounds[2 * k + 1] = -global[2 * k + 1];
  }
  const double range[2] = { global[6], -global[7] };

  Scene scene(piece, range, mpi);
  scene.Mapper->UpdateGlobalBounds();
  vtkCamera* cam = scene.Renderer->GetActiveCamera();
  scene.Renderer->ResetCamera(bounds); // the same camera on every rank
  cam->Azimuth(30);
  cam->Elevation(20);
  cam->Dolly(1.2);
  // This rank's own clipping range: its share of the whole mesh's depth (rank r of N gets
  // the r-th of N slabs), so that each rank's range cuts through the mesh and the ranks'
  // ranges differ; their union covers it all.
  double dmin = 1e300, dmax = -1e300;
  for (int c = 0; c < 8; ++c)
  {
    const double corner[3] = {
      bounds[c & 1], bounds[2 + ((c >> 1) & 1)], bounds[4 + ((c >> 2) & 1)]
    };
    double d = 0;
    for (int i = 0; i < 3; ++i)
    {
      d += (corner[i] - cam->GetPosition()[i]) * cam->GetDirectionOfProjection()[i];
    }
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const double lo = 0.9 * dmin, hi = 1.1 * dmax;
  cam->SetClippingRange(lo + (hi - lo) * rank / ranks, lo + (hi - lo) * (rank + 1) / ranks);
  double clip[2];
  cam->GetClippingRange(clip);
  const double mine[4] = { clip[0], -clip[0], clip[1], -clip[1] };
  double all[4];
  mpi->AllReduce(mine, all, 4, vtkCommunicator::MIN_OP);
  const double unionRange[2] = { all[0], -all[3] };
  scene.Window->Render();
  std::vector<unsigned char> parallel;
  int pw = 0, ph = 0;
  if (rank == 0)
  {
    parallel = hvrtest::GrabRGB(scene.Window, pw, ph);
  }

  int ok = 1;
  if (rank == 0)
  {
    check(ranks > 1 && (all[0] != -all[1] || all[2] != -all[3]),
      "the ranks' clipping ranges differ (near " + std::to_string(all[0]) + " .. " +
        std::to_string(-all[1]) + ", far " + std::to_string(all[2]) + " .. " +
        std::to_string(-all[3]) + ")");
    // The whole mesh on one process, the union as its clipping range.
    vtkNew<vtkEnzoLikeSource> whole;
    whole->SetNumberOfCells(20000);
    whole->Update();
    Scene serial(whole->GetOutput(), range, nullptr);
    serial.Renderer->GetActiveCamera()->DeepCopy(cam);
    serial.Renderer->GetActiveCamera()->SetClippingRange(unionRange[0], unionRange[1]);
    serial.Window->Render();
    int sw = 0, sh = 0;
    const std::vector<unsigned char> reference = hvrtest::GrabRGB(serial.Window, sw, sh);
    int worst = -1;
    long long lit = 0;
    if (sw == pw && sh == ph && reference.size() == parallel.size())
    {
      worst = 0;
      for (size_t i = 0; i < reference.size(); ++i)
      {
        worst = std::max(worst, std::abs(int(reference[i]) - int(parallel[i])));
        lit += reference[i] > 60;
      }
    }
    hvrtest::WritePNG(scene.Window, args.Temporary + "/TestParallelClippingRange.png");
    check(worst >= 0 && worst <= 1 && lit > 0,
      std::to_string(ranks) +
        " ranks with their own clipping ranges give the picture of one "
        "process with their union: max channel difference " +
        std::to_string(worst) + "/255 (tolerance 1)");
    ok = check.Result() == 0 ? 1 : 0;
    std::cout << (ok ? "TestParallelClippingRange: ok" : "TestParallelClippingRange: failed")
              << std::endl;
  }
  mpi->Broadcast(&ok, 1, 0);
  mpi->Finalize();
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
