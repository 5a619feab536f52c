// A coefficient store that hides another's dense array: whatever uses it takes the gathering
// path (as for a sparse VDB tree), so tests can compare that path with the dense one.
#pragma once

#include <memory>
#include <utility>

#include "ridges/field/coefficient_source.hpp"

namespace ridges::test {

class GatheredCoefficients final : public CoefficientSource {
 public:
  explicit GatheredCoefficients(std::shared_ptr<const CoefficientSource> s) : s_(std::move(s)) {}
  Index3 size() const override { return s_->size(); }
  void gather(Index3 first, Index3 count, double* out) const override {
    s_->gather(first, count, out);
  }

 private:
  std::shared_ptr<const CoefficientSource> s_;
};

}  // namespace ridges::test
