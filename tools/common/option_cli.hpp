#pragma once
/// @file option_cli.hpp
/// A tool's command line from an options table (pd/option_table.hpp): every entry with flags
/// becomes a CLI11 option bound to its member, with its help, its default shown, an enum's
/// names as the choices, and a length in metres (unit "m") checked by run() (check_length,
/// 0 being the automatic value). Entries whose command-line text is not the member itself (an
/// enum's name, a flag that clears its member, a parsed() entry) are set from what was given
/// by run() after parsing, before the checks, so that their errors are bad input (status 1).
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli.hpp"
#include "pd/option_table.hpp"

namespace cli {

/// Adds every entry of `table` that has flags to `app`, bound to `opt`, which must outlive the
/// parse and run() (the tool's options in main).
template <class O>
void add_options(CLI::App& app, Common& common, const pd::OptionTable<O>& table, O& opt) {
  using Table = pd::OptionTable<O>;
  for (const typename Table::Entry& e : table.entries()) {
    if (e.flags.empty()) continue;
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, std::monostate>) {
            auto text = std::make_shared<std::string>(e.cli_default);
            app.add_option(e.flags, *text, e.help)->capture_default_str();
            common.after_parse.push_back([text, parse = e.parse, &opt] { parse(opt, *text); });
          } else if constexpr (std::is_same_v<M, typename Table::Choice>) {
            auto name = std::make_shared<std::string>(e.cli_default);
            std::vector<std::string> names;
            for (const auto& [n, value] : m.names) {
              names.push_back(n);
              if (e.cli_default.empty() && value == m.get(opt)) *name = n;  // the struct's default
            }
            app.add_option(e.flags, *name, e.help)->check(CLI::IsMember(names))->capture_default_str();
            common.after_parse.push_back([name, m, &opt] {
              for (const auto& [n, value] : m.names)
                if (n == *name) m.set(opt, value);
            });
          } else if constexpr (std::is_same_v<M, bool& (*)(O&)>) {
            if (!e.inverse) {
              app.add_flag(e.flags, m(opt), e.help);
              return;
            }
            auto given = std::make_shared<bool>(false);
            app.add_flag(e.flags, *given, e.help);
            common.after_parse.push_back([given, m, &opt] {
              if (*given) m(opt) = false;
            });
          } else if constexpr (std::is_same_v<M, std::string& (*)(O&)>) {
            app.add_option(e.flags, m(opt), e.help);
          } else {
            CLI::Option* option = app.add_option(e.flags, m(opt), e.help)->capture_default_str();
            if constexpr (std::is_same_v<M, double& (*)(O&)>)
              if (e.unit == "m") length(common, option, m(opt), true);
          }
        },
        e.member);
  }
}

}  // namespace cli
