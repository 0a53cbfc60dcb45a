#include "HvrImageOutput.h"

#include "HvrCLIError.h"

#include "vtkBMPWriter.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkJPEGWriter.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPNMWriter.h"
#include "vtkPointData.h"
#include "vtkTIFFWriter.h"
#include "vtkUnsignedCharArray.h"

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

/// A channel of the mapper's image as the byte it is drawn with (HvrImageDraw::DrawFloats).
int ToByte(float v)
{
  const float b = v * 255.f + 0.5f;
  return static_cast<int>(b <= 0.f ? 0.f : (b >= 255.f ? 255.f : b));
}

/// x * y / 255 rounded to nearest, as unorm8 blending computes it.
int MulNorm(int x, int y)
{
  const int p = x * y + 128;
  return (p + (p >> 8)) >> 8;
}
} // namespace

vtkSmartPointer<vtkImageData> ComposeOverBackground(vtkFloatArray* rgba,
  int width,
  int height,
  const double background[3])
{
  const vtkIdType n = static_cast<vtkIdType>(width) * height;
  if (!rgba || width <= 0 || height <= 0 || rgba->GetNumberOfComponents() != 4 ||
    rgba->GetNumberOfTuples() != n)
  {
    return nullptr;
  }
  int bg[3];
  for (int c = 0; c < 3; ++c)
  {
    bg[c] = ToByte(static_cast<float>(background[c]));
  }
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(n);
  const float* in = rgba->GetPointer(0);
  unsigned char* out = rgb->GetPointer(0);
  for (vtkIdType p = 0; p < n; ++p)
  {
    const int keep = 255 - ToByte(in[4 * p + 3]);
    for (int c = 0; c < 3; ++c)
    {
      out[3 * p + c] =
        static_cast<unsigned char>(std::min(255, ToByte(in[4 * p + c]) + MulNorm(bg[c], keep)));
    }
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->GetPointData()->SetScalars(rgb);
  return image;
}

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
