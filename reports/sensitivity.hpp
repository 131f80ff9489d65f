#pragma once
// What the bands can detect: each band at each m > 1, SPA's verdict beside a control arm's
// (the naive coarse bed, which the bands should fail). A band that the control passes as
// well as SPA cannot tell a good coarse graining from a bad one; one that fails the control
// while SPA passes has shown it can. Reported, never part of the exit status.

#include <string>
#include <vector>

#include "verdicts.hpp"

namespace spa::reports {

enum class Sensitivity {
  sensitive,       // SPA PASS, control FAIL: the band tells them apart
  insensitive,     // SPA PASS, control PASS: the band cannot tell them apart
  both_fail,       // SPA FAIL, control FAIL: no evidence either way
  control_closer,  // SPA FAIL, control PASS
  undecided,       // either is INCONCLUSIVE or NOT-RUN
};
const char* sensitivity_name(Sensitivity s);  // "sensitive", "INSENSITIVE", ...
std::string sensitivity_text(Sensitivity s);   // a sentence for the report

struct SensitivityRow {
  const Verdict* spa;
  const Verdict* control;
  Sensitivity kind;
};

// One row per control verdict of a band that applies to the preset and has its SPA verdict
// (same band and m) in `verdicts`.
std::vector<SensitivityRow> sensitivity(const std::vector<Verdict>& verdicts);

// "naive m = 3: umf_relative_to_m1 = 0.37: FAIL, as expected (SPA: PASS; sensitive)".
std::string control_line(const SensitivityRow& row);

}  // namespace spa::reports
