#include "HvrInputMesh.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkCellArray.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPoints.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridBase.h"

#include "HvrTetrahedralize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ArrayName(vtkDataArray* a)
{
  return a && a->GetName() ? a->GetName() : "(unnamed)";
}
} // namespace

hvr::TetMesh HvrInputMesh::Mesh() const
{
  return this->View;
}

bool HvrInputMesh::ScalarRange(double range[2]) const
{
  range[0] = this->Range[0];
  range[1] = this->Range[1];
  return this->Valid && this->HasRange;
}

bool HvrInputMesh::Changed(vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  int cellFlag,
  const HvrScalarSelection& selection,
  const double matrix[16]) const
{
  return !this->Built || this->Input != input || this->InputTime != input->GetMTime() ||
    this->ScalarArray != scalars || (scalars && this->ScalarTime != scalars->GetMTime()) ||
    this->CellFlag != cellFlag || !(this->Selection == selection) ||
    !std::equal(matrix, matrix + 16, this->Matrix);
}

void HvrInputMesh::Clear()
{
  this->View = hvr::TetMesh();
  for (auto& h : this->Held)
  {
    h = nullptr;
  }
  this->Points.clear();
  this->Points.shrink_to_fit();
  this->Tets.clear();
  this->Tets.shrink_to_fit();
  this->Scalars.clear();
  this->Scalars.shrink_to_fit();
  this->HasRange = false;
}

bool HvrInputMesh::Update(vtkAbstractVolumeMapper* mapper,
  vtkUnstructuredGridBase* input,
  const HvrScalarSelection& selection,
  vtkMatrix4x4* matrix)
{
  if (!input)
  {
    vtkErrorWithObjectMacro(mapper, "No input to render.");
  }
  int cellFlag = -1;
  vtkDataArray* scalars = input ? vtkAbstractMapper::GetScalars(input,
                                    mapper->GetScalarMode(),
                                    mapper->GetArrayAccessMode(),
                                    mapper->GetArrayId(),
                                    mapper->GetArrayName(),
                                    cellFlag)
                                : nullptr;
  return this->Update(mapper, input, scalars, cellFlag, selection, matrix, mapper->GetArrayName());
}

bool HvrInputMesh::Update(vtkObject* owner,
  vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  int cellFlag,
  const HvrScalarSelection& selection,
  vtkMatrix4x4* matrix,
  const char* arrayName)
{
  this->Seconds = 0;
  if (!input)
  {
    this->Clear();
    this->Built = false;
    this->Valid = false;
    return false;
  }
  double m[16];
  vtkMatrix4x4::DeepCopy(m, matrix);
  if (!this->Changed(input, scalars, cellFlag, selection, m))
  {
    return this->Valid;
  }
  const double t0 = Now();
  this->Built = true;
  this->Valid = false;
  this->Input = input;
  this->InputTime = input->GetMTime();
  this->ScalarArray = scalars;
  this->ScalarTime = scalars ? scalars->GetMTime() : 0;
  this->CellFlag = cellFlag;
  this->Selection = selection;
  std::copy(m, m + 16, this->Matrix);
  this->Clear();
  if (input->GetNumberOfCells() == 0)
  {
    this->Valid = true; // an empty piece (common on some ranks) is valid even without arrays
  }
  else if (!scalars)
  {
    vtkErrorWithObjectMacro(owner,
      "No scalars to render: the input has no "
        << (arrayName && *arrayName ? std::string("array '") + arrayName + "'"
                                    : std::string("active scalars"))
        << " in the requested point or cell data.");
  }
  else if (scalars->GetNumberOfComponents() != 1 && !selection.Vectors)
  {
    vtkErrorWithObjectMacro(owner,
      "Array '" << ArrayName(scalars) << "' has " << scalars->GetNumberOfComponents()
                << " components: choose what to render with SetVectorMode (MAGNITUDE, or "
                   "COMPONENT and SetVectorComponent); by default only one-component arrays "
                   "are rendered.");
  }
  else if (scalars->GetNumberOfComponents() != 1 && !selection.Magnitude &&
    (selection.Component < 0 || selection.Component >= scalars->GetNumberOfComponents()))
  {
    vtkErrorWithObjectMacro(owner,
      "Component " << selection.Component << " of array '" << ArrayName(scalars)
                   << "' was asked for; it has " << scalars->GetNumberOfComponents()
                   << " components (0 to " << scalars->GetNumberOfComponents() - 1 << ").");
  }
  else
  {
    this->CellScalars = cellFlag == 1;
    this->Build(owner, input, scalars, selection);
  }
  if (!this->Valid)
  {
    this->Clear();
  }
  this->Seconds = Now() - t0;
  return this->Valid;
}

