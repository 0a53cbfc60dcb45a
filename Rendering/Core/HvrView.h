// Camera and image geometry for the sampler, in plain C++.
//
// Everything downstream works in *view space*: origin at the eye, x to the right, y up and z
// along the viewing direction (depth), with world distances preserved (orthonormal frame).
// A pixel (px, py) of a W x H image (row 0 at the bottom, as in VTK) owns one ray:
//   perspective : p(z) = (a z, b z, z)      a = (ndcX + cx) sx,  b = (ndcY + cy) sy
//   parallel    : p(z) = (a,   b,   z)      (the same a, b: positions instead of slopes)
// with ndc = 2 (p + 0.5) / size - 1, z the view depth, (sx, sy) the half extents of the
// view at unit depth (tan of the half angles) or of the parallel view, and (cx, cy) the
// window centre (VTK's WindowCenter; an off-axis or tiled projection is such a shifted
// frustum). Samples sit at the view depths
//   z_k = zBegin + (k + 0.5) dz,  k = 0 .. S-1,  dz = (zEnd - zBegin) / S,
// so every rank that evaluates sample (px, py, k) computes bit-identical coordinates.
#ifndef HvrView_h
#define HvrView_h

#include <cstdint>

namespace hvr
{

struct Camera
{
  double WindowCenter[2] = { 0, 0 }; ///< shift of the view in normalized device coordinates
  double Position[3] = { 0, 0, 1 };
  double FocalPoint[3] = { 0, 0, 0 };
  double ViewUp[3] = { 0, 1, 0 };
  double ViewAngle = 30.0;    ///< vertical full angle in degrees (perspective)
  bool Parallel = false;      ///< orthographic projection
  double ParallelScale = 1.0; ///< half height of the view in world units (parallel)
  double Near = 0.01;         ///< clipping range in view depth
  double Far = 1000.0;
};

class View
{
public:
  /// Largest image edge (pixels): screen bounds are kept in 16 bits.
  static constexpr int MaxImageSize = 32767;

  /// Returns false (and leaves the view invalid) for a degenerate camera or image.
  bool Set(const Camera& camera, int width, int height);

  /// The view of OpenGL-convention matrices: `modelView` (world -> eye, row-major; must be a
  /// rotation and a translation, the eye looking down -z) and `projection` (eye -> clip,
  /// row-major, depth to [-1, 1]): a perspective frustum, possibly asymmetric (window centre,
  /// off-axis, tiles), or an orthographic box. Returns false for anything else.
  bool SetFromMatrices(const double modelView[16],
    const double projection[16],
    int width,
    int height);

  bool IsValid() const { return this->Valid; }
  int Width() const { return this->W; }
  int Height() const { return this->H; }
  bool Parallel() const { return this->Ortho; }
  double NearDepth() const { return this->Near; }
  double FarDepth() const { return this->Far; }

  /// World point -> view-space point (deterministic: same input, same bits).
  void ToView(const double world[3], double view[3]) const;

  /// Ray parameters (a, b) of a pixel column / row.
  double RayA(int px) const
  {
    return ((2.0 * px + 1.0) / this->W - 1.0 + this->CenterX) * this->ScaleX;
  }
  double RayB(int py) const
  {
    return ((2.0 * py + 1.0) / this->H - 1.0 + this->CenterY) * this->ScaleY;
  }
  /// Ray parameters of the image's edges (the side planes of the view: a z or a).
  double MinA() const { return (this->CenterX - 1.0) * this->ScaleX; }
  double MaxA() const { return (this->CenterX + 1.0) * this->ScaleX; }
  double MinB() const { return (this->CenterY - 1.0) * this->ScaleY; }
  double MaxB() const { return (this->CenterY + 1.0) * this->ScaleY; }

  /// Screen position (continuous pixel coordinates, pixel centres at i + 0.5) of a view-space
  /// point; only meaningful for points with z > 0 in perspective.
  double ScreenX(const double v[3]) const;
  double ScreenY(const double v[3]) const;

  /// World-space length of the ray segment between two view depths one unit apart.
  double LengthPerDepth(int px, int py) const;

  /// View depth of a normalized-device depth (OpenGL convention, -1 near .. 1 far), for
  /// turning a z-buffer into ray end depths.
  double DepthFromNDC(double zndc) const;

private:
  bool Valid = false;
  int W = 0, H = 0;
  bool Ortho = false;
  double Eye[3] = { 0, 0, 0 };
  double Right[3] = { 1, 0, 0 };
  double Up[3] = { 0, 1, 0 };
  double Dir[3] = { 0, 0, 1 };
  double ScaleX = 1, ScaleY = 1;
  double CenterX = 0, CenterY = 0;
  double Near = 0.01, Far = 1000;
  double DepthA = 0, DepthB = 0; // NDC depth -> view depth: see DepthFromNDC
};

/// The sample positions along every ray of a frame.
struct DepthSampling
{
  double Begin = 0; ///< view depth where sampling starts
  double Step = 1;  ///< dz
  int Count = 0;    ///< S
  double Depth(int64_t k) const
  {
    return this->Begin + (static_cast<double>(k) + 0.5) * this->Step;
  }
  /// Smallest k in [0, Count) with Depth(k) >= z, or Count if there is none.
  int64_t FirstAtOrAfter(double z) const;
  /// Largest k in [0, Count) with Depth(k) <= z, or -1 if there is none.
  int64_t LastAtOrBefore(double z) const;
  /// Normalized depth of the boundary before sample k (k / Count; Count: the end), the depth
  /// unit of partial composites (HvrPartial.h).
  float Boundary(int64_t k) const
  {
    return static_cast<float>(static_cast<double>(k) / this->Count);
  }
  /// Normalized depth of view depth z: (z - Begin) / (Step Count).
  float Normalized(double z) const
  {
    return static_cast<float>((z - this->Begin) / (this->Step * this->Count));
  }
};

/// The sampling of the visible depth range [zmin, zmax] (no samples if zmin >= zmax).
DepthSampling MakeDepthSampling(double zmin, double zmax, int samplesPerRay);

} // namespace hvr

#endif
