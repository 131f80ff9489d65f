#include "app/cli.hpp"

#include <filesystem>
#include <iostream>

#include "solver/params.hpp"

namespace po = boost::program_options;

namespace spa::app {

bool parse_command(const std::vector<std::string>& args, const po::options_description& visible, po::variables_map& vm,
                   const char* positional, int count, const po::value_semantic* positional_value) {
  po::options_description all;
  all.add(visible);
  po::positional_options_description pos;
  if (positional) {
    po::options_description hidden;
    hidden.add_options()(positional, positional_value);
    all.add(hidden);
    pos.add(positional, count);
  }
  po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << visible << '\n';
    return false;
  }
  po::notify(vm);
  return true;
}

void check_mesh_option(const std::string& mesh_dir) {
  if (!mesh_dir.empty() && !std::filesystem::is_directory(mesh_dir))
    throw ParameterError("--mesh: results folder '" + mesh_dir + "' does not exist (run the mesh study first, see --help)");
}

}  // namespace spa::app
