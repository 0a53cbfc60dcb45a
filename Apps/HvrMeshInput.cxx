#include "HvrMeshInput.h"

#include "HvrCLIError.h"

#include "vtkAlgorithm.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLPUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>

namespace hvr
{
namespace
{
[[noreturn]] void BadInput(const std::string& message)
{
  throw CLIError(message, 1);
}

std::string Quoted(const std::string& file)
{
  return "'" + file + "'";
}

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// The extension of `file` in lower case, with the dot ("" when none).
std::string Extension(const std::string& file)
{
  const size_t slash = file.find_last_of('/');
  const size_t dot = file.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  return Lower(file.substr(dot));
}

std::string Directory(const std::string& file)
{
  const size_t slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

/// Up to `limit` bytes from the start of the file.
std::string Head(const std::string& file, size_t limit)
{
  std::ifstream in(file, std::ios::binary);
  std::string s(limit, '\0');
  in.read(&s[0], static_cast<std::streamsize>(limit));
  s.resize(static_cast<size_t>(in.gcount()));
  return s;
}

// ---- VTK's own messages while a reader runs.

/// Collects the errors and warnings that VTK objects (readers, their XML parser, the
/// decompressors) report through vtkErrorMacro/vtkWarningMacro, instead of printing them.
class CaptureWindow : public vtkOutputWindow
{
public:
  static CaptureWindow* New();
  vtkTypeMacro(CaptureWindow, vtkOutputWindow);
  void DisplayErrorText(const char* text) override { this->Add(this->Errors, text); }
  void DisplayWarningText(const char* text) override { this->Add(this->Warnings, text); }
  void DisplayGenericWarningText(const char* text) override { this->Add(this->Warnings, text); }
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;

private:
  // "ERROR: In FILE, line N\nvtkClass (0x...): message\n\n" -> "message". The executive's
  // "Algorithm ... returned failure for request" repeats what the reader said.
  void Add(std::vector<std::string>& to, const char* text)
  {
    std::string s = text ? text : "";
    const size_t nl = s.find('\n');
    if (s.compare(0, 3, "ERR") == 0 || s.compare(0, 4, "Warn") == 0)
    {
      s = nl == std::string::npos ? s : s.substr(nl + 1);
    }
    const size_t obj = s.find("): ");
    if (obj != std::string::npos && obj < 80)
    {
      s = s.substr(obj + 3);
    }
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    {
      s.pop_back();
    }
    if (!s.empty() && s.find("returned failure for request") == std::string::npos &&
      std::find(to.begin(), to.end(), s) == to.end())
    {
      to.push_back(s);
    }
  }
};
vtkStandardNewMacro(CaptureWindow);

/// While alive, VTK's errors and warnings go to Window instead of stderr.
class ScopedCapture
{
public:
  ScopedCapture()
    : Previous(vtkOutputWindow::GetInstance())
    , Verbosity(vtkLogger::GetCurrentVerbosityCutoff())
  {
    vtkOutputWindow::SetInstance(this->Window);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~ScopedCapture()
  {
    vtkOutputWindow::SetInstance(this->Previous);
    vtkLogger::SetStderrVerbosity(this->Verbosity);
  }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;
  vtkNew<CaptureWindow> Window;

private:
  vtkSmartPointer<vtkOutputWindow> Previous;
  vtkLogger::Verbosity Verbosity;
};

std::string JoinMessages(const std::vector<std::string>& messages)
{
  std::string s;
  for (size_t i = 0; i < messages.size() && i < 4; ++i)
  {
    s += "\n  " + messages[i];
  }
  return s;
}

/// Runs the reader; throws with the reader's own messages (and what they mean) when it
/// reported errors.
void RunReader(vtkAlgorithm* reader, const std::string& file)
{
  ScopedCapture capture;
  reader->Update();
  const auto& errors = capture.Window->Errors;
  if (errors.empty())
  {
    return;
  }
  const std::string all = JoinMessages(errors);
  std::string what = "could not read " + Quoted(file);
  if (all.find("Error parsing XML") != std::string::npos)
  {
    what += ": its XML is not well formed (a truncated, corrupt or non-VTK file)";
  }
  else if (all.find("uncompress") != std::string::npos ||
    all.find("data header") != std::string::npos ||
    all.find("not long enough") != std::string::npos || all.find("too short") != std::string::npos)
  {
    what += ": its data is truncated or corrupt";
  }
  else if (all.find("cannot be read") != std::string::npos)
  {
    what += ": a file it refers to cannot be read";
  }
  BadInput(what + "; the reader says:" + all);
}

// ---- XML VTK files.

/// The type attribute of the <VTKFile> element at the start of `head` ("" when none).
std::string XMLFileType(const std::string& head)
{
  static const std::regex type("<VTKFile[^>]*\\btype=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(head, m, type) ? m[1].str() : "";
}

/// What the file looks like when it is not a VTK XML file.
std::string NotXMLHint(const std::string& head)
{
  if (head.compare(0, 22, "# vtk DataFile Version") == 0)
  {
    return " (it is a legacy VTK file: name it .vtk)";
  }
  if (head.compare(0, 3, "CDF") == 0 || head.compare(0, 4, "\x89HDF") == 0)
  {
    return " (it is netCDF/HDF5 data, as Exodus II files are)";
  }
  if (head.compare(0, 5, "<?xml") == 0 || head.compare(0, 1, "<") == 0)
  {
    return " (it is XML, but has no <VTKFile type=\"...\"> element)";
  }
  return "";
}

/// Refuses XML VTK files of dataset types that are not unstructured grids.
void CheckXMLType(const std::string& file, const std::string& type, const std::string& expected)
{
  if (type == expected)
  {
    return;
  }
  const bool surface = type == "PolyData" || type == "PPolyData";
  BadInput(Quoted(file) + " is a VTK XML " + type + " file" +
    (surface ? " (surfaces, lines and points, as .vtp files hold: no volume cells)" : "") +
    ", not an unstructured grid (" + expected +
    "); hybrid-render renders unstructured grids (tetrahedra, hexahedra, wedges, pyramids): "
    "convert it, e.g. with ParaView's Tetrahedralize filter, and save it as .vtu");
}

/// The piece files a .pvtu lists (Source attributes), relative to its folder.
void CheckPieces(const std::string& file, const std::string& text)
{
  static const std::regex source("<Piece[^>]*\\bSource=\"([^\"]*)\"");
  int index = 0, found = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), source);
       it != std::sregex_iterator();
       ++it, ++index)
  {
    const std::string piece = (*it)[1].str();
    const std::string path =
      piece.empty() || piece[0] == '/' ? piece : Directory(file) + "/" + piece;
    if (!std::ifstream(path).good())
    {
      BadInput("piece " + std::to_string(index) + " of " + Quoted(file) + ", " + Quoted(piece) +
        ", cannot be opened (looked for " + Quoted(path) + ")");
    }
    ++found;
  }
  if (found == 0)
  {
    BadInput(Quoted(file) + " lists no pieces (no <Piece Source=\"...\"> elements)");
  }
}

vtkSmartPointer<vtkUnstructuredGrid> ReadXML(const std::string& file, const std::string& ext)
{
  const std::string head = Head(file, 1 << 16);
  if (head.empty())
  {
    BadInput(Quoted(file) + " is empty");
  }
  const std::string type = XMLFileType(head);
  if (type.empty())
  {
    BadInput(Quoted(file) + " is not a VTK XML file" + NotXMLHint(head));
  }
  if (ext == ".pvtu")
  {
    CheckXMLType(file, type, "PUnstructuredGrid");
    CheckPieces(file, Head(file, 64 << 20));
    vtkNew<vtkXMLPUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    RunReader(reader, file);
    return reader->GetOutput();
  }
  CheckXMLType(file, type, "UnstructuredGrid");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  RunReader(reader, file);
  return reader->GetOutput();
}

// ---- Legacy VTK files.

vtkSmartPointer<vtkUnstructuredGrid> ReadLegacy(const std::string& file)
{
  const std::string head = Head(file, 256);
  if (head.empty())
  {
    BadInput(Quoted(file) + " is empty");
  }
  if (head.compare(0, 22, "# vtk DataFile Version") != 0)
  {
    BadInput(Quoted(file) + " is not a legacy VTK file (it does not start with '# vtk DataFile " +
      "Version')" + (XMLFileType(head).empty() ? "" : ": it is a VTK XML file"));
  }
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  if (!reader->IsFileUnstructuredGrid())
  {
    const char* kind = reader->IsFilePolyData() ? "polydata (surfaces, no volume cells)"
      : reader->IsFileStructuredPoints()        ? "structured points (an image)"
      : reader->IsFileStructuredGrid()          ? "structured grid"
      : reader->IsFileRectilinearGrid()         ? "rectilinear grid"
                                                : "file of another kind";
    BadInput(Quoted(file) + " is not a legacy VTK unstructured grid: it is a legacy VTK " + kind);
  }
  RunReader(reader, file);
  return reader->GetOutput();
}
} // namespace

vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file,
  std::vector<std::string>& /*notes*/)
{
  if (!std::ifstream(file).good())
  {
    BadInput("cannot open input file " + Quoted(file));
  }
  const std::string ext = Extension(file);
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (ext == ".vtu" || ext == ".pvtu")
  {
    grid = ReadXML(file, ext);
  }
  else if (ext == ".vtk")
  {
    grid = ReadLegacy(file);
  }
  else
  {
    throw CLIError("--input: unsupported file type (use .vtu, .pvtu or .vtk): " + Quoted(file), 2);
  }
  if (!grid || grid->GetNumberOfPoints() == 0)
  {
    BadInput(Quoted(file) + " holds no points: nothing to render");
  }
  if (grid->GetNumberOfCells() == 0)
  {
    BadInput(Quoted(file) + " holds an unstructured grid of " +
      std::to_string(grid->GetNumberOfPoints()) + " points but no cells: nothing to render");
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
