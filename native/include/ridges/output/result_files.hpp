// Writing a result's other files: legacy VTK polydata with the per-point values as point data
// (for ParaView), OBJ with `l` polylines, the isosurface as PLY (the JSON: result_json.hpp).
#pragma once

#include <string>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/meshing/isosurface_mesh.hpp"

namespace ridges {

// Throw ridges::Error when the file cannot be written.
void write_text_file(const std::string& path, const std::string& text);
std::string result_to_vtk(const ExtractionResult& result);
std::string result_to_obj(const ExtractionResult& result);

// ASCII PLY, coordinates as they are. Throws ridges::Error when it cannot be written.
void write_ply(const SurfaceMesh& mesh, const std::string& path);

// Throws ridges::Error unless `path` can be created or overwritten (checked before long work).
void check_writable(const std::string& path);

}  // namespace ridges
