// Which reader a file goes to, by its name (".nii.gz" counts as one extension): the one place
// that knows the file types, for load_source, convert and the point readers.
#pragma once

#include <string>

namespace ridges {

enum class FileType { BSplineModel, Vdb, Nrrd, Nifti, Raw, Mesh, Points, Unknown };

// The lower-case extension, e.g. ".nii.gz", ".ply", "" when there is none.
std::string file_extension(const std::string& path);
FileType file_type(const std::string& path);
// The extensions load_source reads, for messages: ".rbs .vdb .nrrd ...".
const char* supported_extensions();

}  // namespace ridges
