#pragma once
// Reads back the particle snapshots of solver/io/vtk_particles.hpp (ASCII VTK legacy
// POLYDATA: FIELD TIME and m, POINTS, VERTICES, POINT_DATA velocity, diameter, half_set)
// for the report's bed pictures. Only that format: sections are recognised by keyword in
// any order, velocity and vertices are skipped, and anything else is an error rather than
// a guess.

#include <string>
#include <vector>

namespace spa::reports {

struct ParticleSnapshot {
  double time = 0.0;                // s
  int m = 1;                        // SPA magnification, -
  std::vector<double> x, y, d;      // centre and representative diameter d', m
  std::vector<int> half_set;        // 0 lower, 1 upper
};

// Throws spa::ParameterError whose message starts with the path and says what is wrong
// (a missing section, a count that disagrees with POINTS, an unreadable or non-finite
// number, a half_set other than 0 or 1, d' <= 0).
ParticleSnapshot read_particles_vtk(const std::string& path);

}  // namespace spa::reports