namespace
{
using SplitCounts = HvrInputMesh::SplitCounts;

// The rendered value of every tuple of `scalars`: the value of a one-component array, else
// the magnitude (in double) or the selected component.
std::vector<float> SelectedValues(vtkDataArray* scalars,
  vtkIdType tuples,
  const HvrScalarSelection& selection)
{
  std::vector<float> values(static_cast<size_t>(tuples));
  const int ncomp = scalars->GetNumberOfComponents();
  if (ncomp > 1 && selection.Magnitude)
  {
    for (vtkIdType i = 0; i < tuples; ++i)
    {
      double sum = 0;
      for (int c = 0; c < ncomp; ++c)
      {
        const double v = scalars->GetComponent(i, c);
        sum += v * v;
      }
      values[i] = static_cast<float>(std::sqrt(sum));
    }
  }
  else
  {
    const int component = ncomp > 1 ? selection.Component : 0;
    for (vtkIdType i = 0; i < tuples; ++i)
    {
      values[i] = static_cast<float>(scalars->GetComponent(i, component));
    }
  }
  return values;
}

// Splits every 3D cell into tetrahedra (appended to tets), counting what it cannot use; with
// cell scalars, appends each cell's scalar once per tetrahedron it made.
// Cells a piece holds for its neighbours (vtkGhostType): every other piece draws them too.
constexpr unsigned char GhostCellFlags =
  vtkDataSetAttributes::DUPLICATECELL | vtkDataSetAttributes::HIDDENCELL;

/// The input's cell ghost flags (one per cell), or nullptr if it has none that hide a cell.
const unsigned char* GhostFlags(vtkUnstructuredGridBase* input)
{
  vtkUnsignedCharArray* g = input->GetCellGhostArray();
  if (!g || g->GetNumberOfValues() != input->GetNumberOfCells() || g->GetNumberOfComponents() != 1)
  {
    return nullptr;
  }
  const unsigned char* v = g->GetPointer(0);
  const vtkIdType n = g->GetNumberOfValues();
  return std::any_of(v, v + n, [](unsigned char f) { return (f & GhostCellFlags) != 0; }) ? v
                                                                                          : nullptr;
}

void SplitCells(vtkUnstructuredGridBase* input,
  const float* cellScalars,
  hvr::Tetrahedralizer& split,
  std::vector<int64_t>& tets,
  std::vector<float>& tetScalars,
  SplitCounts& counts)
{
  const vtkIdType npts = input->GetNumberOfPoints();
  const vtkIdType ncells = input->GetNumberOfCells();
  tets.reserve(4 * static_cast<size_t>(ncells));
  vtkNew<vtkIdList> ids;
  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(input);
  int64_t corner[8];
  const unsigned char* ghost = GhostFlags(input);
  for (vtkIdType c = 0; c < ncells; ++c)
  {
    if (ghost && (ghost[c] & GhostCellFlags))
    {
      continue; // another piece's cell (ParaView's ghost cells): drawn by its owner
    }
    const int type = ug ? ug->GetCellType(c) : input->GetCellType(c);
    vtkIdType n;
    const vtkIdType* pts;
    if (ug)
    {
      ug->GetCellPoints(c, n, pts);
    }
    else
    {
      input->GetCellPoints(c, ids);
      n = ids->GetNumberOfIds();
      pts = ids->GetPointer(0);
    }
    const int need = hvr::CornerCount(type);
    if (need == 0)
    {
      if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) < 3)
      {
        ++counts.LowDim;
      }
      else
      {
        ++counts.Unsupported;
        counts.FirstUnsupported = counts.FirstUnsupported < 0 ? type : counts.FirstUnsupported;
      }
      continue;
    }
    if (n != need)
    {
      ++counts.Malformed;
      continue;
    }
    bool ok = true;
    for (int i = 0; i < need; ++i)
    {
      corner[i] = pts[i];
      ok = ok && pts[i] >= 0 && pts[i] < npts;
    }
    if (!ok)
    {
      ++counts.BadIds;
      continue;
    }
    const int made = split.Split(type, corner, tets);
    if (cellScalars)
    {
      tetScalars.insert(tetScalars.end(), made, cellScalars[c]);
    }
  }
}

