// postproc: UCS, Young's modulus, sweep tables, plots and ParaView files from result files
// (DESIGN.md §3.6, §6).
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "pd/make_report.hpp"

int main(int argc, char** argv) {
  CLI::App app{"postproc: UCS, Young's modulus, tables, PNG plots and ParaView files", "postproc"};
  cli::Common common;
  std::vector<std::string> inputs;
  std::string output, group_by = "scheme,cement_fraction";
  pd::ReportOptions opt;
  app.add_option("results", inputs, "result.h5 files written by pdsolve")->required();
  app.add_option("-o,--output", output, "report folder (created if absent)")->required();
  app.add_option("--group-by", group_by,
                 "comma-separated keys of groups.csv: file, scheme, cement_fraction or a "
                 "summary.csv column")
      ->capture_default_str();
  app.add_option("--measured", opt.measured,
                 "CSV of measured points (cement_fraction, ucs_pa, youngs_modulus_pa[, *_std_pa]) "
                 "added to the plots, e.g. data/experiments/paper_measured.csv");
  app.add_option("--window-low", opt.curve.window_low,
                 "modulus window: lower stress bound as a fraction of UCS")
      ->capture_default_str();
  app.add_option("--window-high", opt.curve.window_high,
                 "modulus window: upper stress bound as a fraction of UCS")
      ->capture_default_str();
  app.add_flag("--no-plots", [&](std::int64_t) { opt.plots = false; }, "write no PNGs");
  app.add_flag("--paper-check", opt.paper_check,
               "check the paper's claims on campaign.csv (UCS and E against the cement fraction, "
               "per scheme): print a line per claim, also with --quiet, and write paper_check.txt");
  cli::add_common(app, common, false);
  return cli::run(app, common, argc, argv, [&] {
    opt.group_by.clear();
    std::stringstream ss(group_by);
    for (std::string key; std::getline(ss, key, ',');) opt.group_by.push_back(key);
    // A failed report leaves no folder it made (an existing one is left as it was).
    const bool existed = std::filesystem::exists(output);
    pd::Report rep;
    try {
      rep = pd::make_report(inputs, output, opt);
    } catch (...) {
      std::error_code ec;
      if (!existed && std::filesystem::is_empty(output, ec)) std::filesystem::remove(output, ec);
      throw;
    }
    // Warnings are not progress: --quiet keeps them.
    for (const auto& w : rep.warnings) std::cerr << "postproc: warning: " << w << "\n";
    // The claims are what --paper-check asks for: --quiet keeps them too.
    for (const auto& c : rep.claims) std::printf("paper check: %s\n", c.line().c_str());
    if (common.quiet) return;
    std::printf("%-40s %-14s %8s %10s %10s %10s\n", "name", "scheme", "cement", "UCS [MPa]",
                "E [GPa]", "eps_peak");
    for (std::size_t i = 0; i < rep.rows.size(); ++i) {
      const pd::ResultRow& r = rep.rows[i];
      std::printf("%-40s %-14s %7.2f%% %10.3f %10.3f %10.3e\n", rep.names[i].c_str(), r.scheme.c_str(),
                  100 * r.cement_fraction, r.ucs / 1e6, r.youngs_modulus / 1e9, r.strain_at_peak);
      for (const auto& [name, value] : r.extra)
        if (name == "tensile_strength_pa")
          std::printf("%-40s Brazilian disc: tensile strength 2P/(pi D t) = %.3f MPa\n", "", value / 1e6);
    }
    std::cerr << "postproc: wrote";
    for (const auto& f : rep.files) std::cerr << " " << f;
    std::cerr << " in " << output << "\n";
  });
}
