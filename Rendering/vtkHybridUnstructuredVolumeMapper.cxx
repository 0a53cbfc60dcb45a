#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkOutputWindow.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGridBase.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "HvrControllerCommunicator.h"
#include "HvrFrame.h"
#include "HvrFrameQuality.h"
#include "HvrFrameSetup.h"
#include "HvrImageDraw.h"
#include "HvrInputMesh.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkHybridUnstructuredVolumeMapper);
vtkCxxSetObjectMacro(vtkHybridUnstructuredVolumeMapper, Controller, vtkMultiProcessController);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// hvr::ParallelFor on vtkSMPTools; for benchmarks, HVR_PARALLEL_FOR=tbb runs the frame's loops
// on oneTBB instead (hvr::TBBFor, when the core was built with it) with `threads` threads.
hvr::ParallelFor SMPFor(int threads)
{
  const char* choice = std::getenv("HVR_PARALLEL_FOR");
  if (choice && std::string(choice) == "tbb" && hvr::HasTBB())
  {
    return hvr::TBBFor(threads);
  }
  return [](int64_t n, int64_t grain, const hvr::RangeFunction& f)
  {
    if (n > 0)
    {
      vtkSMPTools::For(static_cast<vtkIdType>(0),
        static_cast<vtkIdType>(n),
        static_cast<vtkIdType>(std::max<int64_t>(1, grain)),
        [&f](vtkIdType b, vtkIdType e) { f(b, e); });
    }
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

// Runs an observer call (ProgressEvent, AbortCheckEvent) from inside the render so that the
// render goes on with the window's OpenGL context current and its state as VTK recorded it.
// An observer that paints leaves another context or framebuffer bound: ParaView's progress
// bar repaints itself at once (pqProgressWidget::updateUI), and Qt composes the window with
// an OpenGL context of its own, after which the image was drawn into the wrong framebuffer
// (the GUI showed the background only).
template<class F>
void KeepOpenGL(vtkRenderWindow* window, F&& call)
{
  vtkOpenGLRenderWindow* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  vtkOpenGLState* state = gl ? gl->GetState() : nullptr;
  if (state)
  {
    state->Push();
  }
  call();
  if (state)
  {
    if (!gl->IsCurrent())
    {
      gl->MakeCurrent();
    }
    state->Pop();
  }
}

// This rank's phases (setup, the frame's steps, draw) with seconds, the cell counts and
// samples, as lines of text.
std::string SummaryTable(const nlohmann::ordered_json& j)
{
  std::string o = "phase                 seconds\n";
  char line[200];
  for (const auto& p : j["phases"].items())
  {
    std::snprintf(line, sizeof(line), "  %-20s %10.4f\n", p.key().c_str(), p.value().get<double>());
    o += line;
  }
  std::snprintf(line, sizeof(line), "  %-20s %10.4f\n", "total", j["total_seconds"].get<double>());
  o += line;
  const auto& c = j["cells"];
  std::snprintf(line,
    sizeof(line),
    "cells: %lld total, %lld culled (frustum), %lld culled (opacity), %lld invalid, %lld "
    "sampled\n",
    c["total"].get<long long>(),
    c["culled_frustum"].get<long long>(),
    c["culled_opacity"].get<long long>(),
    c["invalid"].get<long long>(),
    c["sampled"].get<long long>());
  o += line;
  std::snprintf(line,
    sizeof(line),
    "samples: %lld (%d per ray), partials: %lld, peak sample storage: %.2f MiB\n",
    j["samples"].get<long long>(),
    j["samples_per_ray"].get<int>(),
    j["partials"].get<long long>(),
    j["peak_sample_bytes"].get<double>() / 1048576.0);
  o += line;
  if (j.value("aborted", false))
  {
    o += "aborted by the render window's abort check: nothing drawn\n";
  }
  return o;
}
// One line: time, cells, samples, ranks and load imbalance of the frame, and whether it was
// aborted.
std::string SummaryLine(const nlohmann::ordered_json& j)
{
  const auto& c = j["cells"];
  const int ranks = j["ranks"].get<int>();
  char line[300];
  std::snprintf(line,
    sizeof(line),
    "%.4f s, %lld tetrahedra (%lld sampled), %lld samples (%d per ray), %d x %d, %d %s, load "
    "imbalance %.3f",
    j["total_seconds"].get<double>(),
    c["total"].get<long long>(),
    c["sampled"].get<long long>(),
    j["samples"].get<long long>(),
    j["samples_per_ray"].get<int>(),
    j["image"][0].get<int>(),
    j["image"][1].get<int>(),
    ranks,
    ranks > 1 ? "ranks" : "rank",
    j["load_imbalance"].get<double>());
  std::string out = line;
  if (j.value("interactive", false))
  {
    std::snprintf(line,
      sizeof(line),
      ", interactive (1 ray per %.2f pixels across)",
      j["image_sample_distance"].get<double>());
    out += line;
  }
  return out + (j.value("aborted", false) ? ", aborted" : "");
}
} // namespace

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
  HvrInputMesh Input;
  hvr::TransferFunction TF;
  hvr::Frame Frame;
  hvr::FrameResult Result;
  HvrImageDraw Display;
  std::vector<unsigned char> Image;
  std::vector<float> DepthLimit;
  double DrawSeconds = 0;
  double FrameSeconds = 0;
  HvrFrameQuality Quality; ///< of the frame being rendered
  int Viewport[2] = { 0, 0 };
  hvr::FrameCost LastCost; ///< of the last frame that ran to its end
  int Threads = 0;
  std::string Backend;
  std::string Exchange = "none"; ///< "mpi", "pairwise" or "none" (one process)
  std::string JSON;
  std::string Table;
  std::string ParallelTable;
  std::string Summary;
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
  // Minima of (lo, -hi) per axis; an empty piece contributes nothing.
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
  std::copy(local, local + 6, global);
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1)
  {
    this->Controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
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

const char* vtkHybridUnstructuredVolumeMapper::GetLastFrameSummary()
{
  return this->Internal->Summary.c_str();
}

double vtkHybridUnstructuredVolumeMapper::GetLastFrameSeconds()
{
  return this->Internal->FrameSeconds;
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
  return !this->Internal->JSON.empty() && this->Internal->Result.Aborted;
}

bool vtkHybridUnstructuredVolumeMapper::GetLastFrameInteractive()
{
  return !this->Internal->JSON.empty() && this->Internal->Quality.Interactive;
}

double vtkHybridUnstructuredVolumeMapper::GetLastImageSampleDistance()
{
  return this->Internal->Quality.ImageSampleDistance;
}

HvrFrameQuality vtkHybridUnstructuredVolumeMapper::ChooseFrameQuality(vtkRenderer* ren,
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
  vtkRenderWindow* window = ren->GetRenderWindow();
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
  const double tStart = Now();
  // The frame in ParaView's Timer Log (vtkTimerLog), its phases inserted by ReportFrame.
  vtkTimerLogScope frameEvent("Hybrid Volume: frame");
  Internals& in = *this->Internal;
  in.JSON.clear();
  in.Table.clear();
  in.ParallelTable.clear();
  in.Summary.clear();
  const bool parallel = this->Controller && this->Controller->GetNumberOfProcesses() > 1;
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
  }
  int cellFlag = -1;
  vtkDataArray* scalars = input
    ? vtkAbstractMapper::GetScalars(
        input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag)
    : nullptr;
  HvrScalarSelection selection;
  selection.Vectors = this->VectorMode != DISABLED;
  selection.Magnitude = this->VectorMode == MAGNITUDE;
  selection.Component = this->VectorComponent;
  const bool usable =
    in.Input.Update(this, input, scalars, cellFlag, selection, vol->GetMatrix(), this->ArrayName);
  if (in.Input.RebuildSeconds() > 0)
  {
    in.WarnedInvalid = false;
  }
  // In parallel a rank without a usable piece still takes part (with an empty one), so that
  // the others render theirs; the error was reported when the input changed.
  if (!usable && !parallel)
  {
    return;
  }
  FrameSetup setup;
  if (!this->SetUpFrame(ren, vol, parallel, setup))
  {
    return;
  }
  // Progress and abort as VTK's unstructured-grid volume mappers do them: ProgressEvent
  // (UpdateProgress) from 0 as the frame starts to 1 once it is over, drawn or not, and the
  // render window's CheckAbortStatus() (which fires AbortCheckEvent) between chunks of work.
  // The core asks both on this thread; it reports 1 itself before the image is drawn, which
  // is left to the end of Render. An abort on any rank stops the frame on every rank.
  // The observers run in the middle of the render (between waves, with no OpenGL work of
  // the mapper under way); KeepOpenGL gives the rest of it the window's context and state back.
  vtkRenderWindow* window = ren->GetRenderWindow();
  auto progress = [this, window](double f)
  { KeepOpenGL(window, [this, f]() { this->UpdateProgress(f); }); };
  setup.Options.Progress = [progress](double f)
  {
    if (f < 1.0)
    {
      progress(f);
    }
  };
  setup.Options.Abort = [window]()
  {
    bool abort = false;
    KeepOpenGL(window, [window, &abort]() { abort = window && window->CheckAbortStatus() != 0; });
    return abort;
  };
  progress(0.0);
  if (this->RunFrame(setup, parallel))
  {
    // An aborted frame has no image: nothing is drawn, and it is reported as aborted.
    // A reduced image is stretched bilinearly where this rank draws the whole picture; in
    // parallel each rank draws only its tiles, which filtering would blend across.
    this->DrawImage(ren, setup.Width, setup.Height, !parallel);
    this->ReportFrame(tStart);
  }
  progress(1.0);
}

