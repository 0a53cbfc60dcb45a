#include "HvrWire.h"

#include <cmath>
#include <cstring>

namespace hvr
{
namespace
{
void PutHeader(MessageKind kind, uint32_t count, uint64_t payload, Bytes& out)
{
  WireHeader h;
  std::memcpy(h.Magic, "HVR1", 4);
  h.Version = WireVersion;
  h.Kind = static_cast<uint16_t>(kind);
  h.Count = count;
  h.Reserved = 0;
  h.PayloadBytes = payload;
  const size_t at = out.size();
  out.resize(at + sizeof(h) + payload);
  std::memcpy(out.data() + at, &h, sizeof(h));
}

bool GetHeader(const uint8_t* data,
  size_t size,
  MessageKind kind,
  WireHeader& h,
  std::string& error)
{
  if (!data || size < sizeof(WireHeader))
  {
    error = "message shorter than its header (" + std::to_string(size) + " bytes)";
    return false;
  }
  std::memcpy(&h, data, sizeof(h));
  if (std::memcmp(h.Magic, "HVR1", 4) != 0)
  {
    error = "message has a wrong magic number";
    return false;
  }
  if (h.Version != WireVersion)
  {
    error =
      "message version " + std::to_string(h.Version) + ", expected " + std::to_string(WireVersion);
    return false;
  }
  if (h.Kind != static_cast<uint16_t>(kind))
  {
    error = "message of kind " + std::to_string(h.Kind) + ", expected " +
      std::to_string(static_cast<int>(kind));
    return false;
  }
  if (h.PayloadBytes != size - sizeof(WireHeader))
  {
    error = "message payload of " + std::to_string(size - sizeof(WireHeader)) +
      " bytes, header says " + std::to_string(h.PayloadBytes) + " (truncated or corrupt)";
    return false;
  }
  return true;
}

uint16_t ToFixed(float v)
{
  v = std::isfinite(v) ? v : 0.f;
  v = v < 0.f ? 0.f : (v > 1.f ? 1.f : v);
  return static_cast<uint16_t>(std::lround(v * 65535.f));
}
float FromFixed(uint16_t v)
{
  return static_cast<float>(v) / 65535.f;
}
template<typename T>
void Put(uint8_t*& p, const T& v)
{
  std::memcpy(p, &v, sizeof(T));
  p += sizeof(T);
}
template<typename T>
T Get(const uint8_t*& p)
{
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}
} // namespace

void PackPartials(const std::vector<PixelPartial>& partials, Bytes& out)
{
  const size_t at = out.size();
  PutHeader(MessageKind::Partials,
    static_cast<uint32_t>(partials.size()),
    partials.size() * WirePartialBytes,
    out);
  uint8_t* p = out.data() + at + sizeof(WireHeader);
  for (const PixelPartial& pp : partials)
  {
    Put<uint32_t>(p, pp.Pixel);
    Put<float>(p, pp.P.ZStart);
    Put<float>(p, pp.P.ZEnd);
    Put<uint16_t>(p, ToFixed(pp.P.R));
    Put<uint16_t>(p, ToFixed(pp.P.G));
    Put<uint16_t>(p, ToFixed(pp.P.B));
    Put<uint16_t>(p, ToFixed(pp.P.A));
  }
}

bool UnpackPartials(const uint8_t* data,
  size_t size,
  int64_t pixels,
  std::vector<PixelPartial>& out,
  std::string& error)
{
  WireHeader h;
  if (!GetHeader(data, size, MessageKind::Partials, h, error))
  {
    return false;
  }
  if (h.PayloadBytes != static_cast<uint64_t>(h.Count) * WirePartialBytes)
  {
    error = "partials message: " + std::to_string(h.Count) + " partials do not fill " +
      std::to_string(h.PayloadBytes) + " bytes";
    return false;
  }
  const uint8_t* p = data + sizeof(WireHeader);
  const size_t start = out.size();
  out.reserve(start + h.Count);
  for (uint32_t i = 0; i < h.Count; ++i)
  {
    PixelPartial pp;
    pp.Pixel = Get<uint32_t>(p);
    const float z0 = Get<float>(p);
    const float z1 = Get<float>(p);
    pp.P.R = FromFixed(Get<uint16_t>(p));
    pp.P.G = FromFixed(Get<uint16_t>(p));
    pp.P.B = FromFixed(Get<uint16_t>(p));
    pp.P.A = FromFixed(Get<uint16_t>(p));
    // 0 <= z0 <= z1 <= 1 (up to the tolerance), which NaN fails.
    const float tol = PartialDepthTolerance;
    if (static_cast<int64_t>(pp.Pixel) >= pixels || !(z0 >= -tol) || !(z0 <= z1) ||
      !(z1 <= 1.f + tol))
    {
      out.resize(start);
      error = "partials message: entry " + std::to_string(i) + " has pixel " +
        std::to_string(pp.Pixel) + " or depths [" + std::to_string(z0) + ", " + std::to_string(z1) +
        "] out of range";
      return false;
    }
    pp.P.ZStart = z0;
    pp.P.ZEnd = z1;
    out.push_back(pp);
  }
  return true;
}

void PackCells(const std::vector<LargeCell>& cells, Bytes& out)
{
  const size_t at = out.size();
  PutHeader(MessageKind::LargeCells,
    static_cast<uint32_t>(cells.size()),
    cells.size() * WireCellBytes,
    out);
  uint8_t* p = out.data() + at + sizeof(WireHeader);
  for (const LargeCell& c : cells)
  {
    std::memcpy(p, c.Points, sizeof(c.Points));
    p += sizeof(c.Points);
    std::memcpy(p, c.Scalars, sizeof(c.Scalars));
    p += sizeof(c.Scalars);
  }
}

bool UnpackCells(const uint8_t* data, size_t size, std::vector<LargeCell>& out, std::string& error)
{
  WireHeader h;
  if (!GetHeader(data, size, MessageKind::LargeCells, h, error))
  {
    return false;
  }
  if (h.PayloadBytes != static_cast<uint64_t>(h.Count) * WireCellBytes)
  {
    error = "cells message: " + std::to_string(h.Count) + " cells do not fill " +
      std::to_string(h.PayloadBytes) + " bytes";
    return false;
  }
  const uint8_t* p = data + sizeof(WireHeader);
  const size_t start = out.size();
  out.resize(start + h.Count);
  for (uint32_t i = 0; i < h.Count; ++i)
  {
    LargeCell& c = out[start + i];
    std::memcpy(c.Points, p, sizeof(c.Points));
    p += sizeof(c.Points);
    std::memcpy(c.Scalars, p, sizeof(c.Scalars));
    p += sizeof(c.Scalars);
  }
  return true;
}

void PackTile(const TileImage& t, Bytes& out)
{
  const int w = t.X1 - t.X0, h = t.Y1 - t.Y0;
  const size_t n = w > 0 && h > 0 ? static_cast<size_t>(w) * h : 0;
  const size_t payload = 4 * sizeof(int32_t) + n + 16 * n;
  const size_t at = out.size();
  PutHeader(MessageKind::Tile, static_cast<uint32_t>(n), payload, out);
  uint8_t* p = out.data() + at + sizeof(WireHeader);
  Put<int32_t>(p, t.X0);
  Put<int32_t>(p, t.Y0);
  Put<int32_t>(p, t.X1);
  Put<int32_t>(p, t.Y1);
  if (n)
  {
    std::memcpy(p, t.Mask.data(), n);
    p += n;
    std::memcpy(p, t.RGBA.data(), 16 * n);
  }
}

bool UnpackTile(const uint8_t* data,
  size_t size,
  int width,
  int height,
  TileImage& t,
  std::string& error)
{
  WireHeader h;
  if (!GetHeader(data, size, MessageKind::Tile, h, error))
  {
    return false;
  }
  if (h.PayloadBytes < 4 * sizeof(int32_t))
  {
    error = "tile message too short";
    return false;
  }
  const uint8_t* p = data + sizeof(WireHeader);
  t.X0 = Get<int32_t>(p);
  t.Y0 = Get<int32_t>(p);
  t.X1 = Get<int32_t>(p);
  t.Y1 = Get<int32_t>(p);
  const bool empty = t.X1 <= t.X0 || t.Y1 <= t.Y0;
  if (!empty && (t.X0 < 0 || t.Y0 < 0 || t.X1 > width || t.Y1 > height))
  {
    error = "tile message: rectangle outside the image";
    return false;
  }
  const size_t n = empty ? 0 : static_cast<size_t>(t.X1 - t.X0) * (t.Y1 - t.Y0);
  if (h.Count != n || h.PayloadBytes != 4 * sizeof(int32_t) + 17 * n)
  {
    error = "tile message: size does not match its rectangle";
    return false;
  }
  t.Mask.assign(p, p + n);
  p += n;
  t.RGBA.resize(4 * n);
  if (n)
  {
    std::memcpy(t.RGBA.data(), p, 16 * n);
  }
  return true;
}

void PackRaw(MessageKind kind, uint32_t count, const void* payload, size_t bytes, Bytes& out)
{
  const size_t at = out.size();
  PutHeader(kind, count, bytes, out);
  if (bytes)
  {
    std::memcpy(out.data() + at + sizeof(WireHeader), payload, bytes);
  }
}

bool UnpackRaw(const uint8_t* data,
  size_t size,
  MessageKind kind,
  const uint8_t*& payload,
  size_t& bytes,
  uint32_t& count,
  std::string& error)
{
  WireHeader h;
  if (!GetHeader(data, size, kind, h, error))
  {
    return false;
  }
  payload = data + sizeof(WireHeader);
  bytes = static_cast<size_t>(h.PayloadBytes);
  count = h.Count;
  return true;
}
} // namespace hvr
