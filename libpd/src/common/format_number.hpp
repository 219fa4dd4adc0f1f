#pragma once
// Numbers in error messages and logs: 6 significant digits (private to libpd).
#include <cstdio>
#include <string>

namespace pd::detail {

inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace pd::detail
