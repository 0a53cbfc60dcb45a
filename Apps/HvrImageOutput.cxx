#include "HvrImageOutput.h"

#include "HvrCLIError.h"

#include "vtkBMPWriter.h"
#include "vtkJPEGWriter.h"
#include "vtkPNGWriter.h"
#include "vtkPNMWriter.h"
#include "vtkTIFFWriter.h"

#include <algorithm>
#include <cctype>
#include <sys/stat.h>
#include <unistd.h>

namespace hvr
{
namespace
{
std::string LowerExtension(const std::string& file)
{
  const size_t slash = file.find_last_of('/');
  const size_t dot = file.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  std::string ext = file.substr(dot);
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
} // namespace

const char* ImageTypes()
{
  return ".png, .jpg/.jpeg, .tif/.tiff, .bmp or .ppm";
}

vtkSmartPointer<vtkImageWriter> NewImageWriter(const std::string& file)
{
  const std::string ext = LowerExtension(file);
  if (ext == ".png")
  {
    return vtkSmartPointer<vtkPNGWriter>::New();
  }
  if (ext == ".jpg" || ext == ".jpeg")
  {
    return vtkSmartPointer<vtkJPEGWriter>::New();
  }
  if (ext == ".tif" || ext == ".tiff")
  {
    return vtkSmartPointer<vtkTIFFWriter>::New();
  }
  if (ext == ".bmp")
  {
    return vtkSmartPointer<vtkBMPWriter>::New();
  }
  if (ext == ".ppm")
  {
    return vtkSmartPointer<vtkPNMWriter>::New();
  }
  return nullptr;
}

void CheckWritable(const std::string& flag, const std::string& file)
{
  auto bad = [&](const std::string& why) { throw CLIError(flag + ": " + why, 1); };
  struct stat st;
  if (stat(file.c_str(), &st) == 0)
  {
    if (S_ISDIR(st.st_mode))
    {
      bad("'" + file + "' is a folder, not a file");
    }
    if (access(file.c_str(), W_OK) != 0)
    {
      bad("'" + file + "' exists and is not writable");
    }
    return;
  }
  const size_t slash = file.find_last_of('/');
  const std::string folder =
    slash == std::string::npos ? "." : (slash == 0 ? "/" : file.substr(0, slash));
  if (stat(folder.c_str(), &st) != 0)
  {
    bad("the folder '" + folder + "' does not exist (hybrid-render creates no folders)");
  }
  if (!S_ISDIR(st.st_mode))
  {
    bad("'" + folder + "' is not a folder");
  }
  if (access(folder.c_str(), W_OK | X_OK) != 0)
  {
    bad("the folder '" + folder + "' is not writable");
  }
}
} // namespace hvr
