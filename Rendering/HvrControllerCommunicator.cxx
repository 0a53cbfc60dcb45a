#include "HvrControllerCommunicator.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"
#include "vtkType.h"

#if HVR_USE_MPI
#include "vtkMPICommunicator.h"
#endif

#include <algorithm>
#include <vector>

#if HVR_USE_MPI
namespace
{
const int NoticeValue = 1; // the notices' message: static, so that it outlives any send
}
#endif

struct HvrControllerCommunicator::Notices
{
  bool Sent = false;    ///< this rank told the others
  bool Arrived = false; ///< another rank's notice is waiting
#if HVR_USE_MPI
  vtkMPICommunicator* MPI = nullptr;
  std::vector<vtkMPICommunicator::Request> Requests;
#endif
};

HvrControllerCommunicator::HvrControllerCommunicator(vtkMultiProcessController* controller)
  : C(controller)
  , Abort(new Notices)
{
#if HVR_USE_MPI
  // No controller (a serial program without a global one): the communicator is not used.
  this->Abort->MPI =
    controller ? vtkMPICommunicator::SafeDownCast(controller->GetCommunicator()) : nullptr;
#endif
}

HvrControllerCommunicator::~HvrControllerCommunicator() = default;

void HvrControllerCommunicator::NotifyAbort()
{
#if HVR_USE_MPI
  Notices& a = *this->Abort;
  if (!a.MPI || a.Sent)
  {
    return;
  }
  a.Sent = true;
  const int n = this->Size(), me = this->Rank();
  a.Requests.resize(static_cast<size_t>(std::max(0, n - 1)));
  size_t k = 0;
  for (int d = 0; d < n; ++d)
  {
    if (d != me)
    {
      a.MPI->NoBlockSend(&NoticeValue, 1, d, NoticeTag, a.Requests[k++]);
    }
  }
#endif
}

bool HvrControllerCommunicator::AbortNotified()
{
#if HVR_USE_MPI
  Notices& a = *this->Abort;
  const int n = this->Size(), me = this->Rank();
  for (int s = 0; a.MPI && !a.Arrived && s < n; ++s)
  {
    // Twice: an MPI_Iprobe that finds nothing makes progress only afterwards (Open MPI's ob1
    // matches, then progresses), so a notice that has just arrived is seen by the next one.
    for (int k = 0; s != me && k < 2 && !a.Arrived; ++k)
    {
      int flag = 0, from = -1;
      a.Arrived = a.MPI->Iprobe(s, NoticeTag, &flag, &from) && flag;
    }
  }
  return a.Arrived;
#else
  return false;
#endif
}

void HvrControllerCommunicator::FinishAbortNotices()
{
#if HVR_USE_MPI
  Notices& a = *this->Abort;
  if (!a.MPI)
  {
    return;
  }
  // Who sent, so that every notice is received exactly once (they may still be on the way).
  const int n = this->Size(), me = this->Rank();
  std::vector<int> sent(n, 0), all(n, 0);
  sent[me] = a.Sent ? 1 : 0;
  this->C->AllReduce(sent.data(), all.data(), n, vtkCommunicator::MAX_OP);
  for (int s = 0; s < n; ++s)
  {
    if (s != me && all[s])
    {
      int value = 0;
      this->C->Receive(&value, 1, s, NoticeTag);
    }
  }
  if (!a.Requests.empty())
  {
    a.MPI->WaitAll(static_cast<int>(a.Requests.size()), a.Requests.data());
  }
  a.Requests.clear();
  a.Sent = false;
  a.Arrived = false;
#endif
}

std::function<bool()> HvrControllerCommunicator::AbortCheck(std::function<bool()> mine)
{
  return [this, mine]()
  {
    if (this->AbortNotified())
    {
      return true;
    }
    if (mine())
    {
      this->NotifyAbort();
      return true;
    }
    return false;
  };
}

bool HvrControllerCommunicator::UsesMPI() const
{
#if HVR_USE_MPI
  return !this->Pairwise && vtkMPICommunicator::SafeDownCast(this->C->GetCommunicator());
#else
  return false;
#endif
}

int HvrControllerCommunicator::Rank() const
{
  return this->C->GetLocalProcessId();
}

int HvrControllerCommunicator::Size() const
{
  return this->C->GetNumberOfProcesses();
}

