#include "HvrParallel.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#if HVR_USE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace hvr
{
ParallelFor SequentialFor()
{
  return [](int64_t n, int64_t, const RangeFunction& f)
  {
    if (n > 0)
    {
      f(0, n);
    }
  };
}

ParallelFor ThreadFor(int threads)
{
  if (threads <= 1)
  {
    return SequentialFor();
  }
  return [threads](int64_t n, int64_t grain, const RangeFunction& f)
  {
    if (n <= 0)
    {
      return;
    }
    grain = std::max<int64_t>(1, grain);
    std::atomic<int64_t> next(0);
    auto work = [&]()
    {
      for (;;)
      {
        const int64_t b = next.fetch_add(grain);
        if (b >= n)
        {
          return;
        }
        f(b, std::min(n, b + grain));
      }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
    {
      pool.emplace_back(work);
    }
    work();
    for (auto& t : pool)
    {
      t.join();
    }
  };
}

bool HasTBB()
{
  return HVR_USE_TBB != 0;
}

ParallelFor TBBFor(int threads)
{
#if HVR_USE_TBB
  const int automatic = tbb::task_arena::automatic; // a copy: the member has no definition
  auto arena = std::make_shared<tbb::task_arena>(threads > 0 ? threads : automatic);
  return [arena](int64_t n, int64_t grain, const RangeFunction& f)
  {
    if (n <= 0)
    {
      return;
    }
    arena->execute(
      [&]()
      {
        tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, std::max<int64_t>(1, grain)),
          [&](const tbb::blocked_range<int64_t>& r) { f(r.begin(), r.end()); });
      });
  };
#else
  return ThreadFor(threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
#endif
}
} // namespace hvr
