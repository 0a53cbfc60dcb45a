#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellTypes.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "HvrDistributed.h"
#include "HvrFrame.h"
#include "HvrImageDraw.h"
#include "HvrStatsReport.h"
#include "HvrTetrahedralize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkHybridUnstructuredVolumeMapper);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// hvr::ParallelFor on vtkSMPTools.
hvr::ParallelFor SMPFor()
{
  return [](int64_t n, int64_t grain, const hvr::RangeFunction& f)
  {
    if (n <= 0)
    {
      return;
    }
    vtkSMPTools::For(static_cast<vtkIdType>(0),
      static_cast<vtkIdType>(n),
      static_cast<vtkIdType>(std::max<int64_t>(1, grain)),
      [&f](vtkIdType b, vtkIdType e) { f(b, e); });
  };
}

// The vtkSMPTools backend to run on: the user's choice if they made one, else a parallel
// backend compiled into this VTK (the default backend of Debian's VTK is Sequential).
std::string ChooseBackend()
{
  const std::string current = vtkSMPTools::GetBackend() ? vtkSMPTools::GetBackend() : "";
  if (std::getenv("VTK_SMP_BACKEND_IN_USE") || current != "Sequential")
  {
    return current;
  }
#if VTK_SMP_ENABLE_TBB
  return "TBB";
#elif VTK_SMP_ENABLE_STDTHREAD
  return "STDThread";
#else
  return current;
#endif
}
// hvr::Communicator on a vtkMultiProcessController. Direct send uses non-blocking MPI sends
// when the controller is a vtkMPIController; other controllers exchange pair by pair in a
// fixed global order of pairs (deadlock-free with blocking sends).
class ControllerComm : public hvr::Communicator
{
public:
  explicit ControllerComm(vtkMultiProcessController* c)
    : C(c)
  {
  }
  int Rank() const override { return this->C->GetLocalProcessId(); }
  int Size() const override { return this->C->GetNumberOfProcesses(); }
  void AllReduce(double* v, int n, hvr::ReduceOp op) override
  {
    std::vector<double> out(n);
    const int o = op == hvr::ReduceOp::Min
      ? vtkCommunicator::MIN_OP
      : (op == hvr::ReduceOp::Max ? vtkCommunicator::MAX_OP : vtkCommunicator::SUM_OP);
    this->C->AllReduce(v, out.data(), n, o);
    std::copy(out.begin(), out.end(), v);
  }
  bool Exchange(const std::vector<std::vector<uint8_t>>& out,
    std::vector<std::vector<uint8_t>>& in,
    std::string& error) override
  {
    const int n = this->Size(), me = this->Rank();
    std::vector<vtkIdType> mine(n), all(static_cast<size_t>(n) * n);
    for (int d = 0; d < n; ++d)
    {
      mine[d] = static_cast<vtkIdType>(out[d].size());
    }
    this->C->AllGather(mine.data(), all.data(), n);
    in.assign(n, {});
    for (int s = 0; s < n; ++s)
    {
      in[s].resize(static_cast<size_t>(all[static_cast<size_t>(s) * n + me]));
    }
    in[me] = out[me];
    bool ok = true;
    vtkMPICommunicator* mpi = vtkMPICommunicator::SafeDownCast(this->C->GetCommunicator());
    if (mpi)
    {
      std::vector<vtkMPICommunicator::Request> req(n);
      int nreq = 0;
      for (int d = 0; d < n; ++d)
      {
        if (d != me && !out[d].empty())
        {
          if (out[d].size() > static_cast<size_t>(VTK_INT_MAX))
          {
            error = "message larger than 2 GiB";
            ok = false;
            continue;
          }
          mpi->NoBlockSend(reinterpret_cast<const char*>(out[d].data()),
            static_cast<int>(out[d].size()),
            d,
            Tag,
            req[nreq++]);
        }
      }
      for (int s = 0; s < n; ++s)
      {
        if (s != me && !in[s].empty())
        {
          ok = this->C->Receive(reinterpret_cast<char*>(in[s].data()),
                 static_cast<vtkIdType>(in[s].size()),
                 s,
                 Tag) != 0 &&
            ok;
        }
      }
      if (nreq)
      {
        mpi->WaitAll(nreq, req.data());
      }
    }
    else
    {
      for (int a = 0; a < n; ++a)
      {
        for (int b = a + 1; b < n; ++b)
        {
          if (me != a && me != b)
          {
            continue;
          }
          const int other = me == a ? b : a;
          auto send = [&]()
          {
            if (!out[other].empty())
            {
              this->C->Send(reinterpret_cast<const char*>(out[other].data()),
                static_cast<vtkIdType>(out[other].size()),
                other,
                Tag);
            }
          };
          auto recv = [&]()
          {
            if (!in[other].empty())
            {
              ok = this->C->Receive(reinterpret_cast<char*>(in[other].data()),
                     static_cast<vtkIdType>(in[other].size()),
                     other,
                     Tag) != 0 &&
                ok;
            }
          };
          if (me == a)
          {
            send();
            recv();
          }
          else
          {
            recv();
            send();
          }
        }
      }
    }
    if (!ok && error.empty())
    {
      error = "a receive failed";
    }
    return ok;
  }
  void Gather(const std::vector<uint8_t>& mine,
    std::vector<std::vector<uint8_t>>& all,
    int root) override
  {
    const int n = this->Size(), me = this->Rank();
    vtkIdType len = static_cast<vtkIdType>(mine.size());
    std::vector<vtkIdType> lens(n), offs(n, 0);
    this->C->AllGather(&len, lens.data(), 1);
    vtkIdType total = 0;
    for (int s = 0; s < n; ++s)
    {
      offs[s] = total;
      total += lens[s];
    }
    std::vector<char> buf(static_cast<size_t>(std::max<vtkIdType>(total, 1)));
    const char* send = mine.empty() ? buf.data() : reinterpret_cast<const char*>(mine.data());
    if (root < 0)
    {
      this->C->AllGatherV(send, buf.data(), len, lens.data(), offs.data());
    }
    else
    {
      this->C->GatherV(send, buf.data(), len, lens.data(), offs.data(), root);
    }
    all.clear();
    if (root < 0 || root == me)
    {
      all.resize(n);
      for (int s = 0; s < n; ++s)
      {
        all[s].assign(buf.data() + offs[s], buf.data() + offs[s] + lens[s]);
      }
    }
  }

private:
  static constexpr int Tag = 7734;
  vtkMultiProcessController* C;
};
} // namespace

