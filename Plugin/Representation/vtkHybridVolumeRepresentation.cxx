#include "vtkHybridVolumeRepresentation.h"

#include "vtkAppendFilter.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkFloatArray.h"
#include "vtkHybridUnstructuredVolumeMapper.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOutlineSource.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <vector>

vtkStandardNewMacro(vtkHybridVolumeRepresentation);

namespace
{
// One unstructured grid of this rank's piece: the grid itself, or the dataset leaves of a
// composite input appended (points not merged: leaves of one piece keep their own points).
vtkSmartPointer<vtkUnstructuredGrid> LocalGrid(vtkDataObject* input, int& skipped)
{
  skipped = 0;
  if (auto ug = vtkUnstructuredGrid::SafeDownCast(input))
  {
    vtkNew<vtkUnstructuredGrid> copy;
    copy->ShallowCopy(ug);
    return copy;
  }
  std::vector<vtkDataSet*> leaves;
  if (auto cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
      if (ds && ds->GetNumberOfCells() > 0)
      {
        leaves.push_back(ds);
      }
      else if (!ds && it->GetCurrentDataObject())
      {
        ++skipped;
      }
    }
  }
  else if (auto ds = vtkDataSet::SafeDownCast(input))
  {
    leaves.push_back(ds); // e.g. a vtkUnstructuredGridBase that is not a vtkUnstructuredGrid
  }
  vtkNew<vtkUnstructuredGrid> out;
  if (leaves.size() == 1 && vtkUnstructuredGrid::SafeDownCast(leaves[0]))
  {
    out->ShallowCopy(leaves[0]);
  }
  else if (!leaves.empty())
  {
    vtkNew<vtkAppendFilter> append;
    append->MergePointsOff();
    for (vtkDataSet* ds : leaves)
    {
      append->AddInputData(ds);
    }
    append->Update();
    out->ShallowCopy(append->GetOutput());
  }
  return out;
}
}

vtkHybridVolumeRepresentation::vtkHybridVolumeRepresentation()
{
  this->Mapper->SetImageCollection(vtkHybridUnstructuredVolumeMapper::COLLECT_NONE);
  this->StillSamplesPerRay = this->Mapper->GetSamplesPerRay();
  this->LocalGrid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  this->Actor->SetMapper(this->Mapper);
  this->Actor->SetEnableLOD(0);
  // ParaView's progress handler listens to the representation (vtkSIProxy registers every
  // proxy's VTK object with vtkPVProgressHandler::RegisterProgressEvent), not to its mapper.
  this->MapperProgressTag = this->Mapper->AddObserver(
    vtkCommand::ProgressEvent, this, &vtkHybridVolumeRepresentation::OnMapperProgress);
}

vtkHybridVolumeRepresentation::~vtkHybridVolumeRepresentation()
{
  this->Mapper->RemoveObserver(this->MapperProgressTag);
}

void vtkHybridVolumeRepresentation::OnMapperProgress(vtkObject*, unsigned long, void* callData)
{
  // The render's progress as the representation's, under a name of its own (the handler
  // shows the progress text, else the class name). SetProgressText does not modify the
  // algorithm, so this does not make the representation execute again.
  this->SetProgressText("Hybrid Volume render");
  this->UpdateProgress(*static_cast<double*>(callData));
  this->SetProgressText(nullptr);
}

int vtkHybridVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGridBase");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkHybridVolumeRepresentation::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  this->DataSize = 0;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    int skipped = 0;
    grid = ::LocalGrid(vtkDataObject::GetData(inputVector[0], 0), skipped);
    if (skipped > 0)
    {
      vtkWarningMacro(
        "Hybrid Volume renders datasets only; skipped " << skipped << " non-dataset blocks.");
    }
  }
  if (!grid)
  {
    grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  }
  this->LocalGrid = grid;
  if (grid->GetNumberOfCells() > 0)
  {
    grid->GetBounds(this->DataBounds);
    this->DataSize = grid->GetActualMemorySize();
    this->OutlineSource->SetBounds(this->DataBounds);
  }
  else
  {
    // An empty piece still takes part in every collective render.
    this->OutlineSource->SetBounds(0, 0, 0, 0, 0, 0);
  }
  this->OutlineSource->Update();
  this->WarnedNoArray = false;
  this->WarnedMissingArray = false;
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

