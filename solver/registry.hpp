#pragma once
// The one lookup of every family table (drag laws, cohesion laws, the verdicts' quantities,
// the command line's commands): a table is a constant array of rows with a `name`, and a
// name either finds its row or fails with an error that lists every name there is.

#include <string>
#include <string_view>

#include "params.hpp"

namespace spa {

// "a, b, c": the names of a table's rows, in table order.
template <class Table>
std::string names_of(const Table& table) {
  std::string out;
  for (const auto& row : table) out += (out.empty() ? "" : ", ") + std::string(row.name);
  return out;
}

// Throws ParameterError "unknown <kind> '<name>'; known: a, b, c".
template <class Table>
const auto& find_by_name(const Table& table, std::string_view name, std::string_view kind) {
  for (const auto& row : table)
    if (row.name == name) return row;
  throw ParameterError("unknown " + std::string(kind) + " '" + std::string(name) + "'; known: " + names_of(table));
}

}  // namespace spa