void HvrControllerCommunicator::AllReduce(double* v, int n, hvr::ReduceOp op)
{
  std::vector<double> out(n);
  const int o = op == hvr::ReduceOp::Min
    ? vtkCommunicator::MIN_OP
    : (op == hvr::ReduceOp::Max ? vtkCommunicator::MAX_OP : vtkCommunicator::SUM_OP);
  this->C->AllReduce(v, out.data(), n, o);
  std::copy(out.begin(), out.end(), v);
}

bool HvrControllerCommunicator::Exchange(const std::vector<std::vector<uint8_t>>& out,
  std::vector<std::vector<uint8_t>>& in,
  std::string& error)
{
  const int n = this->Size(), me = this->Rank();
  // Every rank learns what it receives from whom. A message that cannot be sent (over 2 GiB
  // for MPI's int counts) is announced as empty, so that nobody waits for it; the frame then
  // fails on every rank through its verdict.
  bool ok = true;
  std::vector<vtkIdType> mine(n), all(static_cast<size_t>(n) * n);
  for (int d = 0; d < n; ++d)
  {
    const bool tooBig = out[d].size() > static_cast<size_t>(VTK_INT_MAX);
    if (tooBig && d != me)
    {
      error = "a message of " + std::to_string(out[d].size()) + " bytes to rank " +
        std::to_string(d) + " (more than 2 GiB)";
      ok = false;
    }
    mine[d] = tooBig && d != me ? 0 : static_cast<vtkIdType>(out[d].size());
  }
  this->C->AllGather(mine.data(), all.data(), n);
  in.assign(n, {});
  for (int s = 0; s < n; ++s)
  {
    in[s].resize(static_cast<size_t>(all[static_cast<size_t>(s) * n + me]));
  }
  in[me] = out[me];
  bool handled = false;
  const bool received = this->ExchangeWithMPI(out, mine, in, error, handled);
  ok = (handled ? received : this->ExchangePairwise(out, mine, in)) && ok;
  if (!ok && error.empty())
  {
    error = "a receive failed";
  }
  return ok;
}

bool HvrControllerCommunicator::ExchangeWithMPI(const std::vector<std::vector<uint8_t>>& out,
  const std::vector<vtkIdType>& sizes,
  std::vector<std::vector<uint8_t>>& in,
  std::string& error,
  bool& handled)
{
  handled = false;
#if HVR_USE_MPI
  if (!this->UsesMPI())
  {
    return false;
  }
  vtkMPICommunicator* mpi = vtkMPICommunicator::SafeDownCast(this->C->GetCommunicator());
  handled = true;
  const int n = this->Size(), me = this->Rank();
  std::vector<vtkMPICommunicator::Request> req(n);
  int nreq = 0;
  for (int d = 0; d < n; ++d)
  {
    if (d != me && sizes[d] > 0)
    {
      mpi->NoBlockSend(reinterpret_cast<const char*>(out[d].data()),
        static_cast<int>(sizes[d]),
        d,
        Tag,
        req[nreq++]);
    }
  }
  bool ok = true;
  for (int s = 0; s < n; ++s)
  {
    if (s != me && !in[s].empty())
    {
      ok = this->C->Receive(
             reinterpret_cast<char*>(in[s].data()), static_cast<vtkIdType>(in[s].size()), s, Tag) !=
          0 &&
        ok;
    }
  }
  if (nreq)
  {
    mpi->WaitAll(nreq, req.data());
  }
  if (!ok)
  {
    error = "an MPI receive failed";
  }
  return ok;
#else
  (void)out;
  (void)sizes;
  (void)in;
  (void)error;
  return false;
#endif
}

bool HvrControllerCommunicator::ExchangePairwise(const std::vector<std::vector<uint8_t>>& out,
  const std::vector<vtkIdType>& sizes,
  std::vector<std::vector<uint8_t>>& in)
{
  // Pairs (a, b), a < b, in one global order: the lower rank sends first.
  const int n = this->Size(), me = this->Rank();
  bool ok = true;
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
        if (sizes[other] > 0)
        {
          this->C->Send(reinterpret_cast<const char*>(out[other].data()), sizes[other], other, Tag);
        }
      };
      auto receive = [&]()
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
        receive();
      }
      else
      {
        receive();
        send();
      }
    }
  }
  return ok;
}

void HvrControllerCommunicator::Gather(const std::vector<uint8_t>& mine,
  std::vector<std::vector<uint8_t>>& all,
  int root)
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
