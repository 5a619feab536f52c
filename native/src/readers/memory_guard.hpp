// Refusing up front what would not fit in memory, with a message that says what to lower.
#pragma once

#include <string>

namespace ridges {

// The memory a source may plan for, on this thread while the object lives (readers check on
// the thread that loads): `gigabytes` (SourceSpec::max_memory, --max-memory), or when 0, 80 %
// of the machine's memory. Nested budgets restore the outer one.
class MemoryBudget {
 public:
  explicit MemoryBudget(double gigabytes);
  ~MemoryBudget();
  MemoryBudget(const MemoryBudget&) = delete;
  MemoryBudget& operator=(const MemoryBudget&) = delete;

 private:
  double outer_;
};

// Whether `bytes` fit in the budget (for optional work that is skipped rather than refused).
bool fits_in_memory(double bytes);

// Throws ridges::Error unless fits_in_memory(bytes); `what` names the input, `remedy` the
// option to lower.
void check_memory(double bytes, const std::string& what, const std::string& remedy);

// A count read from a file, as text for a message: it may be far beyond any integer type (a
// cast would be undefined behaviour).
std::string count_text(double count);

// A narrow band of `band_voxels` voxels of size `voxel` around a surface of `area`: ~48 bytes
// per voxel (the float tree, the dilated candidate mask and the cell list).
double narrow_band_bytes(double area, double voxel, double band_voxels);

}  // namespace ridges