int vtkHybridVolumeRepresentation::ProcessViewRequest(vtkInformationRequestKey* request_type,
  vtkInformation* inInfo,
  vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    // The view only gets the outline (and the true size for its LOD and remote-rendering
    // decisions); the cells stay where the reader put them.
    vtkPVRenderView::SetPiece(
      inInfo, this, this->OutlineSource->GetOutputDataObject(0), this->DataSize);
    outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    // The frame is collective: IceT must draw on every rank, also where this rank's piece
    // is empty or outside the view (its empty-image optimization would skip those ranks
    // and leave the others waiting in the mapper's collectives).
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    // This rank's bounds are its region for ordered compositing; other representations'
    // redistributable data is moved to match, ours never is.
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, this->DataBounds);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE_LOD())
  {
    vtkPVRenderView::SetPieceLOD(
      inInfo, this, this->OutlineSource->GetOutputDataObject(0), this->DataSize);
    vtkPVRenderView::SetRequiresDistributedRenderingLOD(inInfo, this, true);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    // Still or interactive is the mapper's decision, from the render window's desired
    // update rate (set by vtkPVRenderView's StillRender and InteractiveRender, LOD or not).
    this->UpdateMapperParameters();
    // Collective (every rendering rank gets this request): afterwards every rank reports the
    // whole mesh's bounds, so IceT and culling treat the prop alike on all ranks.
    this->Mapper->UpdateGlobalBounds();
    vtkHybridVolumeStatistics::SetLastRendered(this);
  }
  return 1;
}

void vtkHybridVolumeRepresentation::UpdateMapperParameters()
{
  vtkHybridUnstructuredVolumeMapper* mapper = this->Mapper;
  const char* arrayName = nullptr;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkInformation* info = this->GetInputArrayInformation(0);
  if (info && info->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    info->Has(vtkDataObject::FIELD_NAME()))
  {
    arrayName = info->Get(vtkDataObject::FIELD_NAME());
    association = info->Get(vtkDataObject::FIELD_ASSOCIATION());
  }
  const bool hasArray = arrayName && *arrayName;
  if (!hasArray && !this->WarnedNoArray && this->LocalGrid->GetNumberOfCells() > 0)
  {
    vtkWarningMacro("Hybrid Volume needs an array to color by (point or cell data); choose "
                    "one in the Coloring combo box. Nothing is drawn until then.");
    this->WarnedNoArray = true;
  }
  mapper->SelectScalarArray(hasArray ? arrayName : "");
  mapper->SetScalarMode(association == vtkDataObject::FIELD_ASSOCIATION_CELLS
      ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
      : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  // A vector array: the lookup table's vector mode and component (the coloring combo box's
  // Magnitude, X, Y, ...), as ParaView's Volume representation hands them to its mappers
  // (component 0 when the components are not independent).
  vtkColorTransferFunction* lut = this->Property->GetRGBTransferFunction(0);
  const bool independent = this->Property->GetIndependentComponents() != 0;
  const bool component =
    !independent || (lut && lut->GetVectorMode() == vtkScalarsToColors::COMPONENT);
  mapper->SetVectorMode(component ? vtkHybridUnstructuredVolumeMapper::COMPONENT
                                  : vtkHybridUnstructuredVolumeMapper::MAGNITUDE);
  mapper->SetVectorComponent(independent && lut ? lut->GetVectorComponent() : 0);
  // Opacity scales the opacity function: under the mapper's attenuation convention that is
  // the unit distance divided by it.
  this->Property->SetScalarOpacityUnitDistance(
    this->Opacity > 0 ? this->UnitDistance / this->Opacity : VTK_DOUBLE_MAX);
  this->WarnAboutIgnoredSettings();
  mapper->SetSamplesPerRay(this->AutomaticSamples
      ? vtkHybridUnstructuredVolumeMapper::AUTOMATIC_SAMPLES
      : this->StillSamplesPerRay);
  mapper->SetThreshold(this->AutomaticThreshold ? -1.0 : this->CellSizeThreshold);
  // vtkPVLODVolume skips a mapper whose input lacks the scalars, which on a rank whose piece
  // is empty (or lacks the array) would leave the other ranks waiting in the collective
  // frame: such a rank renders an empty grid that carries an empty array of that name.
  vtkUnstructuredGrid* toRender = this->LocalGrid;
  if (!hasArray)
  {
    // No colored array: an input without scalars, which vtkPVLODVolume skips on every rank
    // alike (the array selection is the same property everywhere), so nothing collective
    // starts. (Removing the mapper from the actor instead crashes vtkLODProp3D.)
    this->SetEmptyGridArray(nullptr, false);
    toRender = this->EmptyGrid;
  }
  else
  {
    const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
    vtkDataSetAttributes* attributes = cells
      ? static_cast<vtkDataSetAttributes*>(toRender->GetCellData())
      : static_cast<vtkDataSetAttributes*>(toRender->GetPointData());
    if (!attributes->GetArray(arrayName))
    {
      if (toRender->GetNumberOfCells() > 0 && !this->WarnedMissingArray)
      {
        vtkWarningMacro("This rank's piece has no " << (cells ? "cell" : "point") << " array '"
                                                    << arrayName << "': it is not drawn.");
        this->WarnedMissingArray = true;
      }
      this->SetEmptyGridArray(arrayName, cells);
      toRender = this->EmptyGrid;
    }
  }
  if (mapper->GetInput() != toRender)
  {
    mapper->SetInputDataObject(toRender);
  }
  this->Actor->SetEnableLOD(0);
}

void vtkHybridVolumeRepresentation::WarnAboutIgnoredSettings()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool root = !controller || controller->GetLocalProcessId() == 0;
  if (this->Specular > 0 && !this->WarnedSpecular && root)
  {
    vtkWarningMacro("Hybrid Volume does not shade: Lighting > Specular (and the other lighting "
                    "settings) have no effect on it.");
  }
  this->WarnedSpecular = this->Specular > 0;
  if (this->UseSeparateOpacityArray && !this->WarnedSeparateOpacity && root)
  {
    vtkWarningMacro("Hybrid Volume does not support a separate opacity array (Use Separate "
                    "Opacity Array is ignored): the opacity comes from the colored array "
                    "through its opacity function.");
  }
  this->WarnedSeparateOpacity = this->UseSeparateOpacityArray;
}

