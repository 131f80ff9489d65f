#pragma once
// Physical constants, once: the solver's default gravity, the correlations of analysis/
// (Wen–Yu's Archimedes number, Davidson–Harrison's rise velocity) and the report's lines
// all use this value, so a plotted correlation and the simulated bed see the same g.

namespace spa {

inline constexpr double kGravity = 9.81;  // m/s², standard gravity as the paper uses it

}  // namespace spa
