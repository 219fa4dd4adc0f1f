#pragma once
/// @file option_table.hpp
/// One description of an options struct (issue #20): for each option the key it is recorded
/// under (a run's /history@run_options and its checkpoints), its command-line flag(s), the
/// member it reads and writes, unit, help, check, for an enum the names of its values, and for
/// a key added later the value that a file without it ran with. The recorded text (encode,
/// decode), the checks (check) and the tools' command lines (tools/common/option_cli.hpp) are
/// all driven by it, so that a new option is one entry (DESIGN.md §7).
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "geom/error.hpp"

namespace pd {

/// A number as the recorded options hold it: %.17g, which reads back to the same double.
std::string option_number(double v);

/// The values a numeric option takes: finite, above `low` (or equal to it when `low_closed`)
/// and below `high` (or equal when `high_closed`).
struct OptionRange {
  double low = 0;
  bool low_closed = false;
  double high = std::numeric_limits<double>::infinity();
  bool high_closed = false;
  std::string hint;  ///< the fix, in the message's brackets: "the paper: 0.01 1/s"

  /// (0, ∞)
  static OptionRange positive(std::string hint) { return {0, false, unbounded(), false, std::move(hint)}; }
  /// [low, ∞)
  static OptionRange at_least(double low, std::string hint) { return {low, true, unbounded(), false, std::move(hint)}; }

 private:
  static constexpr double unbounded() { return std::numeric_limits<double>::infinity(); }
};

/// @throws geom::InputError "FLAG = VALUE must be positive and finite (HINT)" (or "≥ LOW",
///         "in [LOW, HIGH)") unless `value` is in `range`
void check_option_range(const OptionRange& range, double value, const std::string& flag);

/// The options of struct O, in the order they are recorded. Entries are added with real(),
/// count(), flag(), text(), choice() and parsed(), each returning the entry for the optional
/// parts (range, fallback, …).
template <class O>
class OptionTable {
 public:
  /// An enum member seen as the int it is recorded as, with its command-line names.
  struct Choice {
    std::function<int(const O&)> get;
    std::function<void(O&, int)> set;
    std::vector<std::pair<std::string, int>> names;  ///< command-line name → value
  };
  /// The member an entry reads and writes; monostate: none (a parsed() entry).
  using Member = std::variant<std::monostate, double& (*)(O&), std::uint64_t& (*)(O&), std::uint32_t& (*)(O&),
                              bool& (*)(O&), std::string& (*)(O&), Choice>;

  struct Entry {
    std::string key;    ///< the recorded key; "": not recorded (the command line's only)
    std::string flags;  ///< CLI11 names, the first the one messages use: "--platen-friction,--friction"
    std::string unit;   ///< "m": the tools check it as a length in metres, 0 being automatic
    std::string help;
    Member member;
    /// A flag whose presence sets the member false (--no-damage).
    bool inverse = false;
    std::optional<OptionRange> range;          ///< checked by check() (real entries)
    std::function<bool(const O&)> checked_if;  ///< empty: the range is always checked
    /// A key added later: the recorded text of the value a file without it ran with.
    std::optional<std::string> fallback;
    /// The default on the command line where it is not the struct's (a choice's name, or a
    /// parsed() entry's text).
    std::string cli_default;
    /// A parsed() entry: sets the options from its command-line text (throws geom::InputError).
    std::function<void(O&, const std::string&)> parse;

    /// The first of `flags` ("--platen-friction").
    std::string flag() const { return flags.substr(0, flags.find(',')); }
    /// The setters of the optional parts, each returning the entry for the next.
    Entry& in(OptionRange r) { range = std::move(r); return *this; }
    /// @param when  the range applies only where this holds (the adr options under adr)
    Entry& checked_when(std::function<bool(const O&)> when) { checked_if = std::move(when); return *this; }
    /// @param recorded  the value older files ran with, as encode() writes it ("0", "1", %.17g)
    Entry& added_later(std::string recorded) { fallback = std::move(recorded); return *this; }
    Entry& shown_default(std::string text) { cli_default = std::move(text); return *this; }
    Entry& unset_by_flag() { inverse = true; return *this; }
  };