void vtkHybridVolumeRepresentation::SetOpacity(double opacity)
{
  // Render-time settings: no Modified(), which would re-execute the representation.
  this->Opacity = std::min(1.0, std::max(0.0, opacity));
}

void vtkHybridVolumeRepresentation::SetScalarOpacityUnitDistance(double distance)
{
  this->UnitDistance = distance;
  this->Superclass::SetScalarOpacityUnitDistance(distance);
}

void vtkHybridVolumeRepresentation::SetSpecular(double specular)
{
  this->Specular = specular;
}

void vtkHybridVolumeRepresentation::SetEmptyGridArray(const char* name, bool cells)
{
  // Rebuilt only when the wanted array changes: a modified input makes the mapper prepare it
  // again.
  const std::string key = name ? std::string(cells ? "c:" : "p:") + name : std::string();
  if (key == this->EmptyGridArray && this->EmptyGrid->GetNumberOfCells() == 0)
  {
    return;
  }
  this->EmptyGridArray = key;
  this->EmptyGrid->Initialize();
  if (name)
  {
    vtkNew<vtkFloatArray> empty;
    empty->SetName(name);
    (cells ? static_cast<vtkDataSetAttributes*>(this->EmptyGrid->GetCellData())
           : static_cast<vtkDataSetAttributes*>(this->EmptyGrid->GetPointData()))
      ->AddArray(empty);
  }
}

bool vtkHybridVolumeRepresentation::AddToView(vtkView* view)
{
  vtkPVRenderView* rview = vtkPVRenderView::SafeDownCast(view);
  if (rview)
  {
    rview->GetRenderer()->AddActor(this->Actor);
    return this->Superclass::AddToView(view);
  }
  return false;
}

bool vtkHybridVolumeRepresentation::RemoveFromView(vtkView* view)
{
  vtkPVRenderView* rview = vtkPVRenderView::SafeDownCast(view);
  if (rview)
  {
    rview->GetRenderer()->RemoveActor(this->Actor);
    return this->Superclass::RemoveFromView(view);
  }
  return false;
}

void vtkHybridVolumeRepresentation::SetMode(int mode)
{
  this->Mapper->SetMode(mode);
}

int vtkHybridVolumeRepresentation::GetMode()
{
  return this->Mapper->GetMode();
}

void vtkHybridVolumeRepresentation::SetRedistribute(int mode)
{
  this->Mapper->SetRedistribute(mode);
}

int vtkHybridVolumeRepresentation::GetRedistribute()
{
  return this->Mapper->GetRedistribute();
}

void vtkHybridVolumeRepresentation::SetIntegrationMode(int mode)
{
  this->Mapper->SetIntegrationMode(mode);
}

int vtkHybridVolumeRepresentation::GetIntegrationMode()
{
  return this->Mapper->GetIntegrationMode();
}