// The parallel members of the statistics for a one-process frame (one per_rank entry).
static std::string SerialMembers(const hvr::FrameStats& r, const char* mode)
{
  std::ostringstream o;
  o << "\"mode\": \"" << mode << "\",\n  \"ranks\": 1,\n  \"load_imbalance\": 1,\n"
    << "  \"bytes_sent\": 0,\n  \"threshold\": null,\n  \"per_rank\": [\n    {\"rank\": 0, "
       "\"phases\": {";
  for (size_t i = 0; i < r.Phases.size(); ++i)
  {
    o << (i ? ", " : "") << hvr::JSONString(r.Phases[i].first) << ": " << r.Phases[i].second;
  }
  o << "}, \"busy_seconds\": " << r.TotalSeconds << ", \"cells\": {\"total\": " << r.Cells.Total
    << ", \"small\": " << r.Cells.Visible
    << ", \"large\": 0, \"culled\": " << r.Cells.CulledFrustum + r.Cells.CulledOpacity
    << "}, \"samples\": " << r.Sampling.Samples << ", \"partials_made\": " << r.Sampling.Partials
    << ", \"partials_sent\": 0, \"partials_received\": 0, \"bytes_sent\": 0}\n  ]";
  return o.str();
}

vtkCxxSetObjectMacro(vtkHybridUnstructuredVolumeMapper, Controller, vtkMultiProcessController);

