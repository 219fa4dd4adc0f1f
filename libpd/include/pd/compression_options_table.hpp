#pragma once
/// @file compression_options_table.hpp
/// The options of a pdsolve run, one OptionTable entry each: CompressionOptions with its
/// SolverOptions, MassScaling, ContactOptions and RelaxationOptions. Its recorded entries, in
/// order, are the run's /history@run_options and what a checkpoint restores (encode/decode);
/// pdsolve's command line adds every entry with a flag (tools/common/option_cli.hpp). A new
/// option of a run is one entry here (DESIGN.md §7).
#include "pd/compression_run.hpp"
#include "pd/option_table.hpp"

namespace pd {

/// The table, built once.
const OptionTable<CompressionOptions>& compression_option_table();

}  // namespace pd