bool vtkHybridUnstructuredVolumeMapper::SetUpFrame(vtkRenderer* ren,
  vtkVolume* vol,
  bool parallel,
  FrameSetup& s)
{
  Internals& in = *this->Internal;
  int x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&s.ViewportWidth, &s.ViewportHeight, &x0, &y0);
  s.Quality = this->ChooseFrameQuality(ren, parallel); // collective in parallel
  s.Width = hvr::ReducedImageSize(s.ViewportWidth, s.Quality.ImageSampleDistance);
  s.Height = hvr::ReducedImageSize(s.ViewportHeight, s.Quality.ImageSampleDistance);
  in.Quality = s.Quality;
  in.Viewport[0] = s.ViewportWidth;
  in.Viewport[1] = s.ViewportHeight;
  // The camera's own matrices for this tile of the viewport; the z-buffer is converted with
  // this rank's projection as it is.
  HvrCameraMatrices matrices;
  std::string cameraError;
  hvr::View zview;
  const bool viewOk = HvrViewFromRenderer(ren, s.Width, s.Height, matrices, zview, cameraError);
  double depth[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  if (viewOk)
  {
    depth[0] = zview.NearDepth();
    depth[1] = zview.FarDepth();
  }
  double range[2];
  if (!in.Input.ScalarRange(range))
  {
    range[0] = VTK_DOUBLE_MAX;
    range[1] = -VTK_DOUBLE_MAX;
  }
  // In parallel the ranks agree on the image size and a usable camera, and reduce the
  // clipping and scalar ranges, before anything collective of the frame. Every rank must
  // sample the same positions: equal cameras give equal matrices, but each rank may have
  // reset its clipping range to its own piece (plain VTK; ParaView gives every rank the
  // range of the global bounds). If the ranges differ, every rank replaces its depth mapping
  // with the union of them, computed the same way on every rank.
  bool agreed = true;
  bool sameDepth = true;
  if (parallel)
  {
    double agree[11] = { viewOk ? 1.0 : 0.0,
      static_cast<double>(s.ViewportWidth),
      -static_cast<double>(s.ViewportWidth),
      static_cast<double>(s.ViewportHeight),
      -static_cast<double>(s.ViewportHeight),
      depth[0],
      -depth[1],
      viewOk ? -depth[0] : VTK_DOUBLE_MAX,
      viewOk ? depth[1] : VTK_DOUBLE_MAX,
      range[0],
      -range[1] };
    double out[11];
    this->Controller->AllReduce(agree, out, 11, vtkCommunicator::MIN_OP);
    agreed = out[1] == -out[2] && out[3] == -out[4];
    sameDepth = out[5] == -out[7] && -out[6] == out[8];
    depth[0] = out[5];
    depth[1] = -out[6];
    range[0] = out[9];
    range[1] = -out[10];
    this->UpdateGlobalBounds(); // so that the next frame's culling agrees on every rank
    if (agreed && out[0] == 0.0 && viewOk && s.Width > 0 && s.Height > 0)
    {
      vtkErrorMacro("Another rank cannot render this frame; nothing is rendered.");
      return false;
    }
  }
  if (s.Width <= 0 || s.Height <= 0)
  {
    vtkWarningMacro(
      "Zero-size viewport (" << s.Width << " x " << s.Height << "): nothing to render.");
    return false;
  }
  if (!viewOk)
  {
    vtkErrorMacro("Cannot render this camera: " << cameraError << ".");
    return false;
  }
  if (!agreed)
  {
    vtkErrorMacro("The ranks disagree on the viewport size; nothing is rendered.");
    return false;
  }
  if (!(range[0] <= range[1]))
  {
    range[0] = 0; // no finite scalar anywhere: any table will do
    range[1] = 1;
  }
  s.View = zview;
  if (!sameDepth && !HvrViewWithDepthRange(matrices, s.Width, s.Height, depth[0], depth[1], s.View))
  {
    // Cannot happen for valid views (the union of their ranges is valid); the frame goes on
    // (it is collective) with this rank's own range.
    vtkWarningMacro("The ranks' clipping ranges cannot be joined ("
      << depth[0] << " .. " << depth[1] << "); rendering with this rank's own.");
    s.View = zview;
  }
  HvrTransferFunctionFromProperty(vol->GetProperty(),
    range,
    this->TransferFunctionTableSize,
    this->IntegrationMode == EXACT,
    in.TF);
  hvr::FrameOptions& o = s.Options;
  o.Sampling.SamplesPerRay = s.Quality.SamplesPerRay;
  o.AutoSamples.TargetError = this->TargetError;
  o.Sampling.TerminationOpacity = static_cast<float>(
    this->EarlyRayTerminationOpacity >= 1.0 ? 2.0 : this->EarlyRayTerminationOpacity);
  o.Sampling.TileSize = this->TileSize;
  o.Sampling.ChunkDepth = this->ChunkDepth;
  o.Sampling.Integration =
    this->IntegrationMode == EXACT ? hvr::Integration::Exact : hvr::Integration::Sampled;
  if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0 &&
    HvrDepthLimitFromZBuffer(ren, x0, y0, s.ViewportWidth, s.ViewportHeight, zview, in.DepthLimit))
  {
    o.Sampling.DepthLimit = in.DepthLimit.data();
  }
  o.Mode = this->Mode == OBJECT_ORDER ? hvr::Mode::ObjectOrder : hvr::Mode::Hybrid;
  o.Threshold =
    this->Threshold >= VTK_DOUBLE_MAX ? std::numeric_limits<double>::infinity() : this->Threshold;
  o.CollectRank =
    this->ImageCollection == COLLECT_ON_ALL ? -1 : (this->ImageCollection == COLLECT_NONE ? -2 : 0);
  return true;
}

