// Every projection VTK's camera makes, against an independent expectation of the same
// picture (max channel difference over the whole image):
//
// 1. Large images in tiles, each tile rendered through the camera's window centre and a
//    narrower view angle (parallel scale) for the tile's part of the viewport:
//    vtkWindowToImageFilter at scale 2 x 2, 3 x 3 (what ParaView's screenshots at a larger
//    resolution do) and 3 x 2 (tiles of another aspect) from a W x H window equals a direct
//    render of 2W x 2H, 3W x 3H, 3W x 2H; vtkRenderLargeImage at magnification 2 and 3 equals
//    a direct render at the view angle its tiles imply (see below). Perspective and parallel.
// 2. Window centre: a W x H render with window centre (cx, cy) equals the matching W x H
//    crop of a 2W x 2H render whose view angle (parallel scale) covers twice the height.
// 3. Off-axis projection (screen corners and eye position in the camera's eye coordinates,
//    the screen turned, the eye off its centre): equals a plain camera at the eye looking at
//    the screen, with the view angle and window centre of the screen as seen from the eye.
// 4. Stereo (left and right eye of a perspective camera, StereoType Left / Right): VTK
//    shears the projection so that the focal plane stays put; each eye equals a plain camera
//    moved sideways by distance x tan(EyeAngle / 2) with the window centre that keeps the
//    focal plane fixed. The eyes differ from each other and from the mono picture.
// 5. A perspective view shear equals a plain camera with the eye moved and the window
//    centre that keeps the shear's fixed plane in place; a horizontal view angle equals the
//    vertical angle of the same half width.
// 6. Cameras the renderer cannot take (a model transform that scales, a parallel projection
//    with a view shear) are refused with an error that says what they are, and nothing is
//    drawn; all the cameras above give no message at all.
//
// Tolerance 1/255. The rays of corresponding pixels are the same up to rounding (the views
// come from other matrices: a tile's or a crop's narrower angle and shifted centre, a moved
// eye, so the ray parameters differ in the last bits), which alone leaves the pictures equal
// (the window-centre, off-axis and stereo cases: measured 0). What differs in the tiles is
// where the samples sit along the rays: the samples span the depth range of the cells
// visible in the view rendered, and a tile sees fewer cells than the whole picture, so its
// rays are sampled at other depths (a difference of Riemann sums, which shrinks with the
// spacing). With the 2048 samples per ray used here every pixel stays within 1/255
// (measured: max 1/255 in every case, a few percent of the pixels off by 1); at the default
// 512 one or two pixels of a picture reach 2/255.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderLargeImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
constexpr int W = 96, H = 72;
constexpr int Tolerance = 1;

struct Image
{
  int Width = 0, Height = 0;
  std::vector<unsigned char> RGB;
};

Image FromImageData(vtkImageData* data)
{
  Image img;
  int dims[3];
  data->GetDimensions(dims);
  img.Width = dims[0];
  img.Height = dims[1];
  vtkDataArray* s = data->GetPointData()->GetScalars();
  const int nc = s->GetNumberOfComponents();
  img.RGB.resize(3 * static_cast<size_t>(img.Width) * img.Height);
  for (vtkIdType p = 0; p < static_cast<vtkIdType>(img.Width) * img.Height; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      img.RGB[3 * p + c] = static_cast<unsigned char>(s->GetComponent(p, c < nc ? c : 0));
    }
  }
  return img;
}

Image Render(vtkRenderWindow* win, int w, int h)
{
  win->SetSize(w, h);
  win->Render();
  Image img;
  img.RGB = hvrtest::GrabRGB(win, img.Width, img.Height);
  return img;
}

