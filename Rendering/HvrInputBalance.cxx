#include "HvrInputBalance.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridBase.h"

#if HVR_HAVE_REDISTRIBUTE
#include "vtkRedistributeDataSetFilter.h"
#endif

#include <algorithm>
#include <chrono>
#include <memory>

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* ModeName(HvrRedistribute mode)
{
  switch (mode)
  {
    case HvrRedistribute::WhenUnbalanced:
      return "when unbalanced";
    case HvrRedistribute::Always:
      return "always";
    default:
      return "never";
  }
}

/// Most cells on a rank over the mean (1 when there are none). Collective.
double CellImbalance(vtkMultiProcessController* controller, long long cells)
{
  double mine = static_cast<double>(cells), most = 0, all = 0;
  controller->AllReduce(&mine, &most, 1, vtkCommunicator::MAX_OP);
  controller->AllReduce(&mine, &all, 1, vtkCommunicator::SUM_OP);
  const double mean = all / controller->GetNumberOfProcesses();
  return mean > 0 ? most / mean : 1.0;
}

#if HVR_HAVE_REDISTRIBUTE
/// This rank's share of every rank's piece, moved by VTK's filter. Collective.
vtkSmartPointer<vtkUnstructuredGrid> Redistribute(vtkUnstructuredGridBase* input,
  vtkMultiProcessController* controller)
{
  vtkNew<vtkRedistributeDataSetFilter> filter;
  filter->SetController(controller);
  filter->SetBoundaryModeToAssignToOneRegion(); // no cell on two ranks: no overlap
  filter->GenerateGlobalCellIdsOff();
  // The filter cuts its k-d tree into a power of two of regions of equal cell counts. With a
  // power of two of ranks, one region each. Else its own assignment keeps sub-trees whole
  // (on 3 ranks: 1/4, 1/4 and 1/2 of the cells, measured), so cut 16 regions per rank or more
  // and deal them in contiguous runs of the k-d order, which differ by one region at most.
  const int ranks = controller->GetNumberOfProcesses();
  int regions = 1;
  while (regions < ranks)
  {
    regions *= 2;
  }
  if (regions != ranks)
  {
    while (regions < 16 * ranks)
    {
      regions *= 2;
    }
    filter->SetAssigner(std::make_shared<diy::ContiguousAssigner>(ranks, regions));
  }
  filter->SetNumberOfPartitions(regions);
  vtkNew<vtkUnstructuredGrid> empty;
  filter->SetInputData(input ? static_cast<vtkDataObject*>(input) : empty.Get());
  filter->Update();
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkUnstructuredGrid* result = vtkUnstructuredGrid::SafeDownCast(filter->GetOutputDataObject(0));
  if (result)
  {
    out->ShallowCopy(result);
  }
  return out;
}
#endif
} // namespace

HvrInputBalance::HvrInputBalance() = default;
HvrInputBalance::~HvrInputBalance() = default;

vtkUnstructuredGridBase* HvrInputBalance::Piece(vtkObject* owner,
  vtkUnstructuredGridBase* input,
  vtkMultiProcessController* controller,
  HvrRedistribute mode,
  double threshold,
  HvrBalanceReport& report)
{
  const long long cells = input ? static_cast<long long>(input->GetNumberOfCells()) : 0;
  report = HvrBalanceReport();
  report.Mode = ModeName(mode);
  report.Threshold = threshold;
  report.CellsBefore = report.CellsAfter = cells;
  if (!controller || controller->GetNumberOfProcesses() < 2)
  {
    return input; // one process: nothing to balance
  }
  // Did anything that decides the pieces change on some rank?
  const bool same = this->Known && input == this->Input &&
    (input ? input->GetMTime() : 0) == this->InputTime && mode == this->Mode &&
    threshold == this->Threshold;
  double changed = same ? 0.0 : 1.0, anyChanged = 0;
  controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
  if (anyChanged == 0)
  {
    report = this->Last;
    report.RanThisFrame = false;
    report.Seconds = 0;
    return this->Redistributed ? this->Redistributed.Get() : input;
  }
  this->Known = true;
  this->Input = input;
  this->InputTime = input ? input->GetMTime() : 0;
  this->Mode = mode;
  this->Threshold = threshold;
  this->Redistributed = nullptr;
  report.ImbalanceBefore = report.ImbalanceAfter = CellImbalance(controller, cells);
  const bool wanted = mode == HvrRedistribute::Always ||
    (mode == HvrRedistribute::WhenUnbalanced && report.ImbalanceBefore > threshold);
#if HVR_HAVE_REDISTRIBUTE
  if (wanted)
  {
    const double t0 = Now();
    this->Redistributed = Redistribute(input, controller);
    report.Seconds = Now() - t0;
    report.Redistributed = report.RanThisFrame = true;
    report.CellsAfter = static_cast<long long>(this->Redistributed->GetNumberOfCells());
    report.ImbalanceAfter = CellImbalance(controller, report.CellsAfter);
  }
#else
  report.Available = false;
  if (wanted && controller->GetLocalProcessId() == 0)
  {
    vtkWarningWithObjectMacro(owner,
      "The pieces are unbalanced (most cells on a rank / mean "
        << report.ImbalanceBefore
        << ") but this VTK has no vtkRedistributeDataSetFilter (VTK::FiltersParallelDIY2): "
           "rendering them as they are.");
  }
#endif
  (void)owner;
  this->Last = report;
  return this->Redistributed ? this->Redistributed.Get() : input;
}