struct vtkHybridUnstructuredVolumeMapper::Internals
{
  // Tetrahedral copy of the input, rebuilt when the input, the scalar selection or the
  // volume's matrix change.
  vtkDataSet* Input = nullptr;
  vtkMTimeType InputTime = 0;
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int CellFlag = -1;
  double Matrix[16] = { 0 };
  bool Valid = false;
  std::vector<double> Points;
  std::vector<int64_t> Tets;
  std::vector<float> Scalars;
  bool CellScalars = false;
  double Range[2] = { 0, 1 };
  double PrepareSeconds = 0;
  bool WarnedInvalid = false;
  bool HasRange = false;

  hvr::TransferFunction TF;
  HvrImageDraw Display;
  std::vector<unsigned char> Image;
  std::vector<float> DepthLimit;
  hvr::FrameResult Result;
  double DrawSeconds = 0;
  double FrameSeconds = 0;
  int Threads = 0;
  std::string Backend;
  std::string JSON;
  std::string Table;
  std::string ParallelTable;
  bool WarnedCamera = false;
  hvr::DistributedResult Parallel;

  hvr::TetMesh Mesh() const
  {
    return hvr::MakeTetMesh(this->Points, this->Tets, this->Scalars, this->CellScalars);
  }
};

vtkHybridUnstructuredVolumeMapper::vtkHybridUnstructuredVolumeMapper()
  : Internal(new Internals)
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkHybridUnstructuredVolumeMapper::~vtkHybridUnstructuredVolumeMapper()
{
  this->SetController(nullptr);
}

double* vtkHybridUnstructuredVolumeMapper::GetBounds()
{
  if (this->HasGlobalBounds && this->Controller && this->Controller->GetNumberOfProcesses() > 1)
  {
    std::copy(this->GlobalBounds, this->GlobalBounds + 6, this->Bounds);
    return this->Bounds;
  }
  return this->Superclass::GetBounds();
}

void vtkHybridUnstructuredVolumeMapper::UpdateGlobalBounds()
{
  double local[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX
  };
  vtkDataSet* input = this->GetInput();
  if (input && input->GetNumberOfPoints() > 0)
  {
    double b[6];
    input->GetBounds(b);
    for (int k = 0; k < 3; ++k)
    {
      local[2 * k] = b[2 * k];
      local[2 * k + 1] = -b[2 * k + 1];
    }
  }
  double global[6];
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1)
  {
    this->Controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
  }
  else
  {
    std::copy(local, local + 6, global);
  }
  for (int k = 0; k < 3; ++k)
  {
    this->GlobalBounds[2 * k] = global[2 * k];
    this->GlobalBounds[2 * k + 1] = -global[2 * k + 1];
  }
  this->HasGlobalBounds = global[0] != VTK_DOUBLE_MAX;
  if (!this->HasGlobalBounds)
  {
    vtkMath::UninitializeBounds(this->GlobalBounds);
  }
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastParallelStatisticsTable()
{
  return this->Internal->ParallelTable.c_str();
}

