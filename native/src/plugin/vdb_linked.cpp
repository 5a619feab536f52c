// require_vdb_module where the OpenVDB code is linked in: nothing to load.
#include "ridges/readers/vdb_module.hpp"

namespace ridges {

void require_vdb_module() {}

}  // namespace ridges
