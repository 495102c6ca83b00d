// The small command-line parser every `hgrid` subcommand uses: a table of
// options (name, whether it takes a value, help text) from which both the
// parsing and the usage text come, so the two cannot drift apart. Anything
// wrong with what the user typed or pointed at is an InputError, which the
// dispatcher prints as one line and turns into exit code 2.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hgrid::cli {

// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;      // the command ran and found a problem (e.g. mismatches)
inline constexpr int kExitBadInput = 2;    // bad arguments or input files

// Bad command line, value or input file; the message names what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string_view name;       // "--rays"
  std::string_view valueName;  // "N"; empty for a flag without a value
  std::string_view help;
  bool takesValue() const { return !valueName.empty(); }
};

class ParsedArgs {
 public:
  std::vector<std::string> positional;

  bool has(std::string_view option) const { return m_values.contains(std::string(option)); }
  std::optional<std::string> value(std::string_view option) const;
  std::string valueOr(std::string_view option, std::string_view fallback) const;
  // The option's value as an integer in [lo, hi], or fallback when absent.
  std::uint64_t unsignedOr(std::string_view option, std::uint64_t fallback, std::uint64_t lo = 0,
                           std::uint64_t hi = UINT64_MAX) const;

  void set(std::string name, std::string value) { m_values[std::move(name)] = std::move(value); }

 private:
  std::map<std::string, std::string, std::less<>> m_values;  // flags map to ""
};

// Accepts `--name value` and `--name=value`; "--" ends the options. Throws
// InputError for an unknown option, a missing value, a value given to a
// flag, or an option given twice.
ParsedArgs parseArgs(std::span<const std::string> args, std::span<const OptionSpec> options);

// An integer in [lo, hi] from text; `what` names it in the error.
std::uint64_t parseUnsigned(std::string_view text, std::string_view what, std::uint64_t lo = 0,
                            std::uint64_t hi = UINT64_MAX);

// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> splitList(std::string_view text);

// One aligned line per option: "  --rays N        help".
void printOptions(std::ostream& out, std::span<const OptionSpec> options);

}  // namespace hgrid::cli
