#include "memory_guard.hpp"

#include <unistd.h>

#include <sstream>

#include "ridges/error.hpp"

namespace ridges {

namespace {

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

std::string gigabytes(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / (1024.0 * 1024 * 1024) << " GB";
  return s.str();
}

}  // namespace

std::string count_text(double count) {
  std::ostringstream s;
  s.precision(17);
  s << count;
  return s.str();
}

double narrow_band_bytes(double area, double voxel, double band_voxels) {
  return 48.0 * area / (voxel * voxel) * band_voxels * 1.3;
}

namespace {

thread_local double budget_bytes = 0;  // 0: no --max-memory on this thread

double usable_memory_bytes() {
  return budget_bytes > 0 ? budget_bytes : 0.8 * physical_memory_bytes();
}

}  // namespace

MemoryBudget::MemoryBudget(double gigabytes) : outer_(budget_bytes) {
  if (gigabytes > 0) budget_bytes = gigabytes * 1024.0 * 1024 * 1024;
}

MemoryBudget::~MemoryBudget() {
  budget_bytes = outer_;
}

bool fits_in_memory(double bytes) {
  return bytes <= usable_memory_bytes();
}

void check_memory(double bytes, const std::string& what, const std::string& remedy) {
  if (fits_in_memory(bytes)) return;
  const std::string limit =
      budget_bytes > 0
          ? "more than the memory budget (--max-memory " + gigabytes(budget_bytes) + ")"
          : "more than this machine has (" + gigabytes(usable_memory_bytes()) +
                " usable; --max-memory sets another budget)";
  throw Error(what + " needs about " + gigabytes(bytes) + ", " + limit + "; " + remedy);
}

}  // namespace ridges
