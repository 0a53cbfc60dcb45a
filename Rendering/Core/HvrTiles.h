// Image tiles and their owners (paper section 3.4): the image is cut into square blocks of
// B pixels (the sampler's tile size), and the blocks are dealt to the ranks as contiguous runs
// of a serpentine (boustrophedon) order so that each run holds about 1/N of the estimated
// image-order work, not just 1/N of the area. Every rank computes the same assignment from
// the same (globally reduced) costs.
#ifndef HvrTiles_h
#define HvrTiles_h

#include "HvrSampler.h"

#include <algorithm>
#include <vector>

namespace hvr
{
/// The tile edge (pixels) the sampler and the tile assignment use for a requested size.
inline int TileEdge(int requested)
{
  return std::max(4, std::min(requested, 256));
}

struct TileGrid
{
  int Width = 0, Height = 0, Block = 32;
  int NX = 0, NY = 0;
  void Set(int w, int h, int block)
  {
    this->Width = w;
    this->Height = h;
    this->Block = block;
    this->NX = (w + block - 1) / block;
    this->NY = (h + block - 1) / block;
  }
  int Count() const { return this->NX * this->NY; }
  int BlockOf(int px, int py) const { return (py / this->Block) * this->NX + px / this->Block; }
  Rect BlockRect(int b) const
  {
    Rect r;
    r.X0 = (b % this->NX) * this->Block;
    r.Y0 = (b / this->NX) * this->Block;
    r.X1 = std::min(this->Width, r.X0 + this->Block);
    r.Y1 = std::min(this->Height, r.Y0 + this->Block);
    return r;
  }
};

inline TileGrid MakeTileGrid(int width, int height, int block)
{
  TileGrid g;
  g.Set(width, height, block);
  return g;
}

/// Owner rank of every block: contiguous runs of the serpentine order with balanced cost.
/// Each block also costs its area times `areaWeight` (so empty regions still spread).
std::vector<int> AssignTiles(const TileGrid& grid,
  const std::vector<double>& cost,
  int ranks,
  double areaWeight);

/// Bounding rectangle of the blocks owned by `rank` (empty if none).
Rect OwnedBounds(const TileGrid& grid, const std::vector<int>& owner, int rank);
} // namespace hvr

#endif
