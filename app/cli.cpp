#include "app/cli.hpp"

#include <iostream>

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

}  // namespace spa::app