void WarnAboutSkippedCells(vtkObject* owner, const SplitCounts& counts)
{
  if (counts.LowDim)
  {
    vtkWarningWithObjectMacro(
      owner, "Ignored " << counts.LowDim << " cells of dimension lower than 3.");
  }
  if (counts.Unsupported)
  {
    vtkWarningWithObjectMacro(owner,
      "Skipped " << counts.Unsupported << " 3D cells of unsupported types (first: "
                 << vtkCellTypes::GetClassNameFromTypeId(counts.FirstUnsupported)
                 << "); supported are tetra, hexahedron, voxel, wedge, pyramid.");
  }
  if (counts.BadIds || counts.Malformed)
  {
    vtkWarningWithObjectMacro(owner,
      "Skipped " << counts.BadIds << " cells with point ids out of range and " << counts.Malformed
                 << " cells with a wrong number of points.");
  }
}
} // namespace

void HvrInputMesh::Build(vtkObject* owner,
  vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  const HvrScalarSelection& selection)
{
  const vtkIdType npts = input->GetNumberOfPoints();
  const vtkIdType ncells = input->GetNumberOfCells();
  if (scalars->GetNumberOfTuples() < (this->CellScalars ? ncells : npts))
  {
    vtkErrorWithObjectMacro(owner,
      "Scalar array '" << ArrayName(scalars) << "' has fewer tuples than the input has "
                       << (this->CellScalars ? "cells." : "points."));
    return;
  }
  SplitCounts counts;
  if (!this->ReadInPlace(input, scalars, selection))
  {
    this->Copy(input, scalars, selection, counts);
  }
  this->ComputeRange();
  WarnAboutSkippedCells(owner, counts);
  this->Valid = true;
}

void HvrInputMesh::Copy(vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  const HvrScalarSelection& selection,
  SplitCounts& counts)
{
  const vtkIdType npts = input->GetNumberOfPoints();
  const vtkIdType ncells = input->GetNumberOfCells();
  this->Points.resize(3 * static_cast<size_t>(npts));
  for (vtkIdType i = 0; i < npts; ++i)
  {
    input->GetPoint(i, &this->Points[3 * i]);
  }
  std::vector<float> cellValues;
  if (this->CellScalars)
  {
    cellValues = SelectedValues(scalars, ncells, selection);
  }
  else
  {
    this->Scalars = SelectedValues(scalars, npts, selection);
  }
  hvr::Tetrahedralizer split(
    this->Points.data(), npts, this->CellScalars ? nullptr : this->Scalars.data());
  SplitCells(input,
    this->CellScalars ? cellValues.data() : nullptr,
    split,
    this->Tets,
    this->Scalars,
    counts);
  this->Points.insert(this->Points.end(), split.ExtraPoints.begin(), split.ExtraPoints.end());
  if (!this->CellScalars)
  {
    this->Scalars.insert(this->Scalars.end(), split.ExtraScalars.begin(), split.ExtraScalars.end());
  }
  this->MovePoints();
  this->View = hvr::MakeTetMesh(this->Points, this->Tets, this->Scalars, this->CellScalars);
}

void HvrInputMesh::MovePoints()
{
  // Data -> world coordinates.
  static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  if (std::equal(this->Matrix, this->Matrix + 16, identity))
  {
    return;
  }
  const size_t n = this->Points.size() / 3;
  for (size_t i = 0; i < n; ++i)
  {
    double p[4] = { this->Points[3 * i], this->Points[3 * i + 1], this->Points[3 * i + 2], 1.0 };
    vtkMatrix4x4::MultiplyPoint(this->Matrix, p, p);
    const double w = p[3] != 0 ? p[3] : 1.0;
    for (int k = 0; k < 3; ++k)
    {
      this->Points[3 * i + k] = p[k] / w;
    }
  }
}

