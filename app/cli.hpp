#pragma once
// Shared command-line plumbing of the spa-validate commands.

#include <boost/program_options.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace spa::app {

// Parses a command's arguments: the visible options, plus (when `positional` is given)
// `count` positional values stored under that name (-1: all that remain). Prints the
// options and returns false on --help, so the caller returns 0.
bool parse_command(const std::vector<std::string>& args, const boost::program_options::options_description& visible,
                   boost::program_options::variables_map& vm, const char* positional = nullptr, int count = 0,
                   const boost::program_options::value_semantic* positional_value = nullptr);

// --mesh, where given, must be a folder: says so naming the option (all, report).
void check_mesh_option(const std::string& mesh_dir);

// A default shown as the user would type it (Boost prints doubles at full precision).
template <class T>
boost::program_options::typed_value<T>* with_default(T* v) {
  std::ostringstream s;
  s << *v;
  return boost::program_options::value(v)->default_value(*v, s.str());
}

}  // namespace spa::app
