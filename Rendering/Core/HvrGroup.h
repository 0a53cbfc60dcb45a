// Grouping items by a key into contiguous runs (compressed sparse rows): the count /
// prefix-sum / scatter pattern of the frame (cells into bricks, ray segments into pixels,
// partial composites into pixels). Group g holds items[offsets[g] .. offsets[g + 1]).
#ifndef HvrGroup_h
#define HvrGroup_h

#include "HvrParallel.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace hvr
{
/// Fills offsets (groups + 1 entries) and items with what `emit` produces. emit(add) must call
/// add(group, item) for every item, with 0 <= group < groups, and make the same calls each time
/// it is run: it runs twice (count, then place). Items keep their emission order within a
/// group. `cursor` is scratch (kept by the caller so that repeated calls do not allocate).
template<class Item, class Emit>
void GroupBy(int64_t groups,
  const Emit& emit,
  std::vector<int64_t>& offsets,
  std::vector<Item>& items,
  std::vector<int64_t>& cursor)
{
  offsets.assign(static_cast<size_t>(groups) + 1, 0);
  emit([&](int64_t g, const Item&) { ++offsets[g + 1]; });
  for (int64_t g = 0; g < groups; ++g)
  {
    offsets[g + 1] += offsets[g];
  }
  items.resize(static_cast<size_t>(offsets[groups]));
  cursor.assign(offsets.begin(), offsets.end() - 1);
  emit([&](int64_t g, const Item& item) { items[cursor[g]++] = item; });
}

/// The same, with `visit(i, add)` called for the items i in [0, n) in parallel (add(group,
/// item) may be called any number of times per i). The order within a group is unspecified.
template<class Item, class Visit>
void ParallelGroupBy(const ParallelFor& pfor,
  int64_t n,
  int64_t grain,
  int64_t groups,
  const Visit& visit,
  std::vector<int64_t>& offsets,
  std::vector<Item>& items)
{
  std::unique_ptr<std::atomic<int64_t>[]> count(new std::atomic<int64_t>[groups + 1]);
  for (int64_t g = 0; g <= groups; ++g)
  {
    count[g].store(0, std::memory_order_relaxed);
  }
  pfor(n,
    grain,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        visit(
          i, [&](int64_t g, const Item&) { count[g + 1].fetch_add(1, std::memory_order_relaxed); });
      }
    });
  offsets.assign(static_cast<size_t>(groups) + 1, 0);
  for (int64_t g = 0; g < groups; ++g)
  {
    offsets[g + 1] = offsets[g] + count[g + 1].load(std::memory_order_relaxed);
    count[g].store(offsets[g], std::memory_order_relaxed);
  }
  items.resize(static_cast<size_t>(offsets[groups]));
  pfor(n,
    grain,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        visit(i,
          [&](int64_t g, const Item& item)
          { items[count[g].fetch_add(1, std::memory_order_relaxed)] = item; });
      }
    });
}
} // namespace hvr

#endif
