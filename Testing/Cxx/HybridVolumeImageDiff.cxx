// HybridVolumeImageDiff A.png B.png MAXDIFF: prints the maximum channel difference of two
// images of the same size (0..255) and exits 0 if it is <= MAXDIFF, 1 otherwise.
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
