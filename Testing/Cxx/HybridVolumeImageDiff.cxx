// HybridVolumeImageDiff A.png B.png MAXDIFF [--background R,G,B]: prints the maximum channel
// difference of two images of the same size (0..255) and exits 0 if it is <= MAXDIFF, 1
// otherwise. The reference A must show something: without --background some channel must be
// non-zero, with it some pixel must differ from the background colour (R, G, B in [0, 1]) by
// more than LitDifference in a channel, so that two pictures of nothing but a grey background
// do not agree.
//
// HybridVolumeImageDiff --lit A.png R,G,B MIN [MAX]: prints the fraction of A's pixels that
// differ from the background colour by more than LitDifference (in some channel) and exits 0 if
// it is within [MIN, MAX] (fractions of the image; MAX defaults to 1), 1 otherwise: a scene
// that draws nothing, or far less or more than it should, fails.
//
// HybridVolumeImageDiff --float A.raw B.raw MAXDIFF: the same for two float images of
// hybrid-render's --float-image (premultiplied RGBA float32, any size, the same in both):
// prints the largest difference over the four channels and the RMSE, both in 1/255, and exits
// 0 if the largest is <= MAXDIFF (a real number, in 1/255), 1 otherwise; A must have a pixel
// of non-zero opacity.
//
// The image tests (this tool in CheckMPI.cmake, CheckPVBatch.cmake, the GUI and client-server
// tests; hvrtest::CompareWithBaseline in the VTK tests) use this max channel difference, not
// vtkRegressionTestImage, because VTK 9.2's check (ParaView 5.11) cannot say what they assert.
// vtkTesting::RegressionTest passes when vtkImageDifference's thresholded error is at most the
// threshold (0.15 for vtkRegressionTestImage). vtkImageDifference (defaults, which vtkTesting
// keeps: Threshold 105, AllowShift, Averaging) takes for every pixel, in each direction, the
// closest match among the other image's pixels shifted by up to 2 pixels and their 3x3
// averages, keeps per channel the larger of the two directions, subtracts 105 from each
// channel's difference and clamps at 0; the error sums, over the pixels, the mean of these
// clamped differences over the channels / 255. A 2-pixel border is not compared. So every
// channel of every pixel may be off by up to 105/255, a wrong pixel passes when a pixel within
// 2 of it matches, and the threshold is a budget summed over the image, not a bound per channel.
// Measured with ParaView 5.11's vtkTesting: a whole image off by 100/255 in every channel passes
// (error 0), one pixel off by 135/255 passes, an 8x8 block off by 120/255 fails (3.53). The
// renderer is deterministic up to floating-point rounding, so the tests ask for far more: every
// channel of every pixel within k/255 of the reference (2 for the same code on one machine, 3-4
// through IceT or the GUI), and the GUI test also that an edit changed some channel by more
// than 20/255; only the max channel difference expresses both.
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
// A pixel is lit if a channel differs from the background by more than this (0..255): above
// the 8-bit rounding of the background colour (1) and of the blend of a faint volume over it
// (1), and above the 2-4/255 the image comparisons allow, so that rounding alone never counts.
constexpr int LitDifference = 4;

vtkSmartPointer<vtkImageData> ReadPNG(const char* file)
{
  vtkNew<vtkPNGReader> r;
  r->SetFileName(file);
  r->Update();
  if (r->GetErrorCode() || !r->GetOutput()->GetPointData()->GetScalars())
  {
    std::cerr << "cannot read " << file << "\n";
    return nullptr;
  }
  return r->GetOutput();
}

// "r,g,b" in [0, 1] as 0..255.
bool ParseColor(const char* text, double rgb[3])
{
  char tail = 0;
  if (std::sscanf(text, "%lf,%lf,%lf%c", &rgb[0], &rgb[1], &rgb[2], &tail) != 3)
  {
    std::cerr << "expected a colour r,g,b (each in [0, 1]), got '" << text << "'\n";
    return false;
  }
  for (int c = 0; c < 3; ++c)
  {
    if (!(rgb[c] >= 0 && rgb[c] <= 1))
    {
      std::cerr << "colour components must be in [0, 1], got '" << text << "'\n";
      return false;
    }
    rgb[c] *= 255;
  }
  return true;
}

// Pixels of the image that differ from the background (0..255) by more than LitDifference.
long long LitPixels(vtkImageData* img, const double bg[3])
{
  vtkDataArray* x = img->GetPointData()->GetScalars();
  const int nc = std::min(3, x->GetNumberOfComponents());
  long long lit = 0;
  for (vtkIdType p = 0; p < x->GetNumberOfTuples(); ++p)
  {
    bool on = false;
    for (int c = 0; c < 3; ++c)
    {
      on = on || std::fabs(x->GetComponent(p, c < nc ? c : 0) - bg[c]) > LitDifference;
    }
    lit += on;
  }
  return lit;
}

