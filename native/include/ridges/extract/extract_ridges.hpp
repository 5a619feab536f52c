// The whole method on one surface: surface cells, seeds, umbilics, tracing, classification.
#pragma once

#include "ridges/extract/extraction_options.hpp"
#include "ridges/extract/ridge_types.hpp"
#include "ridges/surface.hpp"

namespace ridges {

// Throws ridges::Error for bad options or when there is no surface at the isovalue, and
// ridges::Cancelled when options.cancel is set during the run.
ExtractionResult extract_ridges(const Surface& surface, const ExtractionOptions& options = {});

}  // namespace ridges
