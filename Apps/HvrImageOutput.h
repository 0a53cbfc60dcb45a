// hybrid-render's output files: the image writer for an extension, and checking up front
// that an output file can be written.
#ifndef HvrImageOutput_h
#define HvrImageOutput_h

#include "vtkImageWriter.h"
#include "vtkSmartPointer.h"

#include <string>

namespace hvr
{
/// The image types --output writes, for messages: ".png, .jpg/.jpeg, ...".
const char* ImageTypes();

/// A writer for the file's extension (case-insensitive: .png, .jpg, .jpeg, .tif, .tiff,
/// .bmp, .ppm), nullptr for any other.
vtkSmartPointer<vtkImageWriter> NewImageWriter(const std::string& file);

/// Throws hvr::CLIError (exit code 1) naming `flag` when `file` cannot be written: its folder
/// does not exist, is not a folder or is not writable, or the file is a folder or read-only.
/// Creates nothing.
void CheckWritable(const std::string& flag, const std::string& file);
} // namespace hvr

#endif
