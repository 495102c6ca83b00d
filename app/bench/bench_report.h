// What one benchmark suite produces (design.md, "Command-line contract"): a
// headline of named numbers, rows of measurements, and the plots to draw
// from those rows. write() puts DIR/SUITE.json
// ({"suite", "machine": {cpu, cores, build, ...}, "headline", "rows", "plots",
// "notes", "failures"}),
// DIR/SUITE.csv (one column per row key, in first-seen order) and, through
// the project's plot script (matplotlib), the PNG plots the suite declared.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hgrid::bench {

using Json = nlohmann::ordered_json;

// One panel of a "stack" plot: a line per row key, against the plot's x.
struct StackPanel {
  std::vector<std::string> keys;
  std::string yLabel;
  bool logY = false;
};

// One figure, drawn by plot_bench.py from the suite's rows: a line (or bar)
// per distinct value of the `series` keys, y against x, optionally only the
// rows matching `where` and one panel per distinct value of `panel`. Kind
// "stack" instead draws the `stack` panels one above the other, sharing x
// (a run's figures over time); y, series and panel are unused then.
struct PlotSpec {
  std::string file;    // "fig3.png", written next to the JSON
  std::string title;
  std::string x, y;    // row keys
  std::string xLabel, yLabel;
  std::vector<std::string> series;  // row keys whose values name a line
  std::string panel;                // row key: one subplot per value; empty for one plot
  Json where = Json::object();      // {key: value}: only matching rows
  bool logX = false, logY = false;
  std::string kind = "line";        // "line", "bar", "scatter" or "stack"
  std::vector<double> xMarks;       // vertical marker lines (e.g. rebuilds)
  std::string xMarksLabel;
  std::vector<StackPanel> stack;  // kind "stack"
};

class BenchReport {
 public:
  explicit BenchReport(std::string suite) : m_suite(std::move(suite)) {}

  const std::string& suite() const { return m_suite; }
  void setHeadline(const std::string& name, double value) { m_headline[name] = value; }
  void addRow(Json row) { m_rows.push_back(std::move(row)); }
  void addPlot(PlotSpec plot) { m_plots.push_back(std::move(plot)); }
  void addNote(std::string note) { m_notes.push_back(std::move(note)); }
  // What the suite found wrong (a frame that differs, an edit unaccounted):
  // the results are still written, under "failures", and `hgrid bench`
  // exits non-zero after printing each.
  void addFailure(std::string failure) { m_failures.push_back(std::move(failure)); }
  const std::vector<std::string>& failures() const { return m_failures; }
  // A fact about the machine beyond machineDescription()'s, under "machine"
  // (the front end adds what only the engine knows: the ISAs that trace).
  void setMachineInfo(const std::string& key, Json value) { m_machine[key] = std::move(value); }

  const Json& headline() const { return m_headline; }
  const std::vector<Json>& rows() const { return m_rows; }

  Json toJson() const;
  void writeCsv(std::ostream& out) const;
  // Writes the JSON and the CSV, then the plots; returns the files written.
  // A missing python3 or matplotlib is reported on `log` and skips the plots
  // only.
  std::vector<std::filesystem::path> write(const std::filesystem::path& dir, std::ostream& log) const;

 private:
  std::string m_suite;
  Json m_headline = Json::object();
  std::vector<Json> m_rows;
  std::vector<PlotSpec> m_plots;
  std::vector<std::string> m_notes;
  std::vector<std::string> m_failures;
  Json m_machine = Json::object();
};

// {cpu, cores, build}: the CPU model from /proc/cpuinfo ("model name"), the
// hardware threads, and the compiler, build type and flags hgrid was built
// with.
Json machineDescription();

}  // namespace hgrid::bench
