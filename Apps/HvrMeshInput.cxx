#include "HvrMeshInput.h"

#include "HvrCLIError.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLPUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <fstream>

namespace hvr
{
namespace
{
[[noreturn]] void BadInput(const std::string& message)
{
  throw CLIError(message, 1);
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
} // namespace

vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file,
  std::vector<std::string>& /*notes*/)
{
  if (!std::ifstream(file).good())
  {
    BadInput("cannot open input file '" + file + "'");
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkSmartPointer<vtkAlgorithm> reader;
  if (EndsWith(file, ".vtu"))
  {
    auto r = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    r->SetFileName(file.c_str());
    r->Update();
    grid = r->GetOutput();
    reader = r;
  }
  else if (EndsWith(file, ".pvtu"))
  {
    auto r = vtkSmartPointer<vtkXMLPUnstructuredGridReader>::New();
    r->SetFileName(file.c_str());
    r->Update();
    grid = r->GetOutput();
    reader = r;
  }
  else if (EndsWith(file, ".vtk"))
  {
    auto r = vtkSmartPointer<vtkUnstructuredGridReader>::New();
    r->SetFileName(file.c_str());
    if (!r->IsFileUnstructuredGrid())
    {
      BadInput("'" + file + "' is not a legacy VTK unstructured grid");
    }
    r->Update();
    grid = r->GetOutput();
    reader = r;
  }
  else
  {
    throw CLIError("--input: unsupported file type (use .vtu, .pvtu or .vtk): '" + file + "'", 2);
  }
  if (!grid || reader->GetErrorCode() != 0 || grid->GetNumberOfPoints() == 0)
  {
    BadInput("could not read an unstructured grid from '" + file +
      "' (note: this VTK's XML reader fails on .vtu files with appended data; write them "
      "with inline binary or ASCII data)");
  }
  return grid;
}

ScalarChoice ChooseScalars(vtkUnstructuredGrid* grid, const std::string& requested, bool cellData)
{
  ScalarChoice choice;
  choice.Name = requested;
  choice.CellData = cellData;
  vtkDataArray* array = GetScalars(grid, choice);
  if (!array)
  {
    const std::string where = cellData ? "cell" : "point";
    if (!requested.empty())
    {
      BadInput("no " + where + " array named '" + requested + "'");
    }
    BadInput("the input has no active " + where + " scalars; name one with --array");
  }
  if (array->GetNumberOfComponents() != 1)
  {
    BadInput("array '" + std::string(array->GetName() ? array->GetName() : "") + "' has " +
      std::to_string(array->GetNumberOfComponents()) + " components; need 1");
  }
  return choice;
}

vtkDataArray* GetScalars(vtkUnstructuredGrid* grid, const ScalarChoice& choice)
{
  vtkDataSetAttributes* data = choice.CellData
    ? static_cast<vtkDataSetAttributes*>(grid->GetCellData())
    : static_cast<vtkDataSetAttributes*>(grid->GetPointData());
  return choice.Name.empty() ? data->GetScalars() : data->GetArray(choice.Name.c_str());
}
} // namespace hvr
