// Helpers for the VTK-level tests.
#ifndef HvrVTKTestUtilities_h
#define HvrVTKTestUtilities_h

#include "vtkCommand.h"
#include "vtkSmartPointer.h"

#include <functional>
#include <string>
#include <vector>

class vtkRenderWindow;
class vtkUnstructuredGrid;

namespace hvrtest
{
/// Command-line options every test gets: -B baseline directory, -T temporary directory.
struct TestArgs
{
  std::string Baselines;
  std::string Temporary = ".";
  std::vector<std::string> Rest;
  TestArgs(int argc, char* argv[]);
  bool Has(const std::string& flag) const;
  std::string Value(const std::string& flag) const;
};

/// n x n x n VTK_HEXAHEDRON cells over [lo, hi] with point scalars "s" = f(x, y, z).
vtkSmartPointer<vtkUnstructuredGrid> HexGrid(int n,
  const double lo[3],
  const double hi[3],
  const std::function<double(double, double, double)>& f);

/// Writes the window to a PNG file.
void WritePNG(vtkRenderWindow* win, const std::string& file);

/// Window pixels as RGB bytes (bottom row first).
std::vector<unsigned char> GrabRGB(vtkRenderWindow* win, int& w, int& h);

/// Compares the window with baseline <dir>/<name>.png: prints the maximum channel
/// difference and the number of pixels differing by more than 1, writes the current image to
/// <temp>/<name>.png; passes if the maximum difference is <= maxDiff. A missing baseline is
/// a failure (the current image is left in <temp> to be reviewed and copied).
/// Not vtkRegressionTestImage: its thresholded, shifted and summed error lets every channel be
/// off by 105/255 and hides a few wrong pixels, while this bounds every channel of every pixel
/// (see HybridVolumeImageDiff.cxx for what VTK 9.2's check does).
bool CompareWithBaseline(vtkRenderWindow* win,
  const TestArgs& args,
  const std::string& name,
  int maxDiff);

/// Counts error and warning events of an object and keeps the last messages.
class MessageCounter : public vtkCommand
{
public:
  static MessageCounter* New() { return new MessageCounter; }
  void Execute(vtkObject*, unsigned long event, void* data) override;
  int Errors = 0;
  int Warnings = 0;
  std::string Last;
  void Reset()
  {
    this->Errors = this->Warnings = 0;
    this->Last.clear();
  }
};

/// Check helper: prints and counts failures.
struct Checker
{
  int Failures = 0;
  bool operator()(bool ok, const std::string& what);
  int Result() const { return this->Failures == 0 ? 0 : 1; }
};
} // namespace hvrtest

#endif
