#include "HvrMeshInput.h"

#include "HvrCLIError.h"

#include "vtkAlgorithm.h"
#include "vtkAppendFilter.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkExodusIIReader.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLMultiBlockDataReader.h"
#include "vtkXMLPUnstructuredGridReader.h"
#include "vtkXMLPartitionedDataSetCollectionReader.h"
#include "vtkXMLPartitionedDataSetReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <regex>
#include <set>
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
/// reported errors. Its warnings become notes.
void RunReader(vtkAlgorithm* reader, const std::string& file, std::vector<std::string>& notes)
{
  ScopedCapture capture;
  reader->Update();
  const auto& errors = capture.Window->Errors;
  if (errors.empty())
  {
    for (const auto& w : capture.Window->Warnings)
    {
      notes.push_back("reading " + Quoted(file) + ", VTK warned: " + w);
    }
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

/// Refuses an XML VTK file of a dataset type that holds no unstructured grids.
[[noreturn]] void CheckXMLType(const std::string& file, const std::string& type)
{
  const bool surface = type == "PolyData" || type == "PPolyData";
  BadInput(Quoted(file) + " is a VTK XML " + type + " file" +
    (surface ? " (surfaces, lines and points, as .vtp files hold: no volume cells)" : "") +
    ", not an unstructured grid; hybrid-render renders unstructured grids (tetrahedra, "
    "hexahedra, wedges, pyramids) and collections of them: convert it, e.g. with ParaView's "
    "Tetrahedralize filter, and save it as .vtu");
}

/// The files that a .pvtu (<Piece Source=...>) or a .vtm/.vtpd/.vtpc (<DataSet file=...>)
/// refers to exist, relative to its folder.
void CheckReferencedFiles(const std::string& file, const std::string& type)
{
  const bool pieces = type == "PUnstructuredGrid";
  const std::string text = Head(file, 64 << 20);
  static const std::regex source("<Piece[^>]*\\bSource=\"([^\"]*)\"");
  static const std::regex dataset("<DataSet[^>]*\\bfile=\"([^\"]*)\"");
  int index = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pieces ? source : dataset);
       it != std::sregex_iterator();
       ++it, ++index)
  {
    const std::string ref = (*it)[1].str();
    const std::string path = !ref.empty() && ref[0] == '/' ? ref : Directory(file) + "/" + ref;
    if (ref.empty() || !std::ifstream(path).good())
    {
      BadInput(std::string(pieces ? "piece " : "block ") + std::to_string(index) + " of " +
        Quoted(file) + ", " + Quoted(ref) + ", cannot be opened (looked for " + Quoted(path) + ")");
    }
  }
  if (index == 0 && pieces)
  {
    BadInput(Quoted(file) + " lists no pieces (no <Piece Source=\"...\"> elements)");
  }
}

/// The leaves of a composite dataset merged into one unstructured grid. Leaves that are not
/// unstructured grids with cells are left out (with a note); arrays that some blocks lack
/// are dropped by the merge (with a note).
vtkSmartPointer<vtkUnstructuredGrid> MergeBlocks(vtkCompositeDataSet* data,
  const std::string& file,
  std::vector<std::string>& notes)
{
  std::vector<vtkUnstructuredGrid*> grids;
  std::map<std::string, int> leftOut;
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(data->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    auto* ug = vtkUnstructuredGrid::SafeDownCast(leaf);
    if (ug && ug->GetNumberOfCells() > 0)
    {
      grids.push_back(ug);
    }
    else if (leaf)
    {
      ++leftOut[ug ? "unstructured grid without cells" : leaf->GetClassName()];
    }
  }
  std::string others;
  for (const auto& kv : leftOut)
  {
    others += (others.empty() ? "" : ", ") + std::to_string(kv.second) + " " + kv.first;
  }
  if (grids.empty())
  {
    BadInput(Quoted(file) + " holds no unstructured grid with cells" +
      (others.empty() ? std::string(" (no blocks)") : " (its blocks: " + others + ")"));
  }
  if (!others.empty())
  {
    notes.push_back(
      "left out of " + Quoted(file) + " (not unstructured grids with cells): " + others);
  }
  if (grids.size() == 1)
  {
    return grids[0];
  }
  vtkNew<vtkAppendFilter> append;
  for (auto* g : grids)
  {
    append->AddInputData(g);
  }
  append->Update();
  vtkSmartPointer<vtkUnstructuredGrid> merged = append->GetOutput();
  notes.push_back("merged " + std::to_string(grids.size()) + " blocks of " + Quoted(file));
  return merged;
}

