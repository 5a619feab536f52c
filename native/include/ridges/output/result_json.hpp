// The JSON result (DESIGN.md section 6, version 1): the only place that makes it.
#pragma once

#include <nlohmann/json.hpp>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/run/extraction_run.hpp"

namespace ridges {

using Json = nlohmann::ordered_json;

// The whole document of a run: source, parameters, ridges, umbilics, stats.
Json run_result_json(const RunResult& run);

// The document of a bare extraction, `source` and `parameters` copied in as given.
Json result_to_json(const ExtractionResult& result, const Json& source, const Json& parameters);

}  // namespace ridges
