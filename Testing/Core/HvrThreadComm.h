// An in-process hvr::Communicator: N ranks as threads, for testing the distributed scheme
// without MPI.
#ifndef HvrThreadComm_h
#define HvrThreadComm_h

#include "HvrComm.h"

#include <algorithm>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hvrtest
{
class ThreadWorld
{
public:
  explicit ThreadWorld(int n)
    : N(n)
    , Doubles(n)
    , Mail(n, std::vector<std::vector<uint8_t>>(n))
    , Slots(n)
  {
  }
  void Barrier()
  {
    std::unique_lock<std::mutex> lock(this->M);
    const int gen = this->Generation;
    if (++this->Arrived == this->N)
    {
      this->Arrived = 0;
      ++this->Generation;
      this->CV.notify_all();
    }
    else
    {
      this->CV.wait(lock, [&] { return this->Generation != gen; });
    }
  }
  int N;
  std::vector<std::vector<double>> Doubles;
  std::vector<std::vector<std::vector<uint8_t>>> Mail; // [from][to]
  std::vector<std::vector<uint8_t>> Slots;

private:
  std::mutex M;
  std::condition_variable CV;
  int Arrived = 0;
  int Generation = 0;
};

class ThreadComm : public hvr::Communicator
{
public:
  ThreadComm(ThreadWorld& w, int rank)
    : World(w)
    , Me(rank)
  {
  }
  int Rank() const override { return this->Me; }
  int Size() const override { return this->World.N; }
  void AllReduce(double* v, int n, hvr::ReduceOp op) override
  {
    this->World.Doubles[this->Me].assign(v, v + n);
    this->World.Barrier();
    for (int i = 0; i < n; ++i)
    {
      double r = this->World.Doubles[0][i];
      for (int s = 1; s < this->World.N; ++s)
      {
        const double x = this->World.Doubles[s][i];
        r = op == hvr::ReduceOp::Min ? std::min(r, x)
                                     : (op == hvr::ReduceOp::Max ? std::max(r, x) : r + x);
      }
      v[i] = r;
    }
    this->World.Barrier();
  }
  bool Exchange(const std::vector<std::vector<uint8_t>>& out,
    std::vector<std::vector<uint8_t>>& in,
    std::string&) override
  {
    for (int d = 0; d < this->World.N; ++d)
    {
      this->World.Mail[this->Me][d] =
        d < static_cast<int>(out.size()) ? out[d] : std::vector<uint8_t>();
      if (this->Corrupt)
      {
        this->Corrupt(this->Me, d, this->World.Mail[this->Me][d]);
      }
    }
    this->World.Barrier();
    in.assign(this->World.N, {});
    for (int s = 0; s < this->World.N; ++s)
    {
      in[s] = this->World.Mail[s][this->Me];
    }
    this->World.Barrier();
    return true;
  }
  void Gather(const std::vector<uint8_t>& mine,
    std::vector<std::vector<uint8_t>>& all,
    int root) override
  {
    this->World.Slots[this->Me] = mine;
    this->World.Barrier();
    if (root < 0 || root == this->Me)
    {
      all = this->World.Slots;
    }
    else
    {
      all.clear();
    }
    this->World.Barrier();
  }
  /// Test hook: may alter a message (from, to, bytes) before it is delivered.
  std::function<void(int, int, std::vector<uint8_t>&)> Corrupt;

private:
  ThreadWorld& World;
  int Me;
};

/// Runs f(rank, comm) on n threads and waits for them.
inline void RunRanks(int n,
  const std::function<void(int, ThreadComm&)>& f,
  const std::function<void(int, int, std::vector<uint8_t>&)>& corrupt = nullptr)
{
  ThreadWorld world(n);
  std::vector<std::thread> threads;
  for (int r = 0; r < n; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        ThreadComm comm(world, r);
        comm.Corrupt = corrupt;
        f(r, comm);
      });
  }
  for (auto& t : threads)
  {
    t.join();
  }
}
} // namespace hvrtest

#endif