/// Reads with the reader that the VTKFile type names.
vtkSmartPointer<vtkUnstructuredGrid> ReadXMLOfType(const std::string& file,
  const std::string& type,
  std::vector<std::string>& notes)
{
  vtkSmartPointer<vtkXMLReader> reader;
  if (type == "UnstructuredGrid")
  {
    reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  }
  else if (type == "PUnstructuredGrid")
  {
    reader = vtkSmartPointer<vtkXMLPUnstructuredGridReader>::New();
  }
  else if (type == "vtkMultiBlockDataSet")
  {
    reader = vtkSmartPointer<vtkXMLMultiBlockDataReader>::New();
  }
  else if (type == "vtkPartitionedDataSet")
  {
    reader = vtkSmartPointer<vtkXMLPartitionedDataSetReader>::New();
  }
  else if (type == "vtkPartitionedDataSetCollection")
  {
    reader = vtkSmartPointer<vtkXMLPartitionedDataSetCollectionReader>::New();
  }
  else
  {
    CheckXMLType(file, type);
  }
  if (type != "UnstructuredGrid")
  {
    CheckReferencedFiles(file, type);
  }
  reader->SetFileName(file.c_str());
  RunReader(reader, file, notes);
  vtkDataObject* out = reader->GetOutputDataObject(0);
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(out))
  {
    return MergeBlocks(composite, file, notes);
  }
  return vtkUnstructuredGrid::SafeDownCast(out);
}

vtkSmartPointer<vtkUnstructuredGrid> ReadXML(const std::string& file,
  std::vector<std::string>& notes)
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
  return ReadXMLOfType(file, type, notes);
}

// ---- Legacy VTK files.

vtkSmartPointer<vtkUnstructuredGrid> ReadLegacy(const std::string& file,
  std::vector<std::string>& notes)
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
  RunReader(reader, file, notes);
  return reader->GetOutput();
}

// ---- Exodus II files.

vtkSmartPointer<vtkUnstructuredGrid> ReadExodus(const std::string& file,
  std::vector<std::string>& notes)
{
  const std::string head = Head(file, 8);
  if (head.empty())
  {
    BadInput(Quoted(file) + " is empty");
  }
  if (head.compare(0, 3, "CDF") != 0 && head.compare(0, 4, "\x89HDF") != 0)
  {
    BadInput(Quoted(file) + " is not an Exodus II file (those are netCDF or HDF5 data)");
  }
  vtkNew<vtkExodusIIReader> reader;
  {
    ScopedCapture capture; // CanReadFile reports through vtkErrorMacro too
    if (!reader->CanReadFile(file.c_str()))
    {
      BadInput(
        "the Exodus II reader cannot open " + Quoted(file) + JoinMessages(capture.Window->Errors));
    }
  }
  reader->SetFileName(file.c_str());
  {
    ScopedCapture capture;
    reader->UpdateInformation();
  }
  reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  const int steps = reader->GetNumberOfTimeSteps();
  if (steps > 1)
  {
    notes.push_back("read time step 0 of " + std::to_string(steps) + " of " + Quoted(file));
  }
  RunReader(reader, file, notes);
  auto* composite = vtkCompositeDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!composite)
  {
    BadInput("the Exodus II reader gave no blocks for " + Quoted(file));
  }
  return MergeBlocks(composite, file, notes);
}
} // namespace

const char* SupportedInputs()
{
  return "VTK XML .vtu, .pvtu, .vtm, .vtpd, .vtpc; legacy VTK .vtk; Exodus II .e, .exo, .ex2, "
         ".exii, .g, .gen";
}

vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file,
  std::vector<std::string>& notes)
{
  if (!std::ifstream(file).good())
  {
    BadInput("cannot open input file " + Quoted(file));
  }
  const std::string ext = Extension(file);
  static const std::set<std::string> xml = { ".vtu", ".pvtu", ".vtm", ".vtmb", ".vtpd", ".vtpc" };
  static const std::set<std::string> exodus = { ".e", ".exo", ".ex2", ".exii", ".g", ".gen" };
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (xml.count(ext))
  {
    grid = ReadXML(file, notes);
  }
  else if (ext == ".vtk")
  {
    grid = ReadLegacy(file, notes);
  }
  else if (exodus.count(ext))
  {
    grid = ReadExodus(file, notes);
  }
  else
  {
    throw CLIError("--input: unsupported file type " + Quoted(ext) + " (" + SupportedInputs() +
        "): " + Quoted(file),
      2);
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

std::string ScalarChoice::Describe() const
{
  std::string d = std::string(this->CellData ? "cell" : "point") + " array '" + this->Name + "'";
  if (this->NumberOfComponents > 1)
  {
    d +=
      this->Component < 0 ? " (magnitude)" : " (component " + std::to_string(this->Component) + ")";
  }
  return d;
}

bool IsBookkeepingArray(vtkDataArray* array)
{
  if (array->GetDataType() == VTK_ID_TYPE)
  {
    return true;
  }
  const std::string name = array->GetName() ? array->GetName() : "";
  const std::string lower = Lower(name);
  static const std::set<std::string> names = { "id",
    "ids",
    "gid",
    "globalnodeid",
    "globalelementid",
    "pedigreenodeid",
    "pedigreeelementid",
    "objectid",
    "blockid",
    "processid",
    "elementblockids",
    "cellid",
    "cellids",
    "pointid",
    "pointids",
    "nodeid",
    "elementid",
    "originalids",
    "node_id",
    "element_id",
    "cell_id",
    "point_id",
    "material",
    "materialid" };
  auto endsWith = [](const std::string& s, const char* suffix)
  {
    const std::string x = suffix;
    return s.size() > x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
  };
  return names.count(lower) > 0 || lower.compare(0, 3, "vtk") == 0 || endsWith(name, "Id") ||
    endsWith(name, "Ids") || endsWith(name, "ID") || endsWith(lower, "_id") ||
    endsWith(lower, "_ids");
}

namespace
{
/// The first one-component, non-bookkeeping array of `data` ("" when none).
std::string FirstField(vtkDataSetAttributes* data, std::vector<std::string>& skipped)
{
  for (int i = 0; i < data->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = data->GetArray(i);
    if (!a || !a->GetName())
    {
      continue;
    }
    if (a->GetNumberOfComponents() == 1 && !IsBookkeepingArray(a))
    {
      return a->GetName();
    }
    skipped.push_back(a->GetName());
  }
  return "";
}

ScalarChoice Automatic(vtkUnstructuredGrid* grid, bool cellData)
{
  ScalarChoice c;
  c.Chosen = true;
  c.CellData = cellData;
  vtkDataSetAttributes* first = cellData ? static_cast<vtkDataSetAttributes*>(grid->GetCellData())
                                         : static_cast<vtkDataSetAttributes*>(grid->GetPointData());
  vtkDataArray* active = first->GetScalars();
  if (active && active->GetNumberOfComponents() == 1)
  {
    c.Name = active->GetName() ? active->GetName() : "";
    c.Why = "the active scalars";
    return c;
  }
  std::vector<std::string> skipped;
  c.Name = FirstField(first, skipped);
  if (c.Name.empty() && !cellData)
  {
    c.CellData = true;
    c.Name = FirstField(grid->GetCellData(), skipped);
  }
  std::string list;
  for (const auto& n : skipped)
  {
    list += (list.empty() ? "" : ", ") + n;
  }
  if (c.Name.empty())
  {
    BadInput(std::string("the input has no ") + (cellData ? "cell" : "point or cell") +
      " array to render" +
      (list.empty() ? "" : " (only ids, bookkeeping or vectors: " + list + ")") +
      "; name one with --array");
  }
  c.Why = std::string("no active scalars: the first ") + (c.CellData ? "cell" : "point") +
    " array that is not an id" + (list.empty() ? "" : " (skipped " + list + ")");
  return c;
}
} // namespace

ScalarChoice ChooseScalars(vtkUnstructuredGrid* grid,
  const std::string& requested,
  bool cellData,
  int component)
{
  if (requested.empty())
  {
    return Automatic(grid, cellData);
  }
  ScalarChoice choice;
  choice.Name = requested;
  choice.CellData = cellData;
  vtkDataArray* array = GetScalars(grid, choice);
  if (!array)
  {
    ScalarChoice other = choice;
    other.CellData = !cellData;
    const bool elsewhere = GetScalars(grid, other) != nullptr;
    BadInput(std::string("no ") + (cellData ? "cell" : "point") + " array named '" + requested +
      "'" +
      (elsewhere ? std::string(" (there is a ") + (cellData ? "point" : "cell") +
            " array of that name: " + (cellData ? "drop" : "add") + " --cell-data)"
                 : ""));
  }
  const int n = array->GetNumberOfComponents();
  if (n != 1 && component < -1)
  {
    BadInput("array '" + requested + "' has " + std::to_string(n) +
      " components; choose one with --component N (0 to " + std::to_string(n - 1) +
      ") or --component magnitude");
  }
  if (component >= n && component > 0)
  {
    BadInput("--component " + std::to_string(component) + ": array '" + requested + "' has " +
      std::to_string(n) + (n == 1 ? " component" : " components") + " (0 to " +
      std::to_string(n - 1) + ")");
  }
  choice.NumberOfComponents = n;
  choice.Component = n > 1 ? component : 0;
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
