// The UEA .ts reader: a good file read value by value, every kind of bad line refused with
// one line naming file:line and the value, a synthetic round trip, and the real NATOPS files
// (when present beside the repository) against the counts the archive documents.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "capability.hpp"
#include "hmm/uea_ts.hpp"

namespace pbi::hmm {
namespace {

const char* kGood =
    "# a comment\n"
    "#another\n"
    "@problemName Toy\n"
    "@timeStamps false\n"
    "@missing false\n"
    "@univariate false\n"
    "@dimensions 2\n"
    "@equalLength true\n"
    "@seriesLength 3\n"
    "@classLabel true a b\n"
    "@data\n"
    "1,2,3:4.5,-5,6e-1:a\n"
    "\n"
    "0.25,0,-1:7,8,9:b\r\n";

Expected<TsDataset> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_ts(in, "toy.ts");
}

TEST(UeaTs, ReadsAGoodFileValueByValue) {
  auto d = parse(kGood);
  ASSERT_TRUE(d.ok()) << d.error().message();
  EXPECT_EQ(d->problem_name, "Toy");
  EXPECT_EQ(d->dimensions, 2);
  EXPECT_EQ(d->series_length, 3);
  EXPECT_TRUE(d->equal_length);
  EXPECT_EQ(d->class_labels, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(d->size(), 2u);
  EXPECT_EQ(d->labels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(d->lines, (std::vector<int>{12, 14}));
  Eigen::MatrixXd m0(2, 3), m1(2, 3);
  m0 << 1, 2, 3, 4.5, -5, 0.6;
  m1 << 0.25, 0, -1, 7, 8, 9;
  EXPECT_EQ(d->series[0], m0);
  EXPECT_EQ(d->series[1], m1);
  const auto s = to_sentences(*d, "toy.ts");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].name, "toy.ts:14");
  EXPECT_EQ(s[1].labels, std::vector<std::string>{"b"});
  EXPECT_EQ(s[1].frames, m1);
}

TEST(UeaTs, UnequalLengthsAndUndeclaredDimensions) {
  auto d = parse("@classLabel true x\n@data\n1,2:3,4:x\n5:6:x\n");
  ASSERT_TRUE(d.ok()) << d.error().message();
  EXPECT_EQ(d->dimensions, 2);
  EXPECT_EQ(d->series[0].cols(), 2);
  EXPECT_EQ(d->series[1].cols(), 1);
}

// Replaces line `n` (1-based) of the good file.
std::string with_line(int n, const std::string& line) {
  std::istringstream in(kGood);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == n ? line : l) + "\n";
  return out;
}

void expect_error(const std::string& text, const std::string& expected) {
  auto d = parse(text);
  ASSERT_FALSE(d.ok()) << "accepted:\n" << text;
  EXPECT_EQ(d.error().message(), expected);
  EXPECT_EQ(d.error().message().find('\n'), std::string::npos);
}

TEST(UeaTs, EveryKindOfBadLineIsOneLineNamingFileAndLine) {
  expect_error(with_line(12, "1,2,x:4,5,6:a"), "toy.ts:12: dimension 1 value 3 'x' is not a number");
  expect_error(with_line(12, "1,2,3:4,,6:a"), "toy.ts:12: dimension 2 value 2 '' is not a number");
  expect_error(with_line(12, "1,2,3:4,?,6:a"),
               "toy.ts:12: dimension 2 value 2 '?' is missing; missing values are not supported, interpolate them first");
  expect_error(with_line(12, "1,2,3:4,NaN,6:a"),
               "toy.ts:12: dimension 2 value 2 'NaN' is missing; missing values are not supported, interpolate them first");
  expect_error(with_line(12, "1,2,inf:4,5,6:a"), "toy.ts:12: dimension 1 value 3 'inf' is not finite");
  expect_error(with_line(12, "1,2,1e999:4,5,6:a"), "toy.ts:12: dimension 1 value 3 '1e999' is out of range for a double");
  expect_error(with_line(12, "1,2,3:a"), "toy.ts:12: sample has 1 dimensions, expected 2 (@dimensions)");
  expect_error(with_line(12, "1,2,3:4,5,6:7,8,9:a"), "toy.ts:12: sample has 3 dimensions, expected 2 (@dimensions)");
  expect_error(with_line(12, "1,2,3,4:4,5,6:a"),
               "toy.ts:12: dimension 2 has 3 values, dimension 1 has 4; a sample's dimensions must have one length");
  expect_error(with_line(12, "1,2:4,5:a"), "toy.ts:12: sample has 2 values per dimension, @seriesLength is 3");
  expect_error(with_line(12, "1,2,3:4,5,6:c"), "toy.ts:12: class label 'c' is not declared in @classLabel (a b)");
  expect_error(with_line(12, "1,2,3"), "toy.ts:12: a sample needs its series and a class label separated by ':', found no ':'");
  expect_error(with_line(12, "(0,1),(1,2):(0,3),(1,4):a"),
               "toy.ts:12: dimension 1 has time stamps ('(t,v)' pairs); not supported");
  expect_error(with_line(12, "@dimensions 2"), "toy.ts:12: header '@dimensions' after @data");
  expect_error(with_line(7, "@dimensions two"), "toy.ts:7: @dimensions takes one positive whole number, found 'two'");
  expect_error(with_line(7, "@dimensions 0"), "toy.ts:7: @dimensions takes one positive whole number, found '0'");
  expect_error(with_line(8, "@equalLength maybe"), "toy.ts:8: @equalLength takes true or false, found 'maybe'");
  expect_error(with_line(4, "@timeStamps true"),
               "toy.ts:4: time-stamped series (@timeStamps true) are not supported; resample them to a fixed rate");
  expect_error(with_line(10, "@classLabel false"),
               "toy.ts:10: @classLabel false: regression files are not supported; only classification");
  expect_error(with_line(10, "@classLabel true"), "toy.ts:10: @classLabel true declares no labels");
  expect_error(with_line(10, "@classLabel true a a"), "toy.ts:10: @classLabel declares 'a' twice");
  expect_error(with_line(10, "@targetLabel true"),
               "toy.ts:10: @targetLabel: regression files are not supported; only classification");
  expect_error(with_line(6, "@colour blue"),
               "toy.ts:6: unknown header '@colour'; expected @problemName, @timeStamps, @missing, @univariate, "
               "@dimensions, @equalLength, @seriesLength, @classLabel or @data");
  expect_error(with_line(6, "1,2,3:4,5,6:a"),
               "toy.ts:6: data before @data: '1,2,3:4,5,6:a'; headers start with '@', comments with '#'");
  expect_error(with_line(10, "# no labels"), "toy.ts:11: @data before @classLabel; a classification file declares its labels");
  expect_error("@classLabel true a\n", "toy.ts: no @data line; not a .ts file");
  expect_error("@classLabel true a\n@data\n\n", "toy.ts: no samples after @data");
  // Equal length declared without @seriesLength: the first sample sets it.
  expect_error("@equalLength true\n@classLabel true a\n@data\n1,2:3,4:a\n1:2:a\n",
               "toy.ts:5: sample has 1 values per dimension, the first 2 (@equalLength true)");
  // A long value is cut in the message.
  const std::string longv(100, 'z');
  auto d = parse(with_line(12, "1,2," + longv + ":4,5,6:a"));
  ASSERT_FALSE(d.ok());
  EXPECT_LT(d.error().message().size(), 100u);
}

