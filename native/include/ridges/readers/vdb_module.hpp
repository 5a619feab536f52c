// Whether the code that needs OpenVDB can run: in the library and the CLI it is a module loaded
// on first use (native/src/plugin/vdb_plugin.hpp); in tests and benchmarks it is linked in.
#pragma once

namespace ridges {

// Loads the module now (throws ridges::Error if it cannot be), so that a run that needs it only
// at its end (--surface-mesh) fails before its work, not after. A no-op where it is linked in.
void require_vdb_module();

}  // namespace ridges
