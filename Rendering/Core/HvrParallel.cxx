#include "HvrParallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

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
} // namespace hvr