  /// A double member, recorded as %.17g. The other kinds take the same arguments.
  /// @param key    the recorded key ("": not recorded)
  /// @param flags  CLI11 names ("": not on the command line)
  /// @param ref    the member: a lambda without captures, [](O& o) -> double& { return o.x; }
  /// @param unit   "m" for a length in metres, else for the reader ("s", "N/m", "")
  /// @param help   the --help text
  Entry& real(std::string key, std::string flags, double& (*ref)(O&), std::string unit, std::string help) {
    return add(std::move(key), std::move(flags), std::move(unit), std::move(help), ref);
  }
  /// An unsigned count, recorded in decimal.
  Entry& count(std::string key, std::string flags, std::uint64_t& (*ref)(O&), std::string help) {
    return add(std::move(key), std::move(flags), "", std::move(help), ref);
  }
  Entry& count(std::string key, std::string flags, std::uint32_t& (*ref)(O&), std::string help) {
    return add(std::move(key), std::move(flags), "", std::move(help), ref);
  }
  /// A bool, recorded as 1 or 0; on the command line a flag that sets it (unset_by_flag: clears it).
  Entry& flag(std::string key, std::string flags, bool& (*ref)(O&), std::string help) {
    return add(std::move(key), std::move(flags), "", std::move(help), ref);
  }
  /// A string, recorded as it is.
  Entry& text(std::string key, std::string flags, std::string& (*ref)(O&), std::string help) {
    return add(std::move(key), std::move(flags), "", std::move(help), ref);
  }
  /// An enum member, recorded as its int; `names` in the order --help lists them.
  template <class E>
  Entry& choice(std::string key, std::string flags, E& (*ref)(O&), const std::vector<std::pair<std::string, E>>& names,
                std::string help) {
    static_assert(std::is_enum_v<E>);
    Choice c;
    c.get = [ref](const O& o) { O copy = o; return static_cast<int>(ref(copy)); };
    c.set = [ref](O& o, int v) { ref(o) = static_cast<E>(v); };
    for (const auto& [name, value] : names) c.names.emplace_back(name, static_cast<int>(value));
    return add(std::move(key), std::move(flags), "", std::move(help), std::move(c));
  }
  /// A command-line option without a member of its own: `parse` sets the options from its text
  /// (--mass-scaling off|bonds|SECONDS sets two members). Not recorded.
  Entry& parsed(std::string flags, std::function<void(O&, const std::string&)> parse, std::string cli_default,
                std::string help) {
    Entry& e = add("", std::move(flags), "", std::move(help), std::monostate{});
    e.parse = std::move(parse);
    e.cli_default = std::move(cli_default);
    return e;
  }
  /// A key older files may hold that no entry reads: decode refuses a value other than
  /// `accepted` with `message`.
  void retired(std::string key, std::string accepted, std::string message) {
    retired_.push_back({std::move(key), std::move(accepted), std::move(message)});
  }

  const std::vector<Entry>& entries() const { return entries_; }

  /// The recorded text of a member ("" for a parsed() entry).
  static std::string recorded(const Entry& e, const O& o) {
    O copy = o;  // the accessors take O&; reading a copy keeps `o` const
    return std::visit(
        [&](const auto& m) -> std::string {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, std::monostate>) return "";
          else if constexpr (std::is_same_v<M, Choice>) return std::to_string(m.get(copy));
          else if constexpr (std::is_same_v<M, double& (*)(O&)>) return option_number(m(copy));
          else if constexpr (std::is_same_v<M, bool& (*)(O&)>) return m(copy) ? "1" : "0";
          else if constexpr (std::is_same_v<M, std::string& (*)(O&)>) return m(copy);
          else return std::to_string(m(copy));
        },
        e.member);
  }

  /// Sets a member from its recorded text.
  static void read(const Entry& e, O& o, const std::string& text) {
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, std::monostate>) return;
          else if constexpr (std::is_same_v<M, Choice>) m.set(o, std::stoi(text));
          else if constexpr (std::is_same_v<M, double& (*)(O&)>) m(o) = std::stod(text);
          else if constexpr (std::is_same_v<M, bool& (*)(O&)>) m(o) = text == "1";
          else if constexpr (std::is_same_v<M, std::string& (*)(O&)>) m(o) = text;
          else m(o) = static_cast<std::remove_reference_t<decltype(m(o))>>(std::stoull(text));
        },
        e.member);
  }

  /// "key=value\n" for every recorded entry, in the table's order.
  std::string encode(const O& o) const {
    std::string out;
    for (const Entry& e : entries_)
      if (!e.key.empty()) out += e.key + "=" + recorded(e, o) + "\n";
    return out;
  }

  /// The options of an encode() text; a key it lacks takes its fallback. Entries without a key
  /// keep O's defaults.
  /// @param[in] source  the checkpoint the text came from, for messages
  /// @throws geom::InputError for a key without fallback missing, or a retired key's value
  O decode(const std::string& text, const std::string& source) const {
    std::map<std::string, std::string> kv;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
    for (const Retired& r : retired_) {
      const auto it = kv.find(r.key);
      if (it != kv.end() && it->second != r.accepted) throw geom::InputError(source + ": " + r.message);
    }
    O o;
    for (const Entry& e : entries_) {
      if (e.key.empty()) continue;
      const auto it = kv.find(e.key);
      if (it != kv.end()) read(e, o, it->second);
      else if (e.fallback) read(e, o, *e.fallback);
      else
        throw geom::InputError(source + ": the checkpoint's run options lack '" + e.key +
                               "' (written by another pdcgm version?)");
    }
    return o;
  }

  /// @throws geom::InputError naming the flag of the first entry whose value is outside its range
  void check(const O& o) const {
    O copy = o;
    for (const Entry& e : entries_) {
      if (!e.range || (e.checked_if && !e.checked_if(o))) continue;
      if (const auto* m = std::get_if<double& (*)(O&)>(&e.member))
        check_option_range(*e.range, (*m)(copy), e.flags.empty() ? e.key : e.flag());
    }
  }

 private:
  struct Retired {
    std::string key, accepted, message;
  };
  Entry& add(std::string key, std::string flags, std::string unit, std::string help, Member member) {
    Entry& e = entries_.emplace_back();
    e.key = std::move(key);
    e.flags = std::move(flags);
    e.unit = std::move(unit);
    e.help = std::move(help);
    e.member = std::move(member);
    return e;
  }
  std::vector<Entry> entries_;
  std::vector<Retired> retired_;
};

}  // namespace pd
