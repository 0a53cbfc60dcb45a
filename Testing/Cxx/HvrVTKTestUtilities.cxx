#include "HvrVTKTestUtilities.h"

#include "vtkCellArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkWindowToImageFilter.h"

#include <cstdlib>
#include <fstream>
#include <iostream>

namespace hvrtest
{
TestArgs::TestArgs(int argc, char* argv[])
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-B" && i + 1 < argc)
    {
      this->Baselines = argv[++i];
    }
    else if (a == "-T" && i + 1 < argc)
    {
      this->Temporary = argv[++i];
    }
    else
    {
      this->Rest.push_back(a);
    }
  }
}

bool TestArgs::Has(const std::string& flag) const
{
  for (const auto& r : this->Rest)
  {
    if (r == flag)
    {
      return true;
    }
  }
  return false;
}

std::string TestArgs::Value(const std::string& flag) const
{
  for (size_t i = 0; i + 1 < this->Rest.size(); ++i)
  {
    if (this->Rest[i] == flag)
    {
      return this->Rest[i + 1];
    }
  }
  return std::string();
}

vtkSmartPointer<vtkUnstructuredGrid> HexGrid(int n,
  const double lo[3],
  const double hi[3],
  const std::function<double(double, double, double)>& f)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  const int np = n + 1;
  for (int k = 0; k < np; ++k)
  {
    for (int j = 0; j < np; ++j)
    {
      for (int i = 0; i < np; ++i)
      {
        const double p[3] = { lo[0] + (hi[0] - lo[0]) * i / n,
          lo[1] + (hi[1] - lo[1]) * j / n,
          lo[2] + (hi[2] - lo[2]) * k / n };
        pts->InsertNextPoint(p);
        s->InsertNextValue(static_cast<float>(f(p[0], p[1], p[2])));
      }
    }
  }
  grid->SetPoints(pts);
  grid->GetPointData()->SetScalars(s);
  grid->Allocate(static_cast<vtkIdType>(n) * n * n);
  auto id = [np](int i, int j, int k) { return static_cast<vtkIdType>((k * np + j) * np + i); };
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k),
          id(i + 1, j, k),
          id(i + 1, j + 1, k),
          id(i, j + 1, k),
          id(i, j, k + 1),
          id(i + 1, j, k + 1),
          id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
    }
  }
  return grid;
}

namespace
{
// The window's last frame as RGB, without rendering another.
vtkSmartPointer<vtkWindowToImageFilter> Grab(vtkRenderWindow* win)
{
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  return grab;
}
} // namespace

void WritePNG(vtkRenderWindow* win, const std::string& file)
{
  auto grab = Grab(win);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
}

std::vector<unsigned char> GrabRGB(vtkRenderWindow* win, int& w, int& h)
{
  auto grab = Grab(win);
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  w = dims[0];
  h = dims[1];
  auto* data = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  return std::vector<unsigned char>(data->GetPointer(0), data->GetPointer(0) + 3 * w * h);
}

bool CompareWithBaseline(vtkRenderWindow* win,
  const TestArgs& args,
  const std::string& name,
  int maxDiff)
{
  auto grab = Grab(win);
  const std::string current = args.Temporary + "/" + name + ".png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(current.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();

  const std::string baseline = args.Baselines + "/" + name + ".png";
  if (!std::ifstream(baseline).good())
  {
    std::cerr << "missing baseline " << baseline << " (current image: " << current << ")\n";
    return false;
  }
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkImageData* b = reader->GetOutput();
  vtkImageData* c = grab->GetOutput();
  int bd[3], cd[3];
  b->GetDimensions(bd);
  c->GetDimensions(cd);
  if (bd[0] != cd[0] || bd[1] != cd[1])
  {
    std::cerr << name << ": baseline is " << bd[0] << "x" << bd[1] << ", image is " << cd[0] << "x"
              << cd[1] << "\n";
    return false;
  }
  vtkDataArray* ba = b->GetPointData()->GetScalars();
  vtkDataArray* ca = c->GetPointData()->GetScalars();
  const int bc = ba->GetNumberOfComponents();
  int worst = 0;
  long long over1 = 0;
  for (vtkIdType p = 0; p < static_cast<vtkIdType>(cd[0]) * cd[1]; ++p)
  {
    int pixelWorst = 0;
    for (int k = 0; k < 3; ++k)
    {
      const int d = std::abs(static_cast<int>(ba->GetComponent(p, k < bc ? k : 0)) -
        static_cast<int>(ca->GetComponent(p, k)));
      pixelWorst = std::max(pixelWorst, d);
    }
    worst = std::max(worst, pixelWorst);
    over1 += pixelWorst > 1;
  }
  std::cout << name << ": max channel difference " << worst << "/255 (tolerance " << maxDiff
            << "), " << over1 << " pixels differ by more than 1\n";
  return worst <= maxDiff;
}

void MessageCounter::Execute(vtkObject*, unsigned long event, void* data)
{
  if (event == vtkCommand::ErrorEvent)
  {
    ++this->Errors;
  }
  else if (event == vtkCommand::WarningEvent)
  {
    ++this->Warnings;
  }
  this->Last = data ? static_cast<const char*>(data) : "";
}

bool Checker::operator()(bool ok, const std::string& what)
{
  std::cout << (ok ? "ok   " : "FAIL ") << what << "\n";
  if (!ok)
  {
    ++this->Failures;
  }
  return ok;
}
} // namespace hvrtest
