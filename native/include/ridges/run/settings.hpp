// The allowed range of every numeric setting, in one table that the CLI, the C ABI (and through
// it the add-on, ridges_setting_range) and run_extraction all check against.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ridges/extract/extraction_options.hpp"
#include "ridges/readers/load_source.hpp"

namespace ridges {

struct SettingRange {
  const char* name;  // as in ridges_params and the CLI (without "--", '_' for '-')
  double lo, hi;     // allowed: lo <= value <= hi, or lo < value < hi when open
  bool open = false;
  bool zero_is_automatic = false;  // 0 is allowed too, and means "choose for me"
};

const std::vector<SettingRange>& setting_ranges();
// Empty for an unknown name.
std::optional<SettingRange> setting_range(const std::string& name);

// Throw ridges::Error naming the setting and its range.
void validate_source_spec(const SourceSpec& spec);
void validate_extraction_options(const ExtractionOptions& options);

}  // namespace ridges
