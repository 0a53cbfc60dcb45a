#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGridBase.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "HvrFrame.h"
#include "HvrFrameAgreement.h"
#include "HvrFrameObservers.h"
#include "HvrFrameQuality.h"
#include "HvrFrameReport.h"
#include "HvrFrameRun.h"
#include "HvrFrameSetup.h"
#include "HvrImageDraw.h"
#include "HvrInputBalance.h"
#include "HvrInputMesh.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkHybridUnstructuredVolumeMapper);
vtkCxxSetObjectMacro(vtkHybridUnstructuredVolumeMapper, Controller, vtkMultiProcessController);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

/// Where a frame goes: the viewport it covers, and whether it is drawn there with OpenGL.
struct vtkHybridUnstructuredVolumeMapper::FrameTarget
{
  int Width = 0, Height = 0;         ///< the viewport (this tile of it), pixels
  int X0 = 0, Y0 = 0;                ///< its lower left corner in the window (the z-buffer's)
  double Aspect = 1;                 ///< of the camera's projection
  vtkRenderWindow* Window = nullptr; ///< asked for aborts, the interactive rate; may be null
  bool OpenGL = false;               ///< drawn into Window (Render) or only kept (RenderImage)
};

/// What one frame is rendered with (the result of SetUpFrame).
struct vtkHybridUnstructuredVolumeMapper::FrameSetup
{
  int Width = 0, Height = 0;                 ///< the image rendered
  int ViewportWidth = 0, ViewportHeight = 0; ///< the viewport it is drawn over
  HvrFrameQuality Quality;
  hvr::View View;
  hvr::FrameOptions Options;
};

