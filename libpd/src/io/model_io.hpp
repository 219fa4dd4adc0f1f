#pragma once
/// @file model_io.hpp
/// Private: the Model <-> HDF5 mapping of DESIGN.md §2, shared by write_model, read_model
/// and the result writer/reader.
#include "h5.hpp"
#include "pd/model.hpp"

namespace pd::detail {

/// Writes root attributes, /points, /bodies, /materials, /packing, /sample into an open file.
void write_model_into(const h5::File& f, const Model& m);
/// Reads and checks them; throws geom::InputError naming the file and what is wrong.
Model read_model_from(const h5::File& f);
/// The tool that writes files of stage `s` (for "run X first" hints).
const char* producer_of(Stage s);

}  // namespace pd::detail
