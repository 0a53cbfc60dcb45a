#include "HvrTiles.h"

#include <algorithm>

namespace hvr
{
std::vector<int> AssignTiles(const TileGrid& grid,
  const std::vector<double>& cost,
  int ranks,
  double areaWeight)
{
  const int n = grid.Count();
  std::vector<int> owner(n, 0);
  if (ranks <= 1 || n == 0)
  {
    return owner;
  }
  // Serpentine order keeps each run of blocks compact on screen.
  std::vector<int> order;
  order.reserve(n);
  for (int y = 0; y < grid.NY; ++y)
  {
    for (int i = 0; i < grid.NX; ++i)
    {
      const int x = (y % 2 == 0) ? i : grid.NX - 1 - i;
      order.push_back(y * grid.NX + x);
    }
  }
  std::vector<double> w(n);
  double total = 0;
  for (int k = 0; k < n; ++k)
  {
    const int b = order[k];
    const Rect r = grid.BlockRect(b);
    const double c = (b < static_cast<int>(cost.size()) ? std::max(0.0, cost[b]) : 0.0) +
      areaWeight * (r.X1 - r.X0) * (r.Y1 - r.Y0);
    w[k] = c;
    total += c;
  }
  // Greedy cut along the order: rank r ends where the running sum is closest to
  // (r + 1) / N of the total, keeping at least one block for every remaining rank.
  double acc = 0;
  int rank = 0;
  for (int k = 0; k < n; ++k)
  {
    if (rank < ranks - 1)
    {
      const double target = total * (rank + 1) / ranks;
      const bool mustCut = n - k <= ranks - 1 - rank; // the rest must give each rank one block
      const bool better = acc > 0 && (acc + w[k] - target) > (target - acc);
      if (mustCut || better)
      {
        ++rank;
      }
    }
    owner[order[k]] = rank;
    acc += w[k];
  }
  return owner;
}

Rect OwnedBounds(const TileGrid& grid, const std::vector<int>& owner, int rank)
{
  Rect r;
  r.X0 = grid.Width;
  r.Y0 = grid.Height;
  r.X1 = 0;
  r.Y1 = 0;
  for (int b = 0; b < grid.Count(); ++b)
  {
    if (owner[b] != rank)
    {
      continue;
    }
    const Rect q = grid.BlockRect(b);
    r.X0 = std::min(r.X0, q.X0);
    r.Y0 = std::min(r.Y0, q.Y0);
    r.X1 = std::max(r.X1, q.X1);
    r.Y1 = std::max(r.Y1, q.Y1);
  }
  if (r.X1 <= r.X0)
  {
    r = Rect();
  }
  return r;
}
} // namespace hvr
