// Writing an extraction result: JSON (DESIGN.md section 6, version 1), legacy VTK polydata with
// the per-point values as point data (for ParaView), and OBJ with `l` polylines.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ridges/extract/ridge_types.hpp"

namespace ridges {

using Json = nlohmann::ordered_json;

// The whole result document; `source` and `parameters` are copied in as given.
Json result_to_json(const ExtractionResult& result, const Json& source, const Json& parameters);

// Throw ridges::Error when the file cannot be written.
void write_text_file(const std::string& path, const std::string& text);
std::string result_to_vtk(const ExtractionResult& result);
std::string result_to_obj(const ExtractionResult& result);

// Throws ridges::Error unless `path` can be created or overwritten (checked before long work).
void check_writable(const std::string& path);

}  // namespace ridges
