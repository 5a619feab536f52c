#include "ridges/extract/extraction_result.hpp"

namespace ridges {

const char* to_string(Curvature c) {
  return c == Curvature::Max ? "max" : "min";
}

const char* to_string(PointClass c) {
  switch (c) {
    case PointClass::Crest:
      return "crest";
    case PointClass::Elliptic:
      return "elliptic";
    case PointClass::Hyperbolic:
      return "hyperbolic";
  }
  return "?";
}

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::Closed:
      return "closed";
    case EndReason::Umbilic:
      return "umbilic";
    case EndReason::Boundary:
      return "boundary";
    case EndReason::Junction:
      return "junction";
    case EndReason::Degenerate:
      return "degenerate";
    case EndReason::Limit:
      return "limit";
  }
  return "?";
}

const char* to_string(UmbilicKind k) {
  switch (k) {
    case UmbilicKind::Lemon:
      return "lemon";
    case UmbilicKind::Star:
      return "star";
    case UmbilicKind::Monstar:
      return "monstar";
    case UmbilicKind::Degenerate:
      return "degenerate";
  }
  return "?";
}

}  // namespace ridges
