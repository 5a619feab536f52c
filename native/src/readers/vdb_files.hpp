// OpenVDB start-up and writing, shared by the I/O sources. Internal to the I/O layer.
#pragma once

#include <openvdb/openvdb.h>

#include <string>

namespace ridges {

// openvdb::initialize, once per process.
void initialize_openvdb();

// Throws ridges::Error when the file cannot be written.
void write_vdb_grid(openvdb::GridBase::Ptr grid, const std::string& path);

}  // namespace ridges