Image Crop(const Image& src, int x0, int y0, int w, int h)
{
  Image img;
  img.Width = w;
  img.Height = h;
  img.RGB.resize(3 * static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
  {
    std::copy_n(&src.RGB[3 * (static_cast<size_t>(y0 + y) * src.Width + x0)],
      3 * w,
      &img.RGB[3 * static_cast<size_t>(y) * w]);
  }
  return img;
}

// Max channel difference (-1 if the sizes differ); `over` counts the pixels off by more
// than 1.
int MaxDiff(const Image& a, const Image& b, long long& over, long long& differing)
{
  over = differing = 0;
  if (a.Width != b.Width || a.Height != b.Height || a.RGB.size() != b.RGB.size())
  {
    return -1;
  }
  int worst = 0;
  for (size_t p = 0; p < a.RGB.size() / 3; ++p)
  {
    int d = 0;
    for (int c = 0; c < 3; ++c)
    {
      d = std::max(d, std::abs(int(a.RGB[3 * p + c]) - int(b.RGB[3 * p + c])));
    }
    worst = std::max(worst, d);
    over += d > 1;
    differing += d > 0;
  }
  return worst;
}

// Fraction of pixels that are not the background.
double Lit(const Image& img, const unsigned char background[3])
{
  long long n = 0;
  for (size_t p = 0; p < img.RGB.size() / 3; ++p)
  {
    int d = 0;
    for (int c = 0; c < 3; ++c)
    {
      d = std::max(d, std::abs(int(img.RGB[3 * p + c]) - int(background[c])));
    }
    n += d > 8;
  }
  return img.RGB.empty() ? 0.0 : static_cast<double>(n) / (img.RGB.size() / 3);
}

void Save(const hvrtest::TestArgs& args, const std::string& name, const Image& img)
{
  vtkNew<vtkImageData> data;
  data->SetDimensions(img.Width, img.Height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* a = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetScalars());
  std::copy(img.RGB.begin(), img.RGB.end(), a->GetPointer(0));
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName((args.Temporary + "/TestCameraProjections-" + name + ".png").c_str());
  writer->SetInputData(data);
  writer->Write();
}

struct Comparison
{
  hvrtest::Checker& Check;
  const hvrtest::TestArgs& Args;
  const unsigned char* Background;
  void operator()(const std::string& name, const Image& got, const Image& expected)
  {
    long long over = 0, differing = 0;
    const int d = MaxDiff(got, expected, over, differing);
    Save(this->Args, name + "-got", got);
    Save(this->Args, name + "-expected", expected);
    std::ostringstream what;
    what << name << ": " << got.Width << " x " << got.Height << ", max channel difference " << d
         << "/255 (tolerance " << Tolerance << "), " << differing << " pixels differ, " << over
         << " by more than 1, " << static_cast<int>(100 * Lit(expected, this->Background))
         << "% lit";
    this->Check(d >= 0 && d <= Tolerance && Lit(expected, this->Background) > 0.2, what.str());
  }
};

// World vector of an eye-space vector (w = 0) or point (w = 1) of the camera's view.
void EyeToWorld(vtkCamera* cam, const double e[3], double w, double out[3])
{
  vtkNew<vtkMatrix4x4> inv;
  vtkMatrix4x4::Invert(cam->GetViewTransformMatrix(), inv);
  const double in[4] = { e[0], e[1], e[2], w };
  double o[4];
  inv->MultiplyPoint(in, o);
  std::copy(o, o + 3, out);
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

int TestCameraProjections(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(20000);
  src->Update();
  double range[2];
  src->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.1, 0.2, 1.0);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 1.0, 0.3, 0.2);
  color->AddRGBPoint(range[1], 1.0, 1.0, 0.3);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.02);
  opacity->AddPoint(range[1], 0.9);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.1);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputConnection(src->GetOutputPort());
  mapper->SetSamplesPerRay(2048);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  const double bg[3] = { 0.1, 0.12, 0.2 };
  ren->SetBackground(bg[0], bg[1], bg[2]);
  const unsigned char background[3] = { static_cast<unsigned char>(std::lround(bg[0] * 255)),
    static_cast<unsigned char>(std::lround(bg[1] * 255)),
    static_cast<unsigned char>(std::lround(bg[2] * 255)) };
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetMultiSamples(0);
  win->SetSize(W, H);
  win->AddRenderer(ren);
  vtkNew<hvrtest::MessageCounter> messages;
  mapper->AddObserver(vtkCommand::ErrorEvent, messages);
  mapper->AddObserver(vtkCommand::WarningEvent, messages);
  Comparison compare{ check, args, background };

  // A view into the mesh that a tile only partly covers (the tiles see different cells).
  vtkCamera* cam = ren->GetActiveCamera();
  ren->ResetCamera();
  cam->Azimuth(30);
  cam->Elevation(20);
  cam->Dolly(1.4);
  ren->ResetCameraClippingRange();
  vtkNew<vtkCamera> saved;
  saved->DeepCopy(cam);

  for (const bool parallel : { false, true })
  {
    cam->DeepCopy(saved);
    cam->SetParallelProjection(parallel);
    const std::string kind = parallel ? "parallel" : "perspective";
    // 1. Tiles against direct renders: vtkWindowToImageFilter's scale (the tiles of
    // ParaView's screenshots) at 2 x 2, 3 x 3 and 3 x 2.
    const int scales[3][2] = { { 2, 2 }, { 3, 3 }, { 3, 2 } };
    for (const auto& sc : scales)
    {
      const Image direct = Render(win, sc[0] * W, sc[1] * H);
      win->SetSize(W, H);
      win->Render();
      vtkNew<vtkWindowToImageFilter> scaled;
      scaled->SetInput(win);
      scaled->SetScale(sc[0], sc[1]);
      scaled->SetInputBufferTypeToRGB();
      scaled->ReadFrontBufferOff();
      scaled->Update();
      compare(kind + "-scale-" + std::to_string(sc[0]) + "x" + std::to_string(sc[1]),
        FromImageData(scaled->GetOutput()),
        direct);
    }
    // vtkRenderLargeImage: its tiles narrow a perspective angle a little less than
    // 2 atan(tan(angle / 2) / m) (VTK 9.2: 15.06 degrees for 30 at m = 2), so its picture is a
    // direct render at the angle whose half tangent is m times the tiles' (checked with VTK's
    // own polygons: identical). The tiles' angle is read while they render.
    for (const int m : { 2, 3 })
    {
      win->SetSize(W, H);
      double tileAngle = 0;
      vtkNew<vtkCallbackCommand> seen;
      seen->SetClientData(&tileAngle);
      seen->SetCallback(
        [](vtkObject* caller, unsigned long, void* angle, void*)
        {
          *static_cast<double*>(angle) =
            static_cast<vtkRenderer*>(caller)->GetActiveCamera()->GetViewAngle();
        });
      const unsigned long tag = ren->AddObserver(vtkCommand::StartEvent, seen);
      vtkNew<vtkRenderLargeImage> large;
      large->SetInput(ren);
      large->SetMagnification(m);
      large->Update();
      ren->RemoveObserver(tag);
      const Image tiled = FromImageData(large->GetOutput());
      cam->SetViewAngle(
        2.0 * std::atan(m * std::tan(tileAngle * vtkMath::Pi() / 360.0)) * 180.0 / vtkMath::Pi());
      const Image direct = Render(win, m * W, m * H);
      cam->SetViewAngle(saved->GetViewAngle());
      compare(kind + "-large-x" + std::to_string(m), tiled, direct);
    }

    // 2. Window centre against a crop of a render twice as large covering twice the height.
    {
      cam->DeepCopy(saved);
      cam->SetParallelProjection(parallel);
      const double angle = cam->GetViewAngle();
      const double scale = cam->GetParallelScale();
      cam->SetViewAngle(
        2.0 * std::atan(2.0 * std::tan(angle * vtkMath::Pi() / 360.0)) * 180.0 / vtkMath::Pi());
      cam->SetParallelScale(2.0 * scale);
      const Image wide = Render(win, 2 * W, 2 * H);
      const int ox = 30, oy = 45; // crop at (ox, oy): centre (2 ox / W - 1, 2 oy / H - 1)
      cam->SetViewAngle(angle);
      cam->SetParallelScale(scale);
      cam->SetWindowCenter(2.0 * ox / W - 1.0, 2.0 * oy / H - 1.0);
      const Image centred = Render(win, W, H);
      compare(kind + "-window-centre", centred, Crop(wide, ox, oy, W, H));
      cam->SetWindowCenter(0, 0);
    }
  }

  // 3. Off-axis: screen corners and eye in the camera's eye coordinates (VTK 9.2), the screen
  // turned about its vertical axis and seen from an eye off its centre.
  {
    cam->DeepCopy(saved);
    const double dist = cam->GetDistance();
    const double h = 2.0 * dist * std::tan(cam->GetViewAngle() * vtkMath::Pi() / 360.0);
    const double w = h * W / H; // the window's aspect: VTK stretches the screen to it
    const double turn = 15.0 * vtkMath::Pi() / 180.0;
    const double xAxis[3] = { std::cos(turn), 0, -std::sin(turn) };
    const double yAxis[3] = { 0, 1, 0 };
    const double zAxis[3] = { std::sin(turn), 0, std::cos(turn) }; // x cross y: to the eye
    const double centre[3] = { 0.1 * h, -0.08 * h, -dist };
    double bl[3], br[3], tr[3];
    for (int i = 0; i < 3; ++i)
    {
      bl[i] = centre[i] - 0.5 * w * xAxis[i] - 0.5 * h * yAxis[i];
      br[i] = centre[i] + 0.5 * w * xAxis[i] - 0.5 * h * yAxis[i];
      tr[i] = centre[i] + 0.5 * w * xAxis[i] + 0.5 * h * yAxis[i];
    }
    double eye[3] = { 0.06 * h, 0.05 * h, 0.1 * dist };
    cam->SetUseOffAxisProjection(1);
    cam->SetScreenBottomLeft(bl);
    cam->SetScreenBottomRight(br);
    cam->SetScreenTopRight(tr);
    cam->SetEyeSeparation(0);
    cam->SetEyePosition(eye);
    const Image offAxis = Render(win, W, H);

    // The same frustum as a plain camera: at the eye, looking along -zAxis, up yAxis.
    double rel[3] = { eye[0] - bl[0], eye[1] - bl[1], eye[2] - bl[2] };
    const double d = Dot(rel, zAxis), ex = Dot(rel, xAxis), ey = Dot(rel, yAxis);
    double position[3], direction[3], up[3];
    const double minusZ[3] = { -zAxis[0], -zAxis[1], -zAxis[2] };
    vtkNew<vtkCamera> plain;
    plain->DeepCopy(saved);
    EyeToWorld(plain, eye, 1, position);
    EyeToWorld(plain, minusZ, 0, direction);
    EyeToWorld(plain, yAxis, 0, up);
    cam->DeepCopy(saved);
    cam->SetPosition(position);
    cam->SetFocalPoint(position[0] + dist * direction[0],
      position[1] + dist * direction[1],
      position[2] + dist * direction[2]);
    cam->SetViewUp(up);
    cam->SetViewAngle(2.0 * std::atan(0.5 * h / d) * 180.0 / vtkMath::Pi());
    cam->SetWindowCenter(1.0 - 2.0 * ex / w, 1.0 - 2.0 * ey / h);
    ren->ResetCameraClippingRange();
    compare("off-axis", offAxis, Render(win, W, H));
  }

  // 4. Stereo eyes of a perspective camera against a plain camera moved sideways.
  {
    cam->DeepCopy(saved);
    const Image mono = Render(win, W, H);
    win->SetStereoRender(1);
    Image eyes[2];
    for (int left = 1; left >= 0; --left)
    {
      if (left)
      {
        win->SetStereoTypeToLeft();
      }
      else
      {
        win->SetStereoTypeToRight();
      }
      eyes[left] = Render(win, W, H);
    }
    win->SetStereoRender(0);
    const double dist = cam->GetDistance();
    const double shear = std::tan(cam->GetEyeAngle() * vtkMath::Pi() / 360.0);
    const double scaleX = std::tan(cam->GetViewAngle() * vtkMath::Pi() / 360.0) * W / H;
    double right[3];
    vtkMath::Cross(cam->GetDirectionOfProjection(), cam->GetViewUp(), right);
    vtkMath::Normalize(right);
    for (int left = 1; left >= 0; --left)
    {
      const double side = left ? -1.0 : 1.0; // the left eye is at -x
      cam->DeepCopy(saved);
      double pos[3], fp[3];
      cam->GetPosition(pos);
      cam->GetFocalPoint(fp);
      for (int i = 0; i < 3; ++i)
      {
        pos[i] += side * dist * shear * right[i];
        fp[i] += side * dist * shear * right[i];
      }
      cam->SetPosition(pos);
      cam->SetFocalPoint(fp);
      cam->SetWindowCenter(-side * shear / scaleX, 0);
      compare(left ? "stereo-left" : "stereo-right", eyes[left], Render(win, W, H));
    }
    long long over = 0, differing = 0;
    const int between = MaxDiff(eyes[0], eyes[1], over, differing);
    const int fromMono =
      std::min(MaxDiff(eyes[0], mono, over, differing), MaxDiff(eyes[1], mono, over, differing));
    check(between > 8 && fromMono > 4,
      "the eyes differ from each other (max " + std::to_string(between) +
        "/255) and from the mono picture (at least " + std::to_string(fromMono) + "/255)");
  }

  // 5. A perspective view shear: VTK shears x by -dxdz (z + c d) (c d: the fixed plane's
  // depth), which is the eye moved by dxdz c d along x (dydz c d along y) with the window
  // centre that keeps that plane fixed. And a horizontal view angle: the vertical angle of
  // the same half width.
  {
    cam->DeepCopy(saved);
    const double dxdz = 0.15, dydz = -0.1, centre = 0.8;
    const double plane = centre * cam->GetDistance();
    const double scaleY = std::tan(cam->GetViewAngle() * vtkMath::Pi() / 360.0);
    const double scaleX = scaleY * W / H;
    cam->SetViewShear(dxdz, dydz, centre);
    const Image sheared = Render(win, W, H);
    cam->DeepCopy(saved);
    double right[3], up[3], pos[3], fp[3];
    vtkMath::Cross(cam->GetDirectionOfProjection(), cam->GetViewUp(), right);
    vtkMath::Normalize(right);
    vtkMath::Cross(right, cam->GetDirectionOfProjection(), up);
    vtkMath::Normalize(up);
    cam->GetPosition(pos);
    cam->GetFocalPoint(fp);
    for (int i = 0; i < 3; ++i)
    {
      const double shift = plane * (dxdz * right[i] + dydz * up[i]);
      pos[i] += shift;
      fp[i] += shift;
    }
    cam->SetPosition(pos);
    cam->SetFocalPoint(fp);
    cam->SetWindowCenter(-dxdz / scaleX, -dydz / scaleY);
    compare("view-shear", sheared, Render(win, W, H));

    cam->DeepCopy(saved);
    const Image vertical = Render(win, W, H);
    cam->SetUseHorizontalViewAngle(1);
    cam->SetViewAngle(2.0 * std::atan(scaleX) * 180.0 / vtkMath::Pi());
    compare("horizontal-view-angle", Render(win, W, H), vertical);
    long long over = 0, differing = 0;
    const int moved = MaxDiff(sheared, vertical, over, differing);
    check(moved > 8, "the shear moved the picture (max " + std::to_string(moved) + "/255)");
  }

  // 6. Cameras the renderer cannot take: refused, with what they are, nothing drawn.
  {
    check(messages->Errors == 0 && messages->Warnings == 0,
      "no error or warning for any camera above: " + messages->Last);
    cam->DeepCopy(saved);
    vtkNew<vtkMatrix4x4> scaling;
    scaling->SetElement(0, 0, 2);
    scaling->SetElement(1, 1, 2);
    scaling->SetElement(2, 2, 2);
    cam->SetModelTransformMatrix(scaling);
    messages->Reset();
    Image refused = Render(win, W, H);
    check(messages->Errors > 0 &&
        messages->Last.find("not a rotation and a translation") != std::string::npos &&
        messages->Last.find("lengths 2, 2, 2") != std::string::npos,
      "a scaling model transform is refused with what it is: " + messages->Last);
    check(Lit(refused, background) == 0, "nothing is drawn for it");

    cam->DeepCopy(saved);
    cam->SetParallelProjection(1);
    cam->SetViewShear(0.2, 0, 1);
    messages->Reset();
    refused = Render(win, W, H);
    check(messages->Errors > 0 && messages->Last.find("oblique") != std::string::npos,
      "a parallel projection with a view shear is refused with what it is: " + messages->Last);
    check(Lit(refused, background) == 0, "nothing is drawn for it");

    cam->DeepCopy(saved);
    messages->Reset();
    check(Lit(Render(win, W, H), background) > 0.2 && messages->Errors == 0,
      "a plain camera renders again afterwards");
  }
  return check.Result();
}
