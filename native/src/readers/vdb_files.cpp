#include "vdb_files.hpp"

#include <openvdb/io/Archive.h>
#include <openvdb/io/GridDescriptor.h>
#include <openvdb/io/io.h>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "ridges/error.hpp"

namespace ridges {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

namespace {

// io::Archive keeps the header reader and the stream tagging protected; this reads them in the
// order io::File::open does.
class StructureReader : public openvdb::io::Archive {
 public:
  void read(std::istream& in, std::int64_t file_size) {
    readHeader(in);
    auto meta = std::make_shared<openvdb::io::StreamMetadata>();
    meta->setSeekable(true);
    openvdb::io::setStreamMetadataPtr(in, meta, /*transfer=*/false);
    setFormatVersion(in);
    setLibraryVersion(in);
    setDataCompression(in);
    openvdb::MetaMap().readMeta(in);
    if (!inputHasGridOffsets()) return;  // old files: io::File reads them as a stream
    const std::int32_t count = readGridCount(in);
    if (count < 0) throw Error("a negative grid count");
    for (std::int32_t i = 0; i < count; ++i) {
      openvdb::io::GridDescriptor gd;
      gd.read(in);
      const std::int64_t here = in.tellg();
      if (gd.getGridPos() < here || gd.getEndPos() < gd.getGridPos() || gd.getEndPos() > file_size)
        throw Error("grid '" + gd.gridName() + "' ends past the end of the file: cut short?");
      in.seekg(gd.getEndPos());
    }
  }
};

}  // namespace

void check_vdb_structure(const std::string& path) {
  initialize_openvdb();
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  in.exceptions(std::ios::failbit | std::ios::badbit | std::ios::eofbit);
  try {
    StructureReader().read(in, static_cast<std::int64_t>(size));
  } catch (const std::ios_base::failure&) {
    throw Error(path +
                ": not a readable VDB file (it ends in the middle of its header or grid "
                "list: cut short?)");
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": not a readable VDB file (" + e.what() + ")");
  } catch (const Error& e) {
    throw Error(path + ": not a readable VDB file (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw Error(path + ": not a readable VDB file (its header asks for more memory than there is)");
  }
}

void write_vdb_grid(openvdb::GridBase::Ptr grid, const std::string& path) {
  initialize_openvdb();
  try {
    openvdb::io::File file(path);
    file.write({grid});
    file.close();
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": cannot write VDB (" + e.what() + ")");
  }
}

}  // namespace ridges
