// hvr::Communicator on a vtkMultiProcessController (the VTK glue's seam to the core's
// distributed frame). Direct send uses non-blocking MPI sends when the controller is a
// vtkMPIController (and VTK::ParallelMPI was found at build time, HVR_USE_MPI); other
// controllers, and any controller after SetUsePairwiseExchange(true), exchange pair by pair in
// a fixed global order of pairs, deadlock-free with blocking sends.
#ifndef HvrControllerCommunicator_h
#define HvrControllerCommunicator_h

#include "HvrComm.h"
#include "vtkType.h" // for vtkIdType

class vtkMultiProcessController;

class HvrControllerCommunicator : public hvr::Communicator
{
public:
  explicit HvrControllerCommunicator(vtkMultiProcessController* controller);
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
  vtkMultiProcessController* C;
  bool Pairwise = false;
};

#endif
