// hvr::Communicator on a vtkMultiProcessController (the VTK glue's seam to the core's
// distributed frame). Direct send uses non-blocking MPI sends when the controller is a
// vtkMPIController (and VTK::ParallelMPI was found at build time, HVR_USE_MPI); other
// controllers, and any controller after SetUsePairwiseExchange(true), exchange pair by pair in
// a fixed global order of pairs, deadlock-free with blocking sends.
//
// Abort notices (MPI only, whatever the exchange): a rank whose render window asks to abort
// tells every other rank at once with a non-blocking message, and the others see it at their
// next abort check, so that they stop sampling too instead of finishing the step they are in
// (the frame's own agreement after each sampling step is what keeps the collective calls the
// same on every rank; the notices only make the stop prompt). Without MPI there are none.
#ifndef HvrControllerCommunicator_h
#define HvrControllerCommunicator_h

#include "HvrComm.h"
#include "vtkType.h" // for vtkIdType

#include <functional> // for std::function
#include <memory>     // for std::unique_ptr

class vtkMultiProcessController;

class HvrControllerCommunicator : public hvr::Communicator
{
public:
  explicit HvrControllerCommunicator(vtkMultiProcessController* controller);
  ~HvrControllerCommunicator() override;
  int Rank() const override;
  int Size() const override;
  void AllReduce(double* values, int n, hvr::ReduceOp op) override;
  bool Exchange(const std::vector<std::vector<uint8_t>>& out,
    std::vector<std::vector<uint8_t>>& in,
    std::string& error) override;
  void Gather(const std::vector<uint8_t>& mine,
    std::vector<std::vector<uint8_t>>& all,
    int root) override;

  /// Exchange through blocking sends in pairs even on MPI (the path of a VTK without MPI).
  void SetUsePairwiseExchange(bool on) { this->Pairwise = on; }
  /// Whether Exchange goes through MPI's non-blocking sends (else pair by pair).
  bool UsesMPI() const;

  /// @name Abort notices of one frame (no-ops without MPI).
  ///@{
  /// Tells every other rank, without waiting, that this rank stops the frame (once).
  void NotifyAbort();
  /// Whether another rank's notice has arrived (never blocks).
  bool AbortNotified();
  /// Collective, after a frame that every rank knows was aborted (FrameResult::Aborted is
  /// agreed): receives every notice sent during it and completes this rank's sends, so that
  /// none is left over for the next frame.
  void FinishAbortNotices();
  /// An abort check for the frame on this communicator: true once another rank's notice has
  /// arrived, or once `mine` (this rank's own check) asks to abort, which then tells the
  /// others (NotifyAbort). So the ranks stop at their next check rather than at the end of
  /// the sampling step they are in; the frame's agreement after each step is unchanged.
  std::function<bool()> AbortCheck(std::function<bool()> mine);
  ///@}

private:
  // Send out[d] where sizes[d] > 0 (as announced), receive in[s] as sized.
  bool ExchangeWithMPI(const std::vector<std::vector<uint8_t>>& out,
    const std::vector<vtkIdType>& sizes,
    std::vector<std::vector<uint8_t>>& in,
    std::string& error,
    bool& handled);
  bool ExchangePairwise(const std::vector<std::vector<uint8_t>>& out,
    const std::vector<vtkIdType>& sizes,
    std::vector<std::vector<uint8_t>>& in);
  static constexpr int Tag = 7734;
  static constexpr int NoticeTag = 7735;
  vtkMultiProcessController* C;
  bool Pairwise = false;
  struct Notices;
  std::unique_ptr<Notices> Abort;
};

#endif
