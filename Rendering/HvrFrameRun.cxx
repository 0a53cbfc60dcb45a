#include "HvrFrameRun.h"

#include "vtkSMPTools.h"

#include "HvrControllerCommunicator.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace
{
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
} // namespace

bool HvrRunFrame(hvr::Frame& frame,
  const hvr::TetMesh& mesh,
  const hvr::View& view,
  const hvr::TransferFunction& tf,
  const hvr::FrameOptions& options,
  vtkMultiProcessController* controller,
  bool parallel,
  int threads,
  bool exchangeThroughMPI,
  hvr::FrameResult& result,
  HvrFrameRunInfo& info)
{
  bool ok = false;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ threads, ChooseBackend(), false },
    [&]()
    {
      info.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
      info.Backend = vtkSMPTools::GetBackend();
      hvr::SelfCommunicator self;
      HvrControllerCommunicator ranks(controller);
      ranks.SetUsePairwiseExchange(!exchangeThroughMPI);
      info.Exchange = !parallel ? "none" : (ranks.UsesMPI() ? "mpi" : "pairwise");
      hvr::Communicator& comm = parallel ? static_cast<hvr::Communicator&>(ranks) : self;
      // In parallel a rank that aborts also tells the others at once (HvrControllerCommunicator
      // notices, MPI only), so that they stop at their next check rather than at the end of
      // the sampling step they are in; the frame's agreement after each step is unchanged.
      hvr::FrameOptions o = options;
      if (parallel && options.Abort)
      {
        o.Abort = ranks.AbortCheck(options.Abort);
      }
      ok = frame.Render(mesh, view, tf, o, comm, SMPFor(threads), result);
      if (parallel && result.Aborted)
      {
        ranks.FinishAbortNotices(); // collective: every rank knows the frame was aborted
      }
    });
  return ok;
}
