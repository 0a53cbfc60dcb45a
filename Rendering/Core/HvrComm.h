// What the distributed scheme needs from a communicator, in plain C++. The VTK layer
// implements it on vtkMultiProcessController; tests implement it with threads.
// Every call is collective: every rank makes the same calls in the same order.
#ifndef HvrComm_h
#define HvrComm_h

#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{
enum class ReduceOp
{
  Min,
  Max,
  Sum
};

class Communicator
{
public:
  virtual ~Communicator() = default;
  virtual int Rank() const = 0;
  virtual int Size() const = 0;
  /// Element-wise reduction of n doubles over all ranks; every rank gets the result.
  virtual void AllReduce(double* values, int n, ReduceOp op) = 0;
  /// Direct send: out[d] goes to rank d (out.size() == Size(), out[Rank()] is delivered
  /// locally); in[s] receives what rank s sent. Returns false on a transport error.
  virtual bool Exchange(const std::vector<std::vector<uint8_t>>& out,
    std::vector<std::vector<uint8_t>>& in,
    std::string& error) = 0;
  /// Gathers each rank's buffer to `root` (all ranks if root < 0): all[s] from rank s.
  virtual void Gather(const std::vector<uint8_t>& mine,
    std::vector<std::vector<uint8_t>>& all,
    int root) = 0;
};

/// The single-process communicator.
class SelfCommunicator : public Communicator
{
public:
  int Rank() const override { return 0; }
  int Size() const override { return 1; }
  void AllReduce(double*, int, ReduceOp) override {}
  bool Exchange(const std::vector<std::vector<uint8_t>>& out,
    std::vector<std::vector<uint8_t>>& in,
    std::string&) override
  {
    in = out;
    return true;
  }
  void Gather(const std::vector<uint8_t>& mine,
    std::vector<std::vector<uint8_t>>& all,
    int) override
  {
    all.assign(1, mine);
  }
};
} // namespace hvr

#endif
