// Draws the mapper's premultiplied RGBA image into the current renderer's viewport, one
// texel per pixel (nearest filtering, texel centres on pixel centres). VTK's ray-cast display
// helper maps the image with half-texel insets and linear filtering, which resamples it
// (up to half a pixel off at the edges); with per-rank tiles composited by IceT, that
// resampling leaks a rank's zero pixels into its neighbour's tile edge.
#ifndef HvrImageDraw_h
#define HvrImageDraw_h

#include "vtkNew.h"
#include "vtkOpenGLHelper.h"

#include <vector>

class vtkRenderer;
class vtkTextureObject;
class vtkWindow;

class HvrImageDraw
{
public:
  HvrImageDraw();
  ~HvrImageDraw();
  /// Blends `rgba` (width x height, row 0 at the bottom) over the viewport with
  /// premultiplied "over"; no depth test, no depth writes. An image smaller than the
  /// viewport (a reduced interactive frame) is stretched over it: texel by texel (nearest),
  /// or interpolated bilinearly with `smooth`. False when no OpenGL window.
  bool Draw(vtkRenderer* ren,
    int width,
    int height,
    const unsigned char* rgba,
    bool smooth = false);
  /// As Draw, from premultiplied RGBA floats in [0, 1] (4 x width x height of them, else
  /// nothing is drawn and false), rounded to bytes and clamped.
  bool DrawFloats(vtkRenderer* ren,
    int width,
    int height,
    const std::vector<float>& rgba,
    bool smooth = false);
  void ReleaseGraphicsResources(vtkWindow* w);

private:
  vtkNew<vtkTextureObject> Texture;
  vtkOpenGLHelper Quad;
  std::vector<unsigned char> Bytes; ///< DrawFloats's image
  HvrImageDraw(const HvrImageDraw&) = delete;
  void operator=(const HvrImageDraw&) = delete;
};

#endif
