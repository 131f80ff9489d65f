#include "sensitivity.hpp"

namespace spa::reports {

const char* sensitivity_name(Sensitivity s) {
  switch (s) {
    case Sensitivity::sensitive: return "sensitive";
    case Sensitivity::insensitive: return "INSENSITIVE";
    case Sensitivity::both_fail: return "both fail";
    case Sensitivity::control_closer: return "control passes, SPA fails";
    case Sensitivity::undecided: return "undecided";
  }
  return "?";
}

std::string sensitivity_text(Sensitivity s) {
  switch (s) {
    case Sensitivity::sensitive: return "the band fails the control and passes SPA: it can tell a bad coarse graining from SPA";
    case Sensitivity::insensitive:
      return "the control passes as well as SPA: this band cannot tell a good coarse graining from a bad one";
    case Sensitivity::both_fail: return "both fail: no evidence of what the band can tell apart";
    case Sensitivity::control_closer: return "the control passes where SPA fails: look at this band and at SPA first";
    case Sensitivity::undecided: return "SPA or the control is INCONCLUSIVE or NOT-RUN: nothing to compare";
  }
  return "";
}

namespace {

Sensitivity classify(Status spa, Status control) {
  if (spa == Status::pass && control == Status::fail) return Sensitivity::sensitive;
  if (spa == Status::pass && control == Status::pass) return Sensitivity::insensitive;
  if (spa == Status::fail && control == Status::fail) return Sensitivity::both_fail;
  if (spa == Status::fail && control == Status::pass) return Sensitivity::control_closer;
  return Sensitivity::undecided;
}

}  // namespace

std::vector<SensitivityRow> sensitivity(const std::vector<Verdict>& verdicts) {
  std::vector<SensitivityRow> rows;
  for (const Verdict& c : verdicts) {
    if (!c.control() || !c.applies) continue;  // a band for other presets shows nothing here
    for (const Verdict& s : verdicts)
      if (!s.control() && s.band.id == c.band.id && s.m == c.m) {
        rows.push_back({&s, &c, classify(s.status, c.status)});
        break;
      }
  }
  return rows;
}

std::string control_line(const SensitivityRow& row) {
  const Verdict& c = *row.control;
  const std::string expected = c.status == Status::fail ? ", as expected" : c.status == Status::pass ? ", NOT expected" : "";
  return arm_label(c) + ": " + c.band.quantity + " = " + value_text(c) + ": " + status_name(c.status) + expected +
         " (SPA: " + status_name(row.spa->status) + "; " + sensitivity_name(row.kind) + ")";
}

}  // namespace spa::reports
