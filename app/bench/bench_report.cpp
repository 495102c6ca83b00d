#include "bench/bench_report.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hgrid::bench {

namespace {

Json plotJson(const PlotSpec& p) {
  Json stack = Json::array();
  for (const StackPanel& panel : p.stack)
    stack.push_back(Json{{"keys", panel.keys}, {"ylabel", panel.yLabel}, {"logy", panel.logY}});
  return Json{{"file", p.file},     {"title", p.title},   {"x", p.x},           {"y", p.y},
              {"xlabel", p.xLabel}, {"ylabel", p.yLabel}, {"series", p.series}, {"panel", p.panel},
              {"where", p.where},   {"logx", p.logX},     {"logy", p.logY},     {"kind", p.kind},
              {"xmarks", p.xMarks}, {"xmarks_label", p.xMarksLabel}, {"stack", stack}};
}

std::string csvField(const Json& value) {
  if (value.is_null()) return "";
  if (!value.is_string()) return value.dump();
  const std::string& text = value.get_ref<const std::string&>();
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

// Debian's interpreter first: that is where python3-matplotlib installs.
std::string pythonInterpreter() {
  std::error_code error;
  return std::filesystem::exists("/usr/bin/python3", error) ? "/usr/bin/python3" : "python3";
}

std::string plotScript() {
  if (const char* env = std::getenv("HGRID_PLOT_SCRIPT")) return env;
  return HGRID_PLOT_SCRIPT;
}

// Single quotes for the shell, with embedded ones escaped.
std::string shellQuoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Json machineDescription() {
  std::ostringstream build;
  build << "g++ " << __VERSION__ << ", " << HGRID_BUILD_TYPE << " " << HGRID_BUILD_FLAGS;
  return Json{{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}, {"build", build.str()}};
}

Json BenchReport::toJson() const {
  Json plots = Json::array();
  for (const PlotSpec& p : m_plots) plots.push_back(plotJson(p));
  Json machine = machineDescription();
  for (const auto& [key, value] : m_machine.items()) machine[key] = value;
  return Json{{"suite", m_suite}, {"machine", machine}, {"headline", m_headline},
              {"rows", m_rows},   {"plots", plots},     {"notes", m_notes},
              {"failures", m_failures}};
}

void BenchReport::writeCsv(std::ostream& out) const {
  std::vector<std::string> columns;
  for (const Json& row : m_rows)
    for (const auto& [key, value] : row.items())
      if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << csvField(columns[c]);
  out << "\n";
  for (const Json& row : m_rows) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      out << (c ? "," : "") << (row.contains(columns[c]) ? csvField(row[columns[c]]) : "");
    out << "\n";
  }
}

std::vector<std::filesystem::path> BenchReport::write(const std::filesystem::path& dir, std::ostream& log) const {
  std::filesystem::create_directories(dir);
  const std::filesystem::path json = dir / (m_suite + ".json"), csv = dir / (m_suite + ".csv");
  {
    std::ofstream out(json);
    out << toJson().dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + json.string());
  }
  {
    std::ofstream out(csv);
    writeCsv(out);
    if (!out) throw std::runtime_error("cannot write " + csv.string());
  }
  std::vector<std::filesystem::path> written{json, csv};
  if (m_plots.empty()) return written;

  const std::string command = pythonInterpreter() + " " + shellQuoted(plotScript()) + " " + shellQuoted(json.string());
  if (std::system(command.c_str()) != 0) {
    log << "bench " << m_suite << ": plots not drawn: '" << command
        << "' failed (it needs python3 and python3-matplotlib, which .ci/bootstrap installs)\n";
    return written;
  }
  for (const PlotSpec& p : m_plots) written.push_back(dir / p.file);
  return written;
}

}  // namespace hgrid::bench
