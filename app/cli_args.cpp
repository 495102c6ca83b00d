#include "cli_args.h"

#include <algorithm>
#include <charconv>

namespace hgrid::cli {

std::optional<std::string> ParsedArgs::value(std::string_view option) const {
  const auto it = m_values.find(option);
  if (it == m_values.end()) return std::nullopt;
  return it->second;
}

std::string ParsedArgs::valueOr(std::string_view option, std::string_view fallback) const {
  return value(option).value_or(std::string(fallback));
}

std::uint64_t ParsedArgs::unsignedOr(std::string_view option, std::uint64_t fallback, std::uint64_t lo,
                                     std::uint64_t hi) const {
  const auto v = value(option);
  return v ? parseUnsigned(*v, option, lo, hi) : fallback;
}

std::uint64_t parseUnsigned(std::string_view text, std::string_view what, std::uint64_t lo, std::uint64_t hi) {
  std::uint64_t v = 0;
  const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || err == std::errc::invalid_argument || end != text.data() + text.size())
    throw InputError(std::string(what) + ": '" + std::string(text) + "' is not a non-negative integer");
  if (err == std::errc::result_out_of_range || v < lo || v > hi)
    throw InputError(std::string(what) + ": " + std::string(text) + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

ParsedArgs parseArgs(std::span<const std::string> args, std::span<const OptionSpec> options) {
  ParsedArgs parsed;
  bool optionsEnded = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (optionsEnded || arg.size() < 2 || arg[0] != '-') {
      parsed.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      optionsEnded = true;
      continue;
    }
    const auto eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const auto spec = std::find_if(options.begin(), options.end(), [&](const OptionSpec& o) { return o.name == name; });
    if (spec == options.end()) throw InputError("unknown option '" + name + "'");
    if (parsed.has(name)) throw InputError("option " + name + " given twice");
    if (!spec->takesValue()) {
      if (eq != std::string::npos) throw InputError("option " + name + " takes no value");
      parsed.set(name, "");
    } else if (eq != std::string::npos) {
      parsed.set(name, arg.substr(eq + 1));
    } else if (i + 1 < args.size()) {
      parsed.set(name, args[++i]);
    } else {
      throw InputError("option " + name + " needs a value (" + std::string(spec->valueName) + ")");
    }
  }
  return parsed;
}

std::vector<std::string> splitList(std::string_view text) {
  std::vector<std::string> parts;
  while (!text.empty()) {
    const auto comma = text.find(',');
    const std::string_view part = text.substr(0, comma);
    if (!part.empty()) parts.emplace_back(part);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return parts;
}

void printOptions(std::ostream& out, std::span<const OptionSpec> options) {
  std::size_t width = 0;
  const auto label = [](const OptionSpec& o) {
    std::string l(o.name);
    if (o.takesValue()) l.append(" ").append(o.valueName);
    return l;
  };
  for (const OptionSpec& o : options) width = std::max(width, label(o).size());
  for (const OptionSpec& o : options) {
    const std::string l = label(o);
    out << "  " << l << std::string(width - l.size() + 2, ' ') << o.help << "\n";
  }
}

}  // namespace hgrid::cli
