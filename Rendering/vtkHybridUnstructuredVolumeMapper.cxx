#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellTypes.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPoints.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "HvrFrame.h"
#include "HvrStatsReport.h"
#include "HvrTetrahedralize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkHybridUnstructuredVolumeMapper);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
    .count();
}

// hvr::ParallelFor on vtkSMPTools.
hvr::ParallelFor SMPFor()
{
  return [](int64_t n, int64_t grain, const hvr::RangeFunction& f) {
    if (n <= 0)
    {
      return;
    }
    vtkSMPTools::For(static_cast<vtkIdType>(0), static_cast<vtkIdType>(n),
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
} // namespace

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

  hvr::TransferFunction TF;
  vtkSmartPointer<vtkRayCastImageDisplayHelper> Display;
  std::vector<unsigned char> Image;
  std::vector<float> DepthLimit;
  hvr::FrameResult Result;
  double DrawSeconds = 0;
  double FrameSeconds = 0;
  int Threads = 0;
  std::string Backend;
  std::string JSON;
  std::string Table;
  bool WarnedCamera = false;

  hvr::TetMesh Mesh() const
  {
    hvr::TetMesh m;
    m.Points = this->Points.data();
    m.NumberOfPoints = static_cast<int64_t>(this->Points.size() / 3);
    m.Tets = this->Tets.data();
    m.NumberOfTets = static_cast<int64_t>(this->Tets.size() / 4);
    m.Scalars = this->Scalars.data();
    m.CellScalars = this->CellScalars;
    return m;
  }
};

vtkHybridUnstructuredVolumeMapper::vtkHybridUnstructuredVolumeMapper()
  : Internal(new Internals)
{
  this->Internal->Display = vtkSmartPointer<vtkRayCastImageDisplayHelper>::Take(
    vtkRayCastImageDisplayHelper::New());
  if (this->Internal->Display)
  {
    this->Internal->Display->PreMultipliedColorsOn();
  }
}

vtkHybridUnstructuredVolumeMapper::~vtkHybridUnstructuredVolumeMapper() = default;

void vtkHybridUnstructuredVolumeMapper::ReleaseGraphicsResources(vtkWindow* w)
{
  if (this->Internal->Display)
  {
    this->Internal->Display->ReleaseGraphicsResources(w);
  }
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
  vtkUnstructuredGridBase* input = this->GetInput();
  if (!input)
  {
    vtkErrorMacro("No input to render.");
    return;
  }
  if (!ren || !vol || !vol->GetProperty())
  {
    vtkErrorMacro("Render needs a renderer and a volume with a property.");
    return;
  }

  // --- Input -> tetrahedra (only when something changed).
  int cellFlag = -1;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(input, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  double matrix[16];
  vtkMatrix4x4::DeepCopy(matrix, vol->GetMatrix());
  const bool changed = !in.Valid || in.Input != input || in.InputTime != input->GetMTime() ||
    in.ScalarArray != scalars || (scalars && in.ScalarTime != scalars->GetMTime()) ||
    in.CellFlag != cellFlag || !std::equal(matrix, matrix + 16, in.Matrix);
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
    if (!scalars)
    {
      vtkErrorMacro("No scalars to render: the input has no "
        << (this->ArrayName && *this->ArrayName ? std::string("array '") + this->ArrayName + "'"
                                                : std::string("active scalars"))
        << " in the requested point or cell data.");
      return;
    }
    if (scalars->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Only single-component scalars can be rendered; array '"
        << (scalars->GetName() ? scalars->GetName() : "(unnamed)") << "' has "
        << scalars->GetNumberOfComponents() << " components.");
      return;
    }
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
    hvr::Tetrahedralizer split(in.Points.data(), npts, in.CellScalars ? nullptr : pointScalars.data());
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
        cellScalars.insert(cellScalars.end(), made, static_cast<float>(scalars->GetComponent(c, 0)));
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
      vtkWarningMacro("Skipped " << badIds << " cells with point ids out of range and "
                                 << malformed << " cells with a wrong number of points.");
    }
    in.Valid = true;
    in.PrepareSeconds = Now() - t0;
  }
  if (!in.Valid)
  {
    return; // the error was reported when the input changed
  }

  // --- Transfer function (cheap; rebuilt every frame so edits show at once).
  vtkVolumeProperty* prop = vol->GetProperty();
  const int n = this->TransferFunctionTableSize;
  std::vector<float> rgb(3 * static_cast<size_t>(n)), opacity(n);
  if (prop->GetColorChannels(0) == 1)
  {
    std::vector<float> gray(n);
    prop->GetGrayTransferFunction(0)->GetTable(in.Range[0], in.Range[1], n, gray.data());
    for (int i = 0; i < n; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
  }
  else
  {
    prop->GetRGBTransferFunction(0)->GetTable(in.Range[0], in.Range[1], n, rgb.data());
  }
  prop->GetScalarOpacity(0)->GetTable(in.Range[0], in.Range[1], n, opacity.data());
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  if (!in.TF.Set(in.Range[0], in.Range[1], rgb, opacity, unit > 0 ? unit : 1.0))
  {
    vtkErrorMacro("Invalid transfer function.");
    return;
  }

  // --- Camera and image.
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width <= 0 || height <= 0)
  {
    vtkWarningMacro("Zero-size viewport (" << width << " x " << height << "): nothing to render.");
    return;
  }
  vtkCamera* cam = ren->GetActiveCamera();
  hvr::Camera hc;
  cam->GetPosition(hc.Position);
  cam->GetFocalPoint(hc.FocalPoint);
  cam->GetViewUp(hc.ViewUp);
  hc.Parallel = cam->GetParallelProjection() != 0;
  hc.ParallelScale = cam->GetParallelScale();
  hc.ViewAngle = cam->GetViewAngle();
  if (cam->GetUseHorizontalViewAngle())
  {
    const double aspect = static_cast<double>(width) / height;
    hc.ViewAngle = 2.0 *
      std::atan(std::tan(hc.ViewAngle * 0.5 * vtkMath::Pi() / 180.0) / aspect) * 180.0 /
      vtkMath::Pi();
  }
  double range[2];
  cam->GetClippingRange(range);
  hc.Near = range[0];
  hc.Far = range[1];
  const double* wc = cam->GetWindowCenter();
  if (!in.WarnedCamera && (wc[0] != 0 || wc[1] != 0 || cam->GetUseOffAxisProjection()))
  {
    vtkWarningMacro("Window centre and off-axis projection are not supported; rendering with "
                    "a centred projection.");
    in.WarnedCamera = true;
  }
  hvr::View view;
  if (!view.Set(hc, width, height))
  {
    vtkErrorMacro("Degenerate camera (position equals focal point, view up parallel to the "
                  "view direction, or invalid angle/scale/clipping range).");
    return;
  }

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
                     : static_cast<float>(view.DepthFromNDC(2.0 * z - 1.0));
      }
      options.DepthLimit = in.DepthLimit.data();
    }
  }

  // --- The frame, on the chosen vtkSMPTools backend.
  const std::string backend = ChooseBackend();
  bool ok = false;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ this->NumberOfThreads, backend, false }, [&]() {
    in.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
    in.Backend = vtkSMPTools::GetBackend();
    ok = hvr::RenderFrame(in.Mesh(), view, in.TF, options, SMPFor(), in.Result);
  });
  if (!ok)
  {
    vtkErrorMacro("Rendering failed (invalid view).");
    return;
  }
  const hvr::FrameStats& st = in.Result.Stats;
  if (st.Cells.Invalid > 0 && !in.WarnedInvalid)
  {
    vtkWarningMacro("Skipped " << st.Cells.Invalid << " tetrahedra: " << st.Cells.Degenerate
                               << " with zero volume, " << st.Cells.NonFinite
                               << " with non-finite coordinates or scalars, " << st.Cells.BadIds
                               << " with bad point ids.");
    in.WarnedInvalid = true;
  }

  // --- Blend into the render window (premultiplied colours over what is drawn).
  const double tDraw = Now();
  const size_t npix = static_cast<size_t>(width) * height;
  in.Image.resize(4 * npix);
  const float* src = in.Result.RGBA.data();
  for (size_t i = 0; i < 4 * npix; ++i)
  {
    const float v = src[i] * 255.f + 0.5f;
    in.Image[i] = static_cast<unsigned char>(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
  }
  if (in.Display && !ren->GetRenderWindow()->GetAbortRender())
  {
    int size[2] = { width, height };
    int origin[2] = { 0, 0 };
    // Drawn at the near plane: occlusion by opaque geometry is already in the image (the rays
    // stopped at the z-buffer), so the quad must not be depth-tested against it.
    in.Display->RenderTexture(vol, ren, size, size, size, origin, 1e-6f, in.Image.data());
  }
  in.DrawSeconds = Now() - tDraw;
  in.FrameSeconds = Now() - tStart - in.PrepareSeconds;

  hvr::FrameStats report = st;
  report.Phases.insert(report.Phases.begin(),
    { "setup", in.FrameSeconds - st.TotalSeconds - in.DrawSeconds });
  report.Phases.push_back({ "draw", in.DrawSeconds });
  report.TotalSeconds = in.FrameSeconds;
  in.JSON = hvr::StatsToJSON(report,
    { { "prepare_seconds", std::to_string(in.PrepareSeconds) },
      { "threads", std::to_string(in.Threads) },
      { "smp_backend", hvr::JSONString(in.Backend) } });
  in.Table = hvr::StatsTable(report);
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
}