void HvrInputMesh::ComputeRange()
{
  // Finite scalar range for the transfer-function tables.
  const hvr::TetMesh& m = this->View;
  const int64_t n = m.CellScalars ? m.NumberOfTets : m.NumberOfPoints;
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  for (int64_t i = 0; i < n; ++i)
  {
    const float v = m.Scalars[i];
    if (std::isfinite(v))
    {
      lo = std::min<double>(lo, v);
      hi = std::max<double>(hi, v);
    }
  }
  this->HasRange = lo <= hi;
  this->Range[0] = this->HasRange ? lo : 0.0;
  this->Range[1] = this->HasRange ? hi : 1.0;
}

bool HvrInputMesh::ReadInPlace(vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  const HvrScalarSelection& selection)
{
  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(input);
  if (!ug || !ug->GetCells() || !ug->GetCellTypesArray() || !ug->GetPoints() || GhostFlags(input))
  {
    return false; // (ghost cells: the copy leaves them out)
  }
  const vtkIdType ncells = ug->GetNumberOfCells();
  vtkUnsignedCharArray* types = ug->GetCellTypesArray();
  const unsigned char* t = types->GetPointer(0);
  if (types->GetNumberOfValues() != ncells ||
    !std::all_of(t, t + ncells, [](unsigned char c) { return c == VTK_TETRA; }))
  {
    return false;
  }
  vtkCellArray* cells = ug->GetCells();
  vtkDataArray* conn = cells->GetConnectivityArray();
  if (conn->GetNumberOfValues() != 4 * ncells)
  {
    return false;
  }
  hvr::TetMesh& m = this->View;
  m = hvr::TetMesh();
  if (auto* c64 = vtkTypeInt64Array::FastDownCast(conn))
  {
    m.Tets = reinterpret_cast<const int64_t*>(c64->GetPointer(0));
  }
  else if (auto* c32 = vtkTypeInt32Array::FastDownCast(conn))
  {
    m.Tets32 = reinterpret_cast<const int32_t*>(c32->GetPointer(0));
  }
  else
  {
    return false;
  }
  m.NumberOfTets = ncells;
  this->Held[0] = conn;
  // Points: in place unless the volume's matrix moves them.
  vtkDataArray* pts = ug->GetPoints()->GetData();
  static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  const bool moved = !std::equal(this->Matrix, this->Matrix + 16, identity);
  m.NumberOfPoints = ug->GetNumberOfPoints();
  if (!moved && vtkDoubleArray::FastDownCast(pts) && pts->GetNumberOfComponents() == 3)
  {
    m.Points = vtkDoubleArray::FastDownCast(pts)->GetPointer(0);
    this->Held[1] = pts;
  }
  else if (!moved && vtkFloatArray::FastDownCast(pts) && pts->GetNumberOfComponents() == 3)
  {
    m.PointsF = vtkFloatArray::FastDownCast(pts)->GetPointer(0);
    this->Held[1] = pts;
  }
  else
  {
    this->Points.resize(3 * static_cast<size_t>(m.NumberOfPoints));
    for (vtkIdType i = 0; i < m.NumberOfPoints; ++i)
    {
      input->GetPoint(i, &this->Points[3 * i]);
    }
    this->MovePoints();
    m.Points = this->Points.data();
  }
  // Scalars: in place if they are already the floats the sampler reads.
  const vtkIdType tuples = this->CellScalars ? ncells : m.NumberOfPoints;
  vtkFloatArray* f = vtkFloatArray::FastDownCast(scalars);
  if (f && f->GetNumberOfComponents() == 1)
  {
    m.Scalars = f->GetPointer(0);
    this->Held[2] = scalars;
  }
  else
  {
    this->Scalars = SelectedValues(scalars, tuples, selection);
    m.Scalars = this->Scalars.data();
  }
  m.CellScalars = this->CellScalars;
  return true;
}
