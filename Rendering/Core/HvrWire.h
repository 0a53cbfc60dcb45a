// Messages of the distributed scheme, as bytes: partial composites, large cells and image
// tiles, each behind a checked header (magic, version, kind, count, payload size).
//
// A partial travels in 20 bytes, pixel address included: pixel (uint32), its depth interval
// (two floats, the frame's normalized depth), premultiplied R, G, B and opacity as 16-bit
// fixed point (error <= 7.7e-6 per value). A large cell travels with its four vertices
// (view-independent world coordinates, doubles) and its four scalars (or one cell scalar repeated).
//
// Unpacking never trusts the bytes: a wrong magic, version or kind, a truncated payload, a
// count that does not match the size, a pixel outside the receiver's image or a depth
// interval outside [0, 1] (or NaN, or reversed) gives false and a message, never an
// out-of-bounds read.
#ifndef HvrWire_h
#define HvrWire_h

#include "HvrPartial.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{
enum class MessageKind : uint16_t
{
  Partials = 1,
  LargeCells = 2,
  Tile = 3,
  Stats = 4
};

struct WireHeader
{
  char Magic[4];
  uint16_t Version;
  uint16_t Kind;
  uint32_t Count;
  uint32_t Reserved;
  uint64_t PayloadBytes;
};
static_assert(sizeof(WireHeader) == 24, "wire header is 24 bytes");

constexpr uint16_t WireVersion = 1;
constexpr size_t WirePartialBytes = 20;
constexpr size_t WireCellBytes = 4 * 3 * 8 + 4 * 4;

struct PixelPartial
{
  uint32_t Pixel;
  Partial P;
};

struct LargeCell
{
  double Points[4][3];
  float Scalars[4];
};

using Bytes = std::vector<uint8_t>;

void PackPartials(const std::vector<PixelPartial>& partials, Bytes& out);
/// Appends to `out`. pixels: the receiver's image size (W*H).
bool UnpackPartials(const uint8_t* data,
  size_t size,
  int64_t pixels,
  std::vector<PixelPartial>& out,
  std::string& error);

void PackCells(const std::vector<LargeCell>& cells, Bytes& out);
bool UnpackCells(const uint8_t* data, size_t size, std::vector<LargeCell>& out, std::string& error);

/// An image region: rectangle [x0, x1) x [y0, y1) of premultiplied RGBA floats; only the
/// pixels with mask != 0 (one byte per pixel of the rectangle) are meaningful.
struct TileImage
{
  int X0 = 0, Y0 = 0, X1 = 0, Y1 = 0;
  std::vector<float> RGBA;
  std::vector<uint8_t> Mask;
};
void PackTile(const TileImage& tile, Bytes& out);
/// Checks the rectangle against the full image size W x H.
bool UnpackTile(const uint8_t* data,
  size_t size,
  int width,
  int height,
  TileImage& out,
  std::string& error);

/// A header for generic payloads (statistics).
void PackRaw(MessageKind kind, uint32_t count, const void* payload, size_t bytes, Bytes& out);
bool UnpackRaw(const uint8_t* data,
  size_t size,
  MessageKind kind,
  const uint8_t*& payload,
  size_t& bytes,
  uint32_t& count,
  std::string& error);
} // namespace hvr

#endif