void vtkHybridUnstructuredVolumeMapper::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Internal->Display.ReleaseGraphicsResources(w);
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameStatistics()
{
  return this->Internal->JSON.c_str();
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameStatisticsTable()
{
  return this->Internal->Table.c_str();
}

double vtkHybridUnstructuredVolumeMapper::GetLastFrameSeconds()
{
  return this->Internal->FrameSeconds;
}

vtkIdType vtkHybridUnstructuredVolumeMapper::GetLastNumberOfSamples()
{
  return static_cast<vtkIdType>(this->Internal->Result.Stats.Sampling.Samples);
}

void vtkHybridUnstructuredVolumeMapper::GetLastImage(vtkFloatArray* out)
{
  if (!out)
  {
    return;
  }
  const auto& rgba = this->Internal->Result.RGBA;
  out->SetNumberOfComponents(4);
  out->SetNumberOfTuples(static_cast<vtkIdType>(rgba.size() / 4));
  std::copy(rgba.begin(), rgba.end(), out->GetPointer(0));
}

vtkIdType vtkHybridUnstructuredVolumeMapper::GetLastNumberOfPartials()
{
  return static_cast<vtkIdType>(this->Internal->Result.Stats.Sampling.Partials);
}

void vtkHybridUnstructuredVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double tStart = Now();
  Internals& in = *this->Internal;
  in.JSON.clear();
  in.Table.clear();
  in.ParallelTable.clear();
  vtkMultiProcessController* controller = this->Controller;
  const bool parallel = controller && controller->GetNumberOfProcesses() > 1;
  if (!ren || !vol || !vol->GetProperty())
  {
    // Nothing collective can start without a renderer and a volume (they are the same on
    // every rank when the caller is correct).
    vtkErrorMacro("Render needs a renderer and a volume with a property.");
    return;
  }
  vtkUnstructuredGridBase* input = this->GetInput();
  if (!input)
  {
    vtkErrorMacro("No input to render.");
    if (!parallel)
    {
      return;
    }
  }

  // --- Input -> tetrahedra (only when something changed).
  int cellFlag = -1;
  vtkDataArray* scalars = input
    ? vtkAbstractMapper::GetScalars(
        input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag)
    : nullptr;
  // An empty piece (common on some ranks) is valid even without arrays.
  const bool emptyPiece = input && input->GetNumberOfCells() == 0;
  double matrix[16];
  vtkMatrix4x4::DeepCopy(matrix, vol->GetMatrix());
  const bool changed = input &&
    (!in.Valid || in.Input != input || in.InputTime != input->GetMTime() ||
      in.ScalarArray != scalars || (scalars && in.ScalarTime != scalars->GetMTime()) ||
      in.CellFlag != cellFlag || !std::equal(matrix, matrix + 16, in.Matrix));
  in.PrepareSeconds = 0;
  if (changed)
  {
    const double t0 = Now();
    in.Valid = false;
    in.Input = input;
    in.InputTime = input->GetMTime();
    in.ScalarArray = scalars;
    in.ScalarTime = scalars ? scalars->GetMTime() : 0;
    in.CellFlag = cellFlag;
    std::copy(matrix, matrix + 16, in.Matrix);
    in.Points.clear();
    in.Tets.clear();
    in.Scalars.clear();
    in.WarnedInvalid = false;
    in.HasRange = false;
    if (emptyPiece)
    {
      in.Valid = true;
    }
    else if (!scalars)
    {
      vtkErrorMacro("No scalars to render: the input has no "
        << (this->ArrayName && *this->ArrayName ? std::string("array '") + this->ArrayName + "'"
                                                : std::string("active scalars"))
        << " in the requested point or cell data.");
    }
    else if (scalars->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Only single-component scalars can be rendered; array '"
        << (scalars->GetName() ? scalars->GetName() : "(unnamed)") << "' has "
        << scalars->GetNumberOfComponents() << " components.");
    }
    else
    {
      this->BuildTetrahedra(input, scalars, cellFlag, vol);
    }
    in.PrepareSeconds = Now() - t0;
  }
  if (!in.Valid)
  {
    // The error was reported when the input changed. In parallel this rank still takes part
    // with an empty piece, so that the others render theirs.
    if (!parallel)
    {
      return;
    }
  }
  if (!in.Valid || !input)
  {
    in.Points.clear();
    in.Tets.clear();
    in.Scalars.clear();
  }
  this->RenderPrepared(ren, vol, tStart, parallel);
}

