#pragma once
/// @file report_names.hpp
/// Names of the per-result files of a `postproc` report (the ParaView snapshots
/// `<name>_peak.xmf`, `<name>_end.xmf`), distinct across the report so that no result's
/// files overwrite another's (docs/postproc.md, "Files written").
#include <string>
#include <vector>

#include "pd/model.hpp"

namespace pd {

/// One name per result, distinct over all results, usable as a file-name stem.
///
/// One of a sample's runs, a file `<stem>.h5` other than `result.h5` in the pipelines' folder of
/// the sample it holds (`<scheme>/<fraction>/seed<seed>/`, e.g. `make triaxial`'s p1e6.h5), is
/// always `<scheme>-<target fraction %g>-seed<seed>-<stem>` ("clogs-0.265-seed1-p1e6"), and
/// beside such runs an uncemented body's run takes its folder before its stem
/// ("pure-cement-p4e6"), so that every run of a report is named alike. Otherwise a result is
/// named by its file's stem (`pure-cement.h5` → "pure-cement") where no other result has that
/// stem. Where stems repeat (the pipelines' `samples/<scheme>/<fraction>/
/// seed<k>/result.h5`), a cemented sample is named by its /sample metadata instead,
/// `<scheme>-<target fraction %g>-seed<seed>` ("bonds-0.15-seed1"); an uncemented body
/// (scheme "none") keeps its stem, or beside such samples takes its folder before it
/// ("pure-cement-p0"). Where a sample's name repeats for files of different stems (one
/// sample's runs, `make triaxial`'s p0.h5, p1e6.h5, …), the stem follows it
/// ("clogs-0.265-seed1-p1e6"). Names that still repeat get the first folder in which
/// their files' paths differ as a prefix ("run2-bonds-0.15-seed1"), and any that repeat
/// after that (the same file given twice) a suffix "-2", "-3", … in the order given.
/// @param[in] files    #R result files, as given to postproc
/// @param[in] samples  #R their /sample metadata (SampleInfo{} where a file has none)
/// @return #R distinct names, in the order of `files`
/// @throws geom::InputError when the two lists differ in length
std::vector<std::string> result_names(const std::vector<std::string>& files,
                                      const std::vector<SampleInfo>& samples);

}  // namespace pd
