// hybrid-render's output files: the image writer for an extension, and checking up front
// that an output file can be written.
#ifndef HvrImageOutput_h
#define HvrImageOutput_h

#include "vtkImageWriter.h"
#include "vtkSmartPointer.h"

class vtkFloatArray;
class vtkImageData;

#include <string>

namespace hvr
{
/// The image types --output writes, for messages: ".png, .jpg/.jpeg, ...".
const char* ImageTypes();

/// A writer for the file's extension (case-insensitive: .png, .jpg, .jpeg, .tif, .tiff,
/// .bmp, .ppm), nullptr for any other.
vtkSmartPointer<vtkImageWriter> NewImageWriter(const std::string& file);

/// The mapper's image (`rgba`: width x height premultiplied RGBA floats, row 0 at the bottom)
/// over a background colour, as 8-bit RGB: the bytes an OpenGL window shows when the image is
/// drawn as the mapper's Render() draws it (each channel rounded to a byte, then blended with
/// GL_ONE, GL_ONE_MINUS_SRC_ALPHA over the background cleared to bytes). nullptr if `rgba`
/// does not hold width x height pixels.
vtkSmartPointer<vtkImageData> ComposeOverBackground(vtkFloatArray* rgba,
  int width,
  int height,
  const double background[3]);

/// Throws hvr::CLIError (exit code 1) naming `flag` when `file` cannot be written: its folder
/// does not exist, is not a folder or is not writable, or the file is a folder or read-only.
/// Creates nothing.
void CheckWritable(const std::string& flag, const std::string& file);
} // namespace hvr

#endif
