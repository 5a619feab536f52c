#include "convert_command.hpp"

#include <iostream>
#include <memory>

#include "ridges/output/result_files.hpp"
#include "ridges/readers/convert.hpp"
#include "ridges/run/settings.hpp"
#include "source_options.hpp"

namespace ridges::cli {

void add_convert_command(CLI::App& app) {
  struct Options {
    SourceOptions source;
    std::string output;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Write a volume, mesh or point cloud as a float VDB grid (for Blender's Volume)");
  o->source.add_to(*cmd);
  cmd->add_option("OUTPUT", o->output, "Output .vdb file")->required();
  cmd->callback([o] {
    check_writable(o->output);
    const SourceSpec spec = o->source.spec();
    validate_source_spec(spec);
    for (const std::string& n : convert_to_vdb(spec, o->output))
      std::cerr << "ridges: note: " << n << '\n';
  });
}

}  // namespace ridges::cli
