// BenchReport's CSV writer: the file a spreadsheet or a script reads, so
// quoting and the column set are what must not drift.
#include <catch2/catch.hpp>

#include <sstream>

#include "bench/bench_report.h"

using hgrid::bench::BenchReport;
using hgrid::bench::Json;

namespace {

std::string csvOf(const BenchReport& report) {
  std::ostringstream out;
  report.writeCsv(out);
  return out.str();
}

}  // namespace

TEST_CASE("BenchReport CSV: columns are the union of the rows' keys, in first-seen order", "[bench]") {
  BenchReport report("test");
  report.addRow({{"accel", "hgrid"}, {"ms", 1.5}});
  report.addRow({{"ms", 2}, {"levels", 3}, {"accel", "bvh"}});
  report.addRow({{"note", "only here"}});
  CHECK(csvOf(report) ==
        "accel,ms,levels,note\n"
        "hgrid,1.5,,\n"
        "bvh,2,3,\n"
        ",,,only here\n");
}

TEST_CASE("BenchReport CSV: commas, quotes and newlines are quoted, null is empty", "[bench]") {
  BenchReport report("test");
  report.addRow({{"text", "a,b"}, {"quote", "say \"hi\""}, {"lines", "one\ntwo"}, {"none", Json()}, {"flag", true}});
  CHECK(csvOf(report) ==
        "text,quote,lines,none,flag\n"
        "\"a,b\",\"say \"\"hi\"\"\",\"one\ntwo\",,true\n");
}

TEST_CASE("BenchReport CSV: a key that needs quoting is quoted in the header", "[bench]") {
  BenchReport report("test");
  report.addRow({{"x,y", 1}});
  CHECK(csvOf(report) == "\"x,y\"\n1\n");
}

TEST_CASE("BenchReport CSV: no rows is an empty header line", "[bench]") {
  CHECK(csvOf(BenchReport("test")) == "\n");
}