void vtkHybridVolumeRepresentation::SetSamplesPerRay(int samples)
{
  this->StillSamplesPerRay = std::max(1, samples);
}

int vtkHybridVolumeRepresentation::GetSamplesPerRay()
{
  return this->StillSamplesPerRay;
}

void vtkHybridVolumeRepresentation::SetTargetError(double inSteps)
{
  this->Mapper->SetTargetError(inSteps / 255.0);
}

double vtkHybridVolumeRepresentation::GetTargetError()
{
  return 255.0 * this->Mapper->GetTargetError();
}

void vtkHybridVolumeRepresentation::SetInteractiveSamplesPerRay(int samples)
{
  this->Mapper->SetInteractiveSamplesPerRay(samples);
}

int vtkHybridVolumeRepresentation::GetInteractiveSamplesPerRay()
{
  return this->Mapper->GetInteractiveSamplesPerRay();
}

void vtkHybridVolumeRepresentation::SetInteractiveImageReduction(bool reduce)
{
  this->Mapper->SetAutoAdjustSampleDistances(reduce);
}

bool vtkHybridVolumeRepresentation::GetInteractiveImageReduction()
{
  return this->Mapper->GetAutoAdjustSampleDistances();
}

void vtkHybridVolumeRepresentation::SetMaximumImageReduction(double distance)
{
  this->Mapper->SetMaximumImageSampleDistance(distance);
}

double vtkHybridVolumeRepresentation::GetMaximumImageReduction()
{
  return this->Mapper->GetMaximumImageSampleDistance();
}

void vtkHybridVolumeRepresentation::SetInteractiveFrameTime(double seconds)
{
  this->Mapper->SetInteractiveFrameTime(seconds);
}

double vtkHybridVolumeRepresentation::GetInteractiveFrameTime()
{
  return this->Mapper->GetInteractiveFrameTime();
}

void vtkHybridVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->Mapper->SetNumberOfThreads(threads);
}

int vtkHybridVolumeRepresentation::GetNumberOfThreads()
{
  return this->Mapper->GetNumberOfThreads();
}

void vtkHybridVolumeRepresentation::SetEarlyRayTerminationOpacity(double opacity)
{
  this->Mapper->SetEarlyRayTerminationOpacity(opacity);
}

void vtkHybridVolumeRepresentation::SetAutomaticThreshold(bool automatic)
{
  // Render-time settings: no Modified(), which would re-execute the representation.
  this->AutomaticThreshold = automatic;
}

void vtkHybridVolumeRepresentation::SetCellSizeThreshold(double threshold)
{
  this->CellSizeThreshold = std::max(0.0, threshold);
}

void vtkHybridVolumeRepresentation::SetLogStatistics(bool log)
{
  this->Mapper->SetLogStatistics(log);
}

bool vtkHybridVolumeRepresentation::GetLogStatistics()
{
  return this->Mapper->GetLogStatistics();
}

const char* vtkHybridVolumeRepresentation::GetLastFrameStatistics()
{
  return this->Mapper->GetLastFrameStatistics();
}

const char* vtkHybridVolumeRepresentation::GetLastFrameStatisticsTable()
{
  const char* table = this->Mapper->GetLastFrameStatisticsTable();
  const char* perRank = this->Mapper->GetLastParallelStatisticsTable();
  this->StatisticsTable = table ? table : "";
  // The per-rank table has a column on one process too, where it would repeat the phases.
  vtkMultiProcessController* controller = this->Mapper->GetController();
  if (perRank && *perRank && controller && controller->GetNumberOfProcesses() > 1)
  {
    this->StatisticsTable += "\n";
    this->StatisticsTable += perRank;
  }
  return this->StatisticsTable.c_str();
}

const char* vtkHybridVolumeRepresentation::GetLastFrameSummary()
{
  return this->Mapper->GetLastFrameSummary();
}

vtkHybridUnstructuredVolumeMapper* vtkHybridVolumeRepresentation::GetMapper()
{
  return this->Mapper;
}

void vtkHybridVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SamplesPerRay: " << this->StillSamplesPerRay << "\n";
  os << indent << "AutomaticSamples: " << this->AutomaticSamples << "\n";
  os << indent << "AutomaticThreshold: " << this->AutomaticThreshold << "\n";
  os << indent << "CellSizeThreshold: " << this->CellSizeThreshold << "\n";
  os << indent << "Opacity: " << this->Opacity << "\n";
  os << indent << "Specular: " << this->Specular << "\n";
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