struct vtkHybridUnstructuredVolumeMapper::Internals
{
  HvrInputBalance Balance;
  HvrInputMesh Input;
  hvr::TransferFunction TF;
  hvr::Frame Frame;
  hvr::FrameResult Result;
  HvrImageDraw Display;
  std::vector<float> DepthLimit;
  HvrFrameFacts Facts;     ///< of the frame being rendered (its quality, viewport, ...)
  hvr::FrameCost LastCost; ///< of the last frame that ran to its end
  HvrFrameReport Report;
  bool WarnedInvalid = false;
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
  vtkDataSet* input = this->GetInput();
  const bool empty = !input || input->GetNumberOfPoints() <= 0;
  this->HasGlobalBounds =
    HvrReduceBounds(this->Controller, empty ? nullptr : input->GetBounds(), this->GlobalBounds);
  if (!this->HasGlobalBounds)
  {
    vtkMath::UninitializeBounds(this->GlobalBounds);
  }
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastParallelStatisticsTable()
{
  return this->Internal->Report.ParallelTable.c_str();
}

void vtkHybridUnstructuredVolumeMapper::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Internal->Display.ReleaseGraphicsResources(w);
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameStatistics()
{
  return this->Internal->Report.JSON.c_str();
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameStatisticsTable()
{
  return this->Internal->Report.Table.c_str();
}

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameSummary()
{
  return this->Internal->Report.Summary.c_str();
}

double vtkHybridUnstructuredVolumeMapper::GetLastFrameSeconds()
{
  return this->Internal->Facts.FrameSeconds;
}

vtkIdType vtkHybridUnstructuredVolumeMapper::GetLastNumberOfSamples()
{
  return static_cast<vtkIdType>(this->Internal->Result.Stats.Totals().Sampling.Samples);
}

vtkIdType vtkHybridUnstructuredVolumeMapper::GetLastNumberOfPartials()
{
  return static_cast<vtkIdType>(this->Internal->Result.Stats.Totals().Sampling.Partials);
}

bool vtkHybridUnstructuredVolumeMapper::GetLastFrameAborted()
{
  return !this->Internal->Report.JSON.empty() && this->Internal->Result.Aborted;
}

bool vtkHybridUnstructuredVolumeMapper::GetLastFrameInteractive()
{
  return !this->Internal->Report.JSON.empty() && this->Internal->Facts.Quality.Interactive;
}

double vtkHybridUnstructuredVolumeMapper::GetLastImageSampleDistance()
{
  return this->Internal->Facts.Quality.ImageSampleDistance;
}

HvrFrameQuality vtkHybridUnstructuredVolumeMapper::ChooseFrameQuality(vtkRenderWindow* window,
  bool parallel)
{
  HvrQualitySettings q;
  q.SamplesPerRay = this->SamplesPerRay;
  q.ImageSampleDistance = this->ImageSampleDistance;
  q.AutoAdjustSampleDistances = this->AutoAdjustSampleDistances;
  q.MinimumImageSampleDistance = this->MinimumImageSampleDistance;
  q.MaximumImageSampleDistance = this->MaximumImageSampleDistance;
  q.InteractiveUpdateRate = this->InteractiveUpdateRate;
  q.InteractiveSamplesPerRay = this->InteractiveSamplesPerRay;
  q.InteractiveFrameTime = this->InteractiveFrameTime;
  const double rate = window ? window->GetDesiredUpdateRate() : 0.0;
  return HvrChooseFrameQuality(
    q, rate, this->Internal->LastCost, parallel ? this->Controller : nullptr);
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

void vtkHybridUnstructuredVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  FrameTarget target;
  if (ren)
  {
    // The renderer's part of the current tile (the whole viewport unless a large image is
    // rendered in tiles), drawn over with OpenGL.
    ren->GetTiledSizeAndOrigin(&target.Width, &target.Height, &target.X0, &target.Y0);
    target.Aspect = ren->GetTiledAspectRatio();
    target.Window = ren->GetRenderWindow();
    target.OpenGL = true;
  }
  this->RenderTarget(ren, vol, target);
}

bool vtkHybridUnstructuredVolumeMapper::RenderImage(vtkRenderer* ren,
  vtkVolume* vol,
  int width,
  int height)
{
  FrameTarget target;
  target.Width = width;
  target.Height = height;
  target.Aspect = height > 0 ? static_cast<double>(width) / height : 1.0;
  target.Window = ren ? ren->GetRenderWindow() : nullptr; // asked for aborts only
  target.OpenGL = false;
  if (target.Window)
  {
    target.Window->SetAbortRender(0); // as vtkRenderWindow::Render does for each frame
  }
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->Update(); // what the renderer's geometry pass does for Render()
  }
  return this->RenderTarget(ren, vol, target) && !this->Internal->Result.Aborted;
}

bool vtkHybridUnstructuredVolumeMapper::RenderTarget(vtkRenderer* ren,
  vtkVolume* vol,
  const FrameTarget& target)
{
  const double tStart = Now();
  // The frame in ParaView's Timer Log (vtkTimerLog), its phases inserted by ReportFrame.
  vtkTimerLogScope frameEvent("Hybrid Volume: frame");
  Internals& in = *this->Internal;
  in.Report = HvrFrameReport();
  const bool parallel = this->Controller && this->Controller->GetNumberOfProcesses() > 1;
  if (!ren || !vol || !vol->GetProperty())
  {
    // Nothing collective can start without a renderer and a volume (they are the same on
    // every rank when the caller is correct).
    vtkErrorMacro("Render needs a renderer and a volume with a property.");
    return false;
  }
  // In parallel a rank without a usable piece still takes part (with an empty one), so that
  // the others render theirs; the error was reported when the input changed.
  FrameSetup setup;
  if ((!this->UpdateInput(vol, parallel) && !parallel) ||
    !this->SetUpFrame(ren, vol, target, parallel, setup))
  {
    return false;
  }
  // Progress and abort as VTK's unstructured-grid volume mappers do them (HvrFrameObservers).
  // The core asks both on this thread; it reports 1 itself before the image is drawn, which
  // is left to the end of the render. An abort on any rank stops the frame on every rank.
  HvrObserveFrame(this, target.Window, target.OpenGL, setup.Options);
  HvrReportProgress(this, target.Window, target.OpenGL, 0.0);
  const bool ran = this->RunFrame(setup, parallel);
  if (ran)
  {
    // An aborted frame has no image: nothing is drawn, and it is reported as aborted.
    // A reduced image is stretched bilinearly where this rank draws the whole picture; in
    // parallel each rank draws only its tiles, which filtering would blend across.
    if (target.OpenGL)
    {
      this->DrawImage(ren, setup.Width, setup.Height, !parallel);
    }
    this->ReportFrame(tStart);
  }
  HvrReportProgress(this, target.Window, target.OpenGL, 1.0);
  return ran;
}

bool vtkHybridUnstructuredVolumeMapper::UpdateInput(vtkVolume* vol, bool parallel)
{
  Internals& in = *this->Internal;
  HvrScalarSelection selection;
  selection.Vectors = this->VectorMode != DISABLED;
  selection.Magnitude = this->VectorMode == MAGNITUDE;
  selection.Component = this->VectorComponent;
  // In parallel, the pieces balanced first (collective; a no-op unless something changed).
  const HvrRedistribute mode = this->Redistribute == REDISTRIBUTE_ALWAYS
    ? HvrRedistribute::Always
    : (this->Redistribute == REDISTRIBUTE_NEVER ? HvrRedistribute::Never
                                                : HvrRedistribute::WhenUnbalanced);
  vtkUnstructuredGridBase* piece = in.Balance.Piece(this,
    this->GetInput(),
    parallel ? this->Controller : nullptr,
    mode,
    this->RedistributeImbalance,
    in.Facts.Balance);
  const bool usable = in.Input.Update(this, piece, selection, vol->GetMatrix());
  if (in.Input.RebuildSeconds() > 0)
  {
    in.WarnedInvalid = false;
  }
  return usable;
}

bool vtkHybridUnstructuredVolumeMapper::SetUpFrame(vtkRenderer* ren,
  vtkVolume* vol,
  const FrameTarget& target,
  bool parallel,
  FrameSetup& s)
{
  Internals& in = *this->Internal;
  s.ViewportWidth = target.Width;
  s.ViewportHeight = target.Height;
  s.Quality = this->ChooseFrameQuality(target.Window, parallel); // collective in parallel
  s.Width = hvr::ReducedImageSize(s.ViewportWidth, s.Quality.ImageSampleDistance);
  s.Height = hvr::ReducedImageSize(s.ViewportHeight, s.Quality.ImageSampleDistance);
  in.Facts.Quality = s.Quality;
  in.Facts.Viewport[0] = s.ViewportWidth;
  in.Facts.Viewport[1] = s.ViewportHeight;
  // In parallel the ranks agree on the image size and a usable camera, and reduce the
  // clipping and scalar ranges, before anything collective of the frame.
  double range[2];
  const bool hasRange = in.Input.ScalarRange(range);
  const HvrFrameView view = HvrAgreeOnView(this,
    ren->GetActiveCamera(),
    target.Aspect,
    s.Width,
    s.Height,
    s.ViewportWidth,
    s.ViewportHeight,
    hasRange ? range : nullptr,
    parallel ? this->Controller : nullptr);
  if (parallel)
  {
    this->UpdateGlobalBounds(); // so that the next frame's culling agrees on every rank
  }
  if (!view.Ok)
  {
    return false;
  }
  s.View = view.View;
  HvrTransferFunctionFromProperty(vol->GetProperty(),
    view.Range,
    this->TransferFunctionTableSize,
    this->IntegrationMode == EXACT,
    in.TF);
  this->SetFrameOptions(s);
  // Opaque geometry is in the z-buffer only where the frame is drawn with OpenGL.
  if (target.OpenGL && this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0 &&
    HvrDepthLimitFromZBuffer(ren,
      target.X0,
      target.Y0,
      s.ViewportWidth,
      s.ViewportHeight,
      view.ZBufferView,
      in.DepthLimit))
  {
    s.Options.Sampling.DepthLimit = in.DepthLimit.data();
  }
  return true;
}

void vtkHybridUnstructuredVolumeMapper::SetFrameOptions(FrameSetup& s)
{
  hvr::FrameOptions& o = s.Options;
  o.Sampling.SamplesPerRay = s.Quality.SamplesPerRay;
  o.AutoSamples.TargetError = this->TargetError;
  o.Sampling.TerminationOpacity = static_cast<float>(
    this->EarlyRayTerminationOpacity >= 1.0 ? 2.0 : this->EarlyRayTerminationOpacity);
  o.Sampling.TileSize = this->TileSize;
  o.Sampling.ChunkDepth = this->ChunkDepth;
  o.Sampling.Integration =
    this->IntegrationMode == EXACT ? hvr::Integration::Exact : hvr::Integration::Sampled;
  o.Mode = this->Mode == OBJECT_ORDER ? hvr::Mode::ObjectOrder : hvr::Mode::Hybrid;
  o.Threshold =
    this->Threshold >= VTK_DOUBLE_MAX ? std::numeric_limits<double>::infinity() : this->Threshold;
  o.CollectRank =
    this->ImageCollection == COLLECT_ON_ALL ? -1 : (this->ImageCollection == COLLECT_NONE ? -2 : 0);
}

bool vtkHybridUnstructuredVolumeMapper::RunFrame(const FrameSetup& s, bool parallel)
{
  Internals& in = *this->Internal;
  const bool ok = HvrRunFrame(in.Frame,
    in.Input.Mesh(),
    s.View,
    in.TF,
    s.Options,
    this->Controller,
    parallel,
    this->NumberOfThreads,
    this->ExchangeThroughMPI,
    in.Result,
    in.Facts.Run);
  if (!ok)
  {
    vtkErrorMacro("Rendering failed: " << in.Result.Error);
    return false;
  }
  if (!in.WarnedInvalid)
  {
    in.WarnedInvalid = HvrWarnAboutSkippedCells(this, in.Result.Stats.Mine());
  }
  return true;
}

void vtkHybridUnstructuredVolumeMapper::DrawImage(vtkRenderer* ren,
  int width,
  int height,
  bool smooth)
{
  // Premultiplied colours over what is drawn. Occlusion by opaque geometry is already in the
  // image (the rays stopped at the z-buffer), so it is blended without a depth test.
  Internals& in = *this->Internal;
  const double t0 = Now();
  const bool reduced = width != in.Facts.Viewport[0] || height != in.Facts.Viewport[1];
  if (!ren->GetRenderWindow()->GetAbortRender())
  {
    in.Display.DrawFloats(ren, width, height, in.Result.RGBA, smooth && reduced);
  }
  in.Facts.DrawSeconds = Now() - t0;
}

void vtkHybridUnstructuredVolumeMapper::ReportFrame(double tStart)
{
  Internals& in = *this->Internal;
  const double prepare = in.Input.RebuildSeconds() + in.Facts.Balance.Seconds;
  in.Facts.FrameSeconds = Now() - tStart - prepare;
  in.Facts.PrepareSeconds = prepare;
  in.Facts.Aborted = in.Result.Aborted;
  in.Report = HvrReportFrame(in.Result.Stats, in.Facts);
  if (!in.Result.Aborted)
  {
    in.LastCost =
      hvr::FrameCostFromStatistics(in.Report.Frame, in.Facts.Quality.ImageSampleDistance);
    in.LastCost.Interactive = in.Facts.Quality.Interactive;
  }
  HvrInsertTimerLogEvents(in.Report);
  if (this->LogStatistics)
  {
    HvrDisplayStatistics(in.Report, in.Result.Stats);
  }
}

void vtkHybridUnstructuredVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SamplesPerRay: " << this->SamplesPerRay
     << (this->SamplesPerRay == AUTOMATIC_SAMPLES ? " (automatic)" : "") << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "InteractiveUpdateRate: " << this->InteractiveUpdateRate << "\n";
  os << indent << "InteractiveSamplesPerRay: " << this->InteractiveSamplesPerRay << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "InteractiveFrameTime: " << this->InteractiveFrameTime << "\n";
  os << indent << "VectorMode: " << this->VectorMode << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "IntermixIntersectingGeometry: " << this->IntermixIntersectingGeometry << "\n";
  os << indent << "TransferFunctionTableSize: " << this->TransferFunctionTableSize << "\n";
  os << indent << "TileSize: " << this->TileSize << "\n";
  os << indent << "ChunkDepth: " << this->ChunkDepth << "\n";
  os << indent << "IntegrationMode: " << this->IntegrationMode << "\n";
  os << indent << "Mode: " << this->Mode << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "ImageCollection: " << this->ImageCollection << "\n";
  os << indent << "Redistribute: " << this->Redistribute << "\n";
  os << indent << "RedistributeImbalance: " << this->RedistributeImbalance << "\n";
  os << indent << "ExchangeThroughMPI: " << this->ExchangeThroughMPI << "\n";
  os << indent << "LogStatistics: " << this->LogStatistics << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
