#include "pd/option_table.hpp"

#include <cmath>
#include <cstdio>

namespace pd {

std::string option_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace {

// A bound as the messages write it: 6 significant digits.
std::string bound(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// "positive and finite", "≥ 0", "in [0, 1)".
std::string describe(const OptionRange& r) {
  if (std::isinf(r.high)) {
    if (r.low == 0 && !r.low_closed) return "positive and finite";
    return (r.low_closed ? "≥ " : "> ") + bound(r.low);
  }
  return std::string("in ") + (r.low_closed ? "[" : "(") + bound(r.low) + ", " + bound(r.high) +
         (r.high_closed ? "]" : ")");
}

}  // namespace

void check_option_range(const OptionRange& r, double v, const std::string& flag) {
  const bool above = r.low_closed ? v >= r.low : v > r.low;
  const bool below = r.high_closed ? v <= r.high : v < r.high;
  if (above && below && std::isfinite(v)) return;
  throw geom::InputError(flag + " = " + option_number(v) + " must be " + describe(r) +
                         (r.hint.empty() ? "" : " (" + r.hint + ")"));
}

}  // namespace pd
