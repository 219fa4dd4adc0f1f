#pragma once
/// @file dummy_options.hpp
/// A made-up options struct and its table (pd/option_table.hpp) with an entry of every kind,
/// for the tests of the table (tests/pd) and of the command line built from it (tests/tools).
#include <cstdint>
#include <string>

#include "geom/error.hpp"
#include "pd/option_table.hpp"

namespace test {

enum class Shape { round, square };

struct Dummy {
  double gap = 0.5;            ///< the dummy option [m], > 0
  Shape shape = Shape::round;
  bool solid = true;           ///< cleared by --hollow; added later: older files were hollow
  std::uint64_t layers = 3;    ///< --layers (alias --plies)
  std::uint32_t seed = 7;      ///< recorded, not on the command line
  double depth = 0;            ///< [m], set by --depth-mm, not recorded
};

inline pd::OptionTable<Dummy> dummy_table() {
  pd::OptionTable<Dummy> t;
  t.real("gap", "--gap", [](Dummy& d) -> double& { return d.gap; }, "m", "the gap [m]")
      .in(pd::OptionRange::positive("e.g. 0.5"));
  t.choice<Shape>("shape", "--shape", [](Dummy& d) -> Shape& { return d.shape; },
                  {{"round", Shape::round}, {"square", Shape::square}}, "the shape");
  t.flag("solid", "--hollow", [](Dummy& d) -> bool& { return d.solid; }, "not solid").unset_by_flag().added_later("0");
  t.count("layers", "--layers,--plies", [](Dummy& d) -> std::uint64_t& { return d.layers; }, "layers");
  t.count("seed", "", [](Dummy& d) -> std::uint32_t& { return d.seed; }, "");
  t.parsed(
      "--depth-mm",
      [](Dummy& d, const std::string& s) {
        if (s == "bad") throw geom::InputError("--depth-mm bad: give millimetres");
        d.depth = std::stod(s) * 1e-3;
      },
      "0", "depth [mm]");
  t.retired("glue", "0", "the file glued its layers, which nothing does now");
  return t;
}

}  // namespace test