int LitFraction(int argc, char* argv[])
{
  double bg[3];
  if (argc != 5 && argc != 6)
  {
    std::cerr << "usage: HybridVolumeImageDiff --lit A.png R,G,B MIN [MAX]\n";
    return 2;
  }
  auto img = ReadPNG(argv[2]);
  if (!img || !ParseColor(argv[3], bg))
  {
    return 2;
  }
  const double lo = std::atof(argv[4]), hi = argc == 6 ? std::atof(argv[5]) : 1.0;
  const long long n = img->GetPointData()->GetScalars()->GetNumberOfTuples();
  const long long lit = LitPixels(img, bg);
  const double f = n ? static_cast<double>(lit) / n : 0.0;
  std::printf("lit fraction %.4f (%lld of %lld pixels differ from the background by more than "
              "%d/255; expected %.4f .. %.4f) in %s\n",
    f,
    lit,
    n,
    LitDifference,
    lo,
    hi,
    argv[2]);
  return f >= lo && f <= hi ? 0 : 1;
}
bool ReadFloats(const char* file, std::vector<float>& v)
{
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (size <= 0 || size % 16 != 0)
  {
    std::cerr << "cannot read " << file << " as float RGBA (" << size << " bytes)\n";
    return false;
  }
  v.resize(static_cast<size_t>(size) / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), size);
  return static_cast<bool>(in);
}

int FloatDiff(int argc, char* argv[])
{
  std::vector<float> a, b;
  if (argc != 5)
  {
    std::cerr << "usage: HybridVolumeImageDiff --float A.raw B.raw MAXDIFF\n";
    return 2;
  }
  if (!ReadFloats(argv[2], a) || !ReadFloats(argv[3], b))
  {
    return 2;
  }
  if (a.size() != b.size())
  {
    std::cerr << "sizes differ: " << a.size() / 4 << " vs " << b.size() / 4 << " pixels\n";
    return 1;
  }
  double worst = 0, sum = 0;
  long long covered = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    const double d = std::fabs(static_cast<double>(a[i]) - b[i]);
    worst = std::max(worst, d);
    sum += d * d;
    covered += i % 4 == 3 && a[i] > 0;
  }
  const double tol = std::atof(argv[4]);
  std::printf("largest channel difference %.4f/255 (tolerance %.4f), rmse %.4f/255, %lld of "
              "%zu pixels covered in %s\n",
    255 * worst,
    tol,
    255 * std::sqrt(sum / a.size()),
    covered,
    a.size() / 4,
    argv[2]);
  if (covered == 0)
  {
    std::printf("the reference image is empty: nothing was compared\n");
    return 1;
  }
  return 255 * worst <= tol ? 0 : 1;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc > 1 && std::string(argv[1]) == "--lit")
  {
    return LitFraction(argc, argv);
  }
  if (argc > 1 && std::string(argv[1]) == "--float")
  {
    return FloatDiff(argc, argv);
  }
  double bg[3] = { 0, 0, 0 };
  const bool withBackground = argc == 6 && std::string(argv[4]) == "--background";
  if (argc != 4 && !withBackground)
  {
    std::cerr << "usage: HybridVolumeImageDiff A.png B.png MAXDIFF [--background R,G,B]\n"
                 "       HybridVolumeImageDiff --lit A.png R,G,B MIN [MAX]\n"
                 "       HybridVolumeImageDiff --float A.raw B.raw MAXDIFF\n";
    return 2;
  }
  if (withBackground && !ParseColor(argv[5], bg))
  {
    return 2;
  }
  auto ia = ReadPNG(argv[1]);
  auto ib = ReadPNG(argv[2]);
  if (!ia || !ib)
  {
    return 2;
  }
  int da[3], db[3];
  ia->GetDimensions(da);
  ib->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1])
  {
    std::cerr << "sizes differ: " << da[0] << "x" << da[1] << " vs " << db[0] << "x" << db[1]
              << "\n";
    return 1;
  }
  vtkDataArray* x = ia->GetPointData()->GetScalars();
  vtkDataArray* y = ib->GetPointData()->GetScalars();
  const int nc = std::min(3, std::min(x->GetNumberOfComponents(), y->GetNumberOfComponents()));
  int worst = 0;
  long long lit = 0;
  for (vtkIdType p = 0; p < x->GetNumberOfTuples(); ++p)
  {
    for (int c = 0; c < nc; ++c)
    {
      const int d =
        std::abs(static_cast<int>(x->GetComponent(p, c)) - static_cast<int>(y->GetComponent(p, c)));
      worst = std::max(worst, d);
      lit += x->GetComponent(p, c) > 0;
    }
  }
  const int tol = std::atoi(argv[3]);
  if (withBackground)
  {
    lit = LitPixels(ia, bg);
    std::cout << "max channel difference " << worst << "/255 (tolerance " << tol << "), " << lit
              << " pixels of " << argv[1] << " differ from the background\n";
    if (lit == 0)
    {
      std::cout << "the reference image shows only the background: nothing was compared\n";
      return 1;
    }
    return worst <= tol ? 0 : 1;
  }
  std::cout << "max channel difference " << worst << "/255 (tolerance " << tol << "), " << lit
            << " lit channels in " << argv[1] << "\n";
  if (lit == 0)
  {
    std::cout << "the reference image is black: nothing was compared\n";
    return 1;
  }
  return worst <= tol ? 0 : 1;
}
