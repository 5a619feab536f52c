// OpenVDB start-up and writing, shared by the I/O sources. Internal to the I/O layer.
#pragma once

#include <openvdb/openvdb.h>

#include <string>

namespace ridges {

// openvdb::initialize, once per process.
void initialize_openvdb();

// Reads the parts of a VDB file that openvdb::io::File::open reads eagerly (header, file
// metadata, grid descriptors) through a stream that throws at the end of the file, and checks
// that every grid lies inside the file. io::File reads on past the end of a truncated file and
// loops over counts it never read: a 303-byte cut of a valid file took 17 GB and 75 s before
// OpenVDB's own error. Throws ridges::Error naming the file.
void check_vdb_structure(const std::string& path);

// Throws ridges::Error when the file cannot be written.
void write_vdb_grid(openvdb::GridBase::Ptr grid, const std::string& path);

}  // namespace ridges