TEST(UeaTs, MissingFileNamesThePath) {
  auto d = read_ts("/nonexistent/x.ts");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message().rfind("/nonexistent/x.ts: cannot open", 0), 0u) << d.error().message();
}

TEST(UeaTs, SyntheticRoundTripIsExact) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1e3);
  TsDataset d;
  d.problem_name = "Synthetic";
  d.dimensions = 4;
  d.equal_length = false;
  d.class_labels = {"1.0", "2.0", "up"};
  for (int i = 0; i < 20; ++i) {
    Eigen::MatrixXd m(4, 3 + i % 7);
    for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = g(rng) / (1 + i);
    d.series.push_back(m);
    d.labels.push_back(d.class_labels[static_cast<size_t>(i) % 3]);
  }
  const std::string path = (std::filesystem::temp_directory_path() / ("pbi_uea_" + std::to_string(::getpid()) + ".ts")).string();
  ASSERT_TRUE(write_ts(d, path).ok());
  auto back = read_ts(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(back->problem_name, "Synthetic");
  EXPECT_EQ(back->dimensions, 4);
  EXPECT_EQ(back->class_labels, d.class_labels);
  EXPECT_EQ(back->labels, d.labels);
  ASSERT_EQ(back->size(), d.size());
  for (size_t i = 0; i < d.size(); ++i) EXPECT_EQ(back->series[i], d.series[i]) << "sample " << i;  // bit-exact
}

// The real files, when the data folder is beside the repository: the counts the archive
// documents, 30 per class in each split, and the first value of the first training sample
// as printed in the file.
TEST(UeaTs, NatopsFilesMatchTheArchiveDescription) {
  const std::string dir = PBI_NATOPS_DIR;
  PBI_REQUIRE_CAPABILITY(std::filesystem::exists(dir + "/NATOPS_TRAIN.ts")) << "no NATOPS data in " << dir;
  for (const char* split : {"TRAIN", "TEST"}) {
    auto d = read_ts(dir + "/NATOPS_" + split + ".ts");
    ASSERT_TRUE(d.ok()) << d.error().message();
    EXPECT_EQ(d->problem_name, "NATOPS");
    EXPECT_EQ(d->dimensions, 24);
    EXPECT_EQ(d->series_length, 51);
    ASSERT_EQ(d->size(), 180u);
    for (const auto& c : d->class_labels) EXPECT_EQ(std::count(d->labels.begin(), d->labels.end(), c), 30) << c;
    for (const auto& m : d->series) EXPECT_EQ(m.cols(), 51);
  }
  // Independently of the parser: the first number after the @data line, read by hand.
  std::ifstream in(dir + "/NATOPS_TRAIN.ts");
  std::string line;
  while (std::getline(in, line) && line.rfind("@data", 0) != 0) {}
  std::getline(in, line);
  const double first = std::stod(line.substr(0, line.find(',')));
  const std::string last_label = line.substr(line.rfind(':') + 1);
  auto d = read_ts(dir + "/NATOPS_TRAIN.ts");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->series[0](0, 0), first);
  EXPECT_EQ(d->labels[0], last_label);
}

}  // namespace
}  // namespace pbi::hmm