bool vtkHybridUnstructuredVolumeMapper::RunFrame(const FrameSetup& s, bool parallel)
{
  Internals& in = *this->Internal;
  const hvr::TetMesh mesh = in.Input.Mesh();
  bool ok = false;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ this->NumberOfThreads, ChooseBackend(), false },
    [&]()
    {
      in.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
      in.Backend = vtkSMPTools::GetBackend();
      hvr::SelfCommunicator self;
      HvrControllerCommunicator ranks(this->Controller);
      ranks.SetUsePairwiseExchange(!this->ExchangeThroughMPI);
      in.Exchange = !parallel ? "none" : (ranks.UsesMPI() ? "mpi" : "pairwise");
      hvr::Communicator& comm = parallel ? static_cast<hvr::Communicator&>(ranks) : self;
      // In parallel a rank that aborts also tells the others at once (HvrControllerCommunicator
      // notices, MPI only), so that they stop at their next check rather than at the end of
      // the sampling step they are in; the frame's agreement after each step is unchanged.
      hvr::FrameOptions options = s.Options;
      if (parallel && s.Options.Abort)
      {
        options.Abort = [&ranks, &s]()
        {
          if (ranks.AbortNotified())
          {
            return true;
          }
          if (s.Options.Abort())
          {
            ranks.NotifyAbort();
            return true;
          }
          return false;
        };
      }
      ok = in.Frame.Render(
        mesh, s.View, in.TF, options, comm, SMPFor(this->NumberOfThreads), in.Result);
      if (parallel && in.Result.Aborted)
      {
        ranks.FinishAbortNotices(); // collective: every rank knows the frame was aborted
      }
    });
  if (!ok)
  {
    vtkErrorMacro("Rendering failed: " << in.Result.Error);
    return false;
  }
  const hvr::RankStatistics& mine = in.Result.Stats.Mine();
  const hvr::AssessStats& cells = mine.Cells;
  if ((cells.Invalid > 0 || mine.OverlappingPartials > 0) && !in.WarnedInvalid)
  {
    if (cells.Invalid > 0)
    {
      vtkWarningMacro("Skipped " << cells.Invalid << " tetrahedra: " << cells.Degenerate
                                 << " with zero volume, " << cells.NonFinite
                                 << " with non-finite coordinates or scalars, " << cells.BadIds
                                 << " with bad point ids.");
    }
    if (mine.OverlappingPartials > 0)
    {
      vtkWarningMacro(<< mine.OverlappingPartials
                      << " partial composites overlapped others of their pixel: the mesh has "
                         "overlapping or duplicate cells, whose samples are composited twice.");
    }
    in.WarnedInvalid = true;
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
  const size_t n = 4 * static_cast<size_t>(width) * height;
  const std::vector<float>& src = in.Result.RGBA;
  in.Image.resize(n);
  for (size_t i = 0; i < n && src.size() == n; ++i)
  {
    const float v = src[i] * 255.f + 0.5f;
    in.Image[i] = static_cast<unsigned char>(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
  }
  if (src.size() == n && !ren->GetRenderWindow()->GetAbortRender())
  {
    const bool reduced = width != in.Viewport[0] || height != in.Viewport[1];
    in.Display.Draw(ren, width, height, in.Image.data(), smooth && reduced);
  }
  in.DrawSeconds = Now() - t0;
}

void vtkHybridUnstructuredVolumeMapper::ReportFrame(double tStart)
{
  Internals& in = *this->Internal;
  in.FrameSeconds = Now() - tStart - in.Input.RebuildSeconds();
  nlohmann::ordered_json frame = hvr::StatisticsJSON(in.Result.Stats);
  const double known = frame["total_seconds"].get<double>();
  nlohmann::ordered_json phases;
  phases["setup"] = in.FrameSeconds - known - in.DrawSeconds;
  phases.update(frame["phases"]);
  phases["draw"] = in.DrawSeconds;
  frame["phases"] = phases;
  frame["total_seconds"] = in.FrameSeconds;
  frame["prepare_seconds"] = in.Input.RebuildSeconds();
  frame["threads"] = in.Threads;
  frame["smp_backend"] = in.Backend;
  frame["exchange"] = in.Exchange;
  frame["aborted"] = in.Result.Aborted;
  frame["interactive"] = in.Quality.Interactive;
  frame["image_sample_distance"] = in.Quality.ImageSampleDistance;
  frame["viewport"] = { in.Viewport[0], in.Viewport[1] };
  if (!in.Result.Aborted)
  {
    in.LastCost = hvr::FrameCostFromStatistics(frame, in.Quality.ImageSampleDistance);
    in.LastCost.Interactive = in.Quality.Interactive;
  }
  in.JSON = frame.dump(2) + "\n";
  in.Table = SummaryTable(frame);
  in.ParallelTable = hvr::StatisticsTable(in.Result.Stats);
  in.Summary = SummaryLine(frame);
  // The steps were timed by the core: their durations go into this process's timer log,
  // inside the frame's event (ParaView's Timer Log shows every process's, pvserver ranks
  // too), then the frame's summary.
  if (frame["prepare_seconds"].get<double>() > 0)
  {
    vtkTimerLog::InsertTimedEvent(
      "Hybrid Volume: prepare input", frame["prepare_seconds"].get<double>(), 0);
  }
  for (const auto& p : frame["phases"].items())
  {
    vtkTimerLog::InsertTimedEvent(
      ("Hybrid Volume: " + p.key()).c_str(), p.value().get<double>(), 0);
  }
  vtkTimerLog::InsertTimedEvent(
    ("Hybrid Volume: summary: " + in.Summary).c_str(), in.FrameSeconds, 0);
  if (this->LogStatistics && in.Result.Stats.Rank == 0)
  {
    // The per-rank table only in parallel: on one process it repeats the phases.
    const bool parallel = in.Result.Stats.PerRank.size() > 1;
    vtkOutputWindowDisplayText(
      (in.Table + (parallel ? "\n" + in.ParallelTable : std::string())).c_str());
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
  os << indent << "ExchangeThroughMPI: " << this->ExchangeThroughMPI << "\n";
  os << indent << "LogStatistics: " << this->LogStatistics << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
