// The parallel-for the core runs on. The VTK layer passes one built on vtkSMPTools; tests
// and VTK-free tools can use the sequential or std::thread versions below.
#ifndef HvrParallel_h
#define HvrParallel_h

#include <cstdint>
#include <functional>

namespace hvr
{
/// f(begin, end) is called on disjoint sub-ranges of [0, n) that cover it, possibly from
/// several threads at once.
using RangeFunction = std::function<void(int64_t begin, int64_t end)>;
using ParallelFor = std::function<void(int64_t n, int64_t grain, const RangeFunction& f)>;

ParallelFor SequentialFor();
/// Dynamic scheduling over `threads` std::threads (threads <= 1: sequential).
ParallelFor ThreadFor(int threads);

/// oneTBB's parallel_for in an arena of `threads` threads (0: all), when the core was built
/// with TBB (HasTBB()); otherwise ThreadFor(threads).
ParallelFor TBBFor(int threads);
bool HasTBB();
} // namespace hvr

#endif
