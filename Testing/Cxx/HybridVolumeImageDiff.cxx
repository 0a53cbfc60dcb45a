// HybridVolumeImageDiff A.png B.png MAXDIFF: prints the maximum channel difference of two
// images of the same size (0..255) and exits 0 if it is <= MAXDIFF, 1 otherwise.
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

#include <cstdlib>
#include <iostream>

int main(int argc, char* argv[])
{
  if (argc != 4)
  {
    std::cerr << "usage: HybridVolumeImageDiff A.png B.png MAXDIFF\n";
    return 2;
  }
  vtkNew<vtkPNGReader> a, b;
  for (auto* r : { a.Get(), b.Get() })
  {
    r->SetFileName(r == a.Get() ? argv[1] : argv[2]);
    r->Update();
    if (r->GetErrorCode() || !r->GetOutput()->GetPointData()->GetScalars())
    {
      std::cerr << "cannot read " << (r == a.Get() ? argv[1] : argv[2]) << "\n";
      return 2;
    }
  }
  int da[3], db[3];
  a->GetOutput()->GetDimensions(da);
  b->GetOutput()->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1])
  {
    std::cerr << "sizes differ: " << da[0] << "x" << da[1] << " vs " << db[0] << "x" << db[1]
              << "\n";
    return 1;
  }
  vtkDataArray* x = a->GetOutput()->GetPointData()->GetScalars();
  vtkDataArray* y = b->GetOutput()->GetPointData()->GetScalars();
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
  std::cout << "max channel difference " << worst << "/255 (tolerance " << tol << "), " << lit
            << " lit channels in " << argv[1] << "\n";
  if (lit == 0)
  {
    std::cout << "the reference image is black: nothing was compared\n";
    return 1;
  }
  return worst <= tol ? 0 : 1;
}