void vtkHybridUnstructuredVolumeMapper::BuildTetrahedra(vtkUnstructuredGridBase* input,
  vtkDataArray* scalars,
  int cellFlag,
  vtkVolume* vol)
{
  Internals& in = *this->Internal;
  {
    const vtkIdType npts = input->GetNumberOfPoints();
    const vtkIdType ncells = input->GetNumberOfCells();
    in.CellScalars = cellFlag == 1;
    if (scalars->GetNumberOfTuples() < (in.CellScalars ? ncells : npts))
    {
      vtkErrorMacro("Scalar array '" << (scalars->GetName() ? scalars->GetName() : "(unnamed)")
                                     << "' has fewer tuples than the input has "
                                     << (in.CellScalars ? "cells." : "points."));
      return;
    }
    in.Points.resize(3 * static_cast<size_t>(npts));
    for (vtkIdType i = 0; i < npts; ++i)
    {
      input->GetPoint(i, &in.Points[3 * i]);
    }
    std::vector<float> pointScalars;
    if (!in.CellScalars)
    {
      pointScalars.resize(npts);
      for (vtkIdType i = 0; i < npts; ++i)
      {
        pointScalars[i] = static_cast<float>(scalars->GetComponent(i, 0));
      }
    }
    hvr::Tetrahedralizer split(
      in.Points.data(), npts, in.CellScalars ? nullptr : pointScalars.data());
    int64_t lowDim = 0, unsupported = 0, badIds = 0, malformed = 0;
    int firstUnsupported = -1;
    in.Tets.reserve(4 * static_cast<size_t>(ncells));
    std::vector<float> cellScalars;
    vtkNew<vtkIdList> ids;
    vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(input);
    int64_t corner[8];
    for (vtkIdType c = 0; c < ncells; ++c)
    {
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
          ++lowDim;
        }
        else
        {
          ++unsupported;
          firstUnsupported = firstUnsupported < 0 ? type : firstUnsupported;
        }
        continue;
      }
      if (n != need)
      {
        ++malformed;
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
        ++badIds;
        continue;
      }
      const int made = split.Split(type, corner, in.Tets);
      if (in.CellScalars)
      {
        cellScalars.insert(
          cellScalars.end(), made, static_cast<float>(scalars->GetComponent(c, 0)));
      }
    }
    in.Points.insert(in.Points.end(), split.ExtraPoints.begin(), split.ExtraPoints.end());
    if (in.CellScalars)
    {
      in.Scalars.swap(cellScalars);
    }
    else
    {
      in.Scalars.swap(pointScalars);
      in.Scalars.insert(in.Scalars.end(), split.ExtraScalars.begin(), split.ExtraScalars.end());
    }
    // Data -> world coordinates.
    vtkMatrix4x4* m = vol->GetMatrix();
    if (!m->IsIdentity())
    {
      const size_t n = in.Points.size() / 3;
      for (size_t i = 0; i < n; ++i)
      {
        double p[4] = { in.Points[3 * i], in.Points[3 * i + 1], in.Points[3 * i + 2], 1.0 };
        m->MultiplyPoint(p, p);
        const double w = p[3] != 0 ? p[3] : 1.0;
        for (int k = 0; k < 3; ++k)
        {
          in.Points[3 * i + k] = p[k] / w;
        }
      }
    }
    // Finite scalar range for the transfer-function tables.
    double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
    for (const float s : in.Scalars)
    {
      if (std::isfinite(s))
      {
        lo = std::min<double>(lo, s);
        hi = std::max<double>(hi, s);
      }
    }
    in.Range[0] = lo <= hi ? lo : 0.0;
    in.Range[1] = lo <= hi ? hi : 1.0;
    if (lowDim)
    {
      vtkWarningMacro("Ignored " << lowDim << " cells of dimension lower than 3.");
    }
    if (unsupported)
    {
      vtkWarningMacro("Skipped " << unsupported << " 3D cells of unsupported types (first: "
                                 << vtkCellTypes::GetClassNameFromTypeId(firstUnsupported)
                                 << "); supported are tetra, hexahedron, voxel, wedge, pyramid.");
    }
    if (badIds || malformed)
    {
      vtkWarningMacro("Skipped " << badIds << " cells with point ids out of range and " << malformed
                                 << " cells with a wrong number of points.");
    }
    in.HasRange = lo <= hi;
    in.Valid = true;
  }
}

