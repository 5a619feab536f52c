// The whole method on one surface, as a sequence of stages (each with its own header):
// surface_cells -> seeds -> umbilics -> tracing -> classification, then the user's filters.
#pragma once

#include "ridges/extract/extraction_options.hpp"
#include "ridges/extract/extraction_result.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

// `options` must be valid (run/settings.hpp validates them for every front end). Throws
// ridges::Error when there is no surface at the isovalue and ridges::Cancelled through
// `control`, whose progress goes from 0 to 1 over the stages.
ExtractionResult extract_ridges(const Surface& surface, const ExtractionOptions& options = {},
                                const RunControl& control = {});

}  // namespace ridges
