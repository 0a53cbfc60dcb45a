// One frame of the core run on this process's threads and, in parallel, on the ranks of a
// vtkMultiProcessController (VTK glue): the thread layer on vtkSMPTools, the communicator on
// the controller.
#ifndef HvrFrameRun_h
#define HvrFrameRun_h

#include "HvrFrame.h"

#include <string>

class vtkMultiProcessController;

/// How a frame ran.
struct HvrFrameRunInfo
{
  int Threads = 0;               ///< vtkSMPTools's estimated number of threads
  std::string Backend;           ///< the vtkSMPTools backend
  std::string Exchange = "none"; ///< "mpi", "pairwise" or "none" (one process)
};

/// frame.Render(...) in a vtkSMPTools scope of `threads` (0: the backend's default) on the
/// backend chosen as: the user's if they made one (VTK_SMP_BACKEND_IN_USE in the
/// environment, or a backend other than Sequential set in code), else a parallel backend
/// compiled into this VTK (TBB, else STDThread; the default backend of Debian's VTK is
/// Sequential). With `parallel` true, on the ranks of `controller` (HvrControllerCommunicator;
/// pair by pair unless `exchangeThroughMPI`), where a rank that aborts also tells the others
/// at once (MPI only) and the notices are settled after an aborted frame; else on this
/// process alone. Returns what frame.Render returns.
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
  HvrFrameRunInfo& info);

#endif