void vtkHybridUnstructuredVolumeMapper::RenderPrepared(vtkRenderer* ren,
  vtkVolume* vol,
  double tStart,
  bool parallel)
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* controller = this->Controller;

  // --- Camera and image.
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  vtkCamera* cam = ren->GetActiveCamera();
  hvr::Camera hc;
  cam->GetPosition(hc.Position);
  cam->GetFocalPoint(hc.FocalPoint);
  cam->GetViewUp(hc.ViewUp);
  hc.Parallel = cam->GetParallelProjection() != 0;
  hc.ParallelScale = cam->GetParallelScale();
  hc.ViewAngle = cam->GetViewAngle();
  if (cam->GetUseHorizontalViewAngle() && height > 0)
  {
    const double aspect = static_cast<double>(width) / height;
    hc.ViewAngle = 2.0 * std::atan(std::tan(hc.ViewAngle * 0.5 * vtkMath::Pi() / 180.0) / aspect) *
      180.0 / vtkMath::Pi();
  }
  double clip[2];
  cam->GetClippingRange(clip);
  hc.Near = clip[0];
  hc.Far = clip[1];
  const double* wc = cam->GetWindowCenter();
  if (!in.WarnedCamera && (wc[0] != 0 || wc[1] != 0 || cam->GetUseOffAxisProjection()))
  {
    vtkWarningMacro("Window centre and off-axis projection are not supported; rendering with "
                    "a centred projection.");
    in.WarnedCamera = true;
  }
  // The z-buffer is converted with this rank's own projection.
  hvr::View zview;
  const bool viewOk = zview.Set(hc, width, height);
  double range[2] = { in.HasRange ? in.Range[0] : VTK_DOUBLE_MAX,
    in.HasRange ? in.Range[1] : -VTK_DOUBLE_MAX };

  // --- In parallel every rank must agree on the frame before anything collective: the
  // image size, a usable camera, and the reduced clipping and scalar ranges.
  if (parallel)
  {
    double agree[9] = { viewOk ? 1.0 : 0.0,
      static_cast<double>(width),
      -static_cast<double>(width),
      static_cast<double>(height),
      -static_cast<double>(height),
      hc.Near,
      -hc.Far,
      range[0],
      -range[1] };
    double out[9];
    controller->AllReduce(agree, out, 9, vtkCommunicator::MIN_OP);
    if (out[0] == 0.0 || out[1] != -out[2] || out[3] != -out[4])
    {
      if (width <= 0 || height <= 0)
      {
        vtkWarningMacro(
          "Zero-size viewport (" << width << " x " << height << "): nothing to render.");
      }
      else if (!viewOk)
      {
        vtkErrorMacro("Degenerate camera (position equals focal point, view up parallel to "
                      "the view direction, or invalid angle/scale/clipping range).");
      }
      else
      {
        vtkErrorMacro("The ranks disagree on the viewport size or one of them cannot render "
                      "this frame; nothing is rendered.");
      }
      return;
    }
    hc.Near = out[5];
    hc.Far = -out[6];
    range[0] = out[7];
    range[1] = -out[8];
    this->UpdateGlobalBounds(); // so that the next frame's culling agrees on every rank
  }
  else
  {
    if (width <= 0 || height <= 0)
    {
      vtkWarningMacro(
        "Zero-size viewport (" << width << " x " << height << "): nothing to render.");
      return;
    }
    if (!viewOk)
    {
      vtkErrorMacro("Degenerate camera (position equals focal point, view up parallel to the "
                    "view direction, or invalid angle/scale/clipping range).");
      return;
    }
  }
  if (!(range[0] <= range[1]))
  {
    range[0] = 0; // no finite scalar anywhere: any table will do
    range[1] = 1;
  }
  hvr::View view;
  view.Set(hc, width, height);

  // --- Transfer function (cheap; rebuilt every frame so edits show at once).
  vtkVolumeProperty* prop = vol->GetProperty();
  const int n = this->TransferFunctionTableSize;
  std::vector<float> rgb(3 * static_cast<size_t>(n)), opacity(n);
  if (prop->GetColorChannels(0) == 1)
  {
    std::vector<float> gray(n);
    prop->GetGrayTransferFunction(0)->GetTable(range[0], range[1], n, gray.data());
    for (int i = 0; i < n; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
  }
  else
  {
    prop->GetRGBTransferFunction(0)->GetTable(range[0], range[1], n, rgb.data());
  }
  prop->GetScalarOpacity(0)->GetTable(range[0], range[1], n, opacity.data());
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  in.TF.Set(range[0], range[1], rgb, opacity, unit > 0 ? unit : 1.0);

  hvr::SamplerOptions options;
  options.SamplesPerRay = this->SamplesPerRay;
  options.TerminationOpacity = static_cast<float>(
    this->EarlyRayTerminationOpacity >= 1.0 ? 2.0 : this->EarlyRayTerminationOpacity);
  options.TileSize = this->TileSize;
  options.ChunkDepth = this->ChunkDepth;
  options.DepthLimit = nullptr;
  if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0 &&
    ren->GetRenderWindow())
  {
    in.DepthLimit.resize(static_cast<size_t>(width) * height);
    if (ren->GetRenderWindow()->GetZbufferData(
          x0, y0, x0 + width - 1, y0 + height - 1, in.DepthLimit.data()))
    {
      for (float& z : in.DepthLimit)
      {
        z = z >= 1.f ? std::numeric_limits<float>::infinity()
                     : static_cast<float>(zview.DepthFromNDC(2.0 * z - 1.0));
      }
      options.DepthLimit = in.DepthLimit.data();
    }
  }

  // --- The frame, on the chosen vtkSMPTools backend.
  const std::string backend = ChooseBackend();
  bool ok = false;
  std::vector<float> tileImage;
  const std::vector<float>* image = &in.Result.RGBA;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ this->NumberOfThreads, backend, false },
    [&]()
    {
      in.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
      in.Backend = vtkSMPTools::GetBackend();
      if (!parallel)
      {
        ok = hvr::RenderFrame(in.Mesh(), view, in.TF, options, SMPFor(), in.Result);
        return;
      }
      hvr::DistributedOptions dopt;
      dopt.Mode = this->Mode == OBJECT_ORDER ? hvr::Mode::ObjectOrder : hvr::Mode::Hybrid;
      dopt.Threshold = this->Threshold >= VTK_DOUBLE_MAX ? std::numeric_limits<double>::infinity()
                                                         : this->Threshold;
      dopt.CollectRank = this->ImageCollection == COLLECT_ON_ALL
        ? -1
        : (this->ImageCollection == COLLECT_NONE ? -2 : 0);
      ControllerComm comm(controller);
      ok =
        hvr::RenderDistributed(in.Mesh(), view, in.TF, options, dopt, comm, SMPFor(), in.Parallel);
    });
  if (!ok)
  {
    vtkErrorMacro(
      "Rendering failed: " << (parallel ? in.Parallel.Error : std::string("invalid view")));
    return;
  }
  hvr::FrameStats report;
  if (parallel)
  {
    // The whole image where it was collected, else this rank's tiles only.
    const hvr::DistributedResult& pr = in.Parallel;
    if (pr.RGBA.size() == 4 * static_cast<size_t>(width) * height)
    {
      image = &pr.RGBA;
    }
    else
    {
      tileImage.assign(4 * static_cast<size_t>(width) * height, 0.f);
      const int tw = pr.Own.X1 - pr.Own.X0;
      for (int y = pr.Own.Y0; y < pr.Own.Y1; ++y)
      {
        for (int x = pr.Own.X0; x < pr.Own.X1; ++x)
        {
          const size_t l = static_cast<size_t>(y - pr.Own.Y0) * tw + (x - pr.Own.X0);
          if (pr.Own.Mask[l])
          {
            std::copy(&pr.Own.RGBA[4 * l],
              &pr.Own.RGBA[4 * l] + 4,
              &tileImage[4 * (static_cast<size_t>(y) * width + x)]);
          }
        }
      }
      image = &tileImage;
    }
    const int me = controller->GetLocalProcessId();
    const hvr::RankStats& rs = pr.PerRank[me];
    for (int p = 0; p < hvr::RankStats::Total; ++p)
    {
      report.Phases.push_back({ hvr::RankStats::PhaseName(p), rs.Seconds[p] });
    }
    report.Width = width;
    report.Height = height;
    report.Depth = pr.Depth;
    for (const auto& s : pr.PerRank)
    {
      report.Cells.Total += static_cast<int64_t>(s.CellsTotal);
      report.Cells.CulledFrustum += static_cast<int64_t>(s.CulledFrustum);
      report.Cells.CulledOpacity += static_cast<int64_t>(s.CulledOpacity);
      report.Cells.Invalid += static_cast<int64_t>(s.CellsInvalid);
      report.Cells.Visible += static_cast<int64_t>(s.CellsSmall + s.CellsLarge);
      report.Sampling.CellsSampled += static_cast<int64_t>(s.CellsSampled);
      report.Sampling.Segments += static_cast<int64_t>(s.Segments);
      report.Sampling.Samples += static_cast<int64_t>(s.Samples);
      report.Sampling.Partials += static_cast<int64_t>(s.PartialsMade);
      report.Sampling.PeakSampleBytes =
        std::max(report.Sampling.PeakSampleBytes, static_cast<int64_t>(s.PeakSampleBytes));
    }
    in.ParallelTable = hvr::DistributedTable(pr);
  }
  else
  {
    report = in.Result.Stats;
  }

  const hvr::AssessStats& cells = parallel ? in.Parallel.Cells : in.Result.Stats.Cells;
  if (cells.Invalid > 0 && !in.WarnedInvalid)
  {
    vtkWarningMacro("Skipped " << cells.Invalid << " tetrahedra: " << cells.Degenerate
                               << " with zero volume, " << cells.NonFinite
                               << " with non-finite coordinates or scalars, " << cells.BadIds
                               << " with bad point ids.");
    in.WarnedInvalid = true;
  }

  // --- Blend into the render window (premultiplied colours over what is drawn).
  const double tDraw = Now();
  const size_t npix = static_cast<size_t>(width) * height;
  in.Image.resize(4 * npix);
  const float* src = image->data();
  for (size_t i = 0; i < 4 * npix; ++i)
  {
    const float v = src[i] * 255.f + 0.5f;
    in.Image[i] = static_cast<unsigned char>(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
  }
  if (image != &in.Result.RGBA)
  {
    in.Result.RGBA = *image; // GetLastImage returns what was drawn
  }
  if (!ren->GetRenderWindow()->GetAbortRender())
  {
    // Occlusion by opaque geometry is already in the image (the rays stopped at the
    // z-buffer), so the image is blended without a depth test.
    in.Display.Draw(ren, width, height, in.Image.data());
  }
  in.DrawSeconds = Now() - tDraw;
  in.FrameSeconds = Now() - tStart - in.PrepareSeconds;

  const double known = parallel
    ? in.Parallel.PerRank[controller->GetLocalProcessId()].Seconds[hvr::RankStats::Total]
    : report.TotalSeconds;
  report.Phases.insert(
    report.Phases.begin(), { "setup", in.FrameSeconds - known - in.DrawSeconds });
  report.Phases.push_back({ "draw", in.DrawSeconds });
  report.TotalSeconds = in.FrameSeconds;
  std::vector<std::pair<std::string, std::string>> extra = { { "prepare_seconds",
                                                               std::to_string(in.PrepareSeconds) },
    { "threads", std::to_string(in.Threads) },
    { "smp_backend", hvr::JSONString(in.Backend) } };
  const std::string members = parallel
    ? hvr::DistributedJSONMembers(
        in.Parallel, this->Mode == OBJECT_ORDER ? hvr::Mode::ObjectOrder : hvr::Mode::Hybrid)
    : SerialMembers(report, this->Mode == OBJECT_ORDER ? "object-order" : "hybrid");
  in.JSON = hvr::StatsToJSON(report, extra, members);
  in.Table = hvr::StatsTable(report);
  if (this->LogStatistics && (!parallel || controller->GetLocalProcessId() == 0))
  {
    std::string text = in.Table;
    if (parallel)
    {
      text += "\n" + in.ParallelTable;
    }
    vtkOutputWindowDisplayText(text.c_str());
  }
}

void vtkHybridUnstructuredVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SamplesPerRay: " << this->SamplesPerRay << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "IntermixIntersectingGeometry: " << this->IntermixIntersectingGeometry << "\n";
  os << indent << "TransferFunctionTableSize: " << this->TransferFunctionTableSize << "\n";
  os << indent << "TileSize: " << this->TileSize << "\n";
  os << indent << "ChunkDepth: " << this->ChunkDepth << "\n";
  os << indent << "LogStatistics: " << this->LogStatistics << "\n";
}
