#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "hmm/io.hpp"
#include "hmm/synth.hpp"

namespace pbi::hmm {
namespace {

namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pbi_hmm_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  void write(const std::string& n, const std::string& text) const {
    std::ofstream(path(n), std::ios::binary) << text;
  }
  fs::path dir_;
};

ModelSet some_models() {
  std::mt19937_64 rng(1);
  ModelSet ms = random_model_set(3, 3, Topology{.num_states = 2, .skip = 0.1, .num_mixtures = 2}, 2.0, rng);
  (void)ms.add_word("W", {"u0", "u2"});
  ms.set_var_floor(Eigen::VectorXd::Constant(3, 0.01));
  return ms;
}

TEST_F(IoTest, ModelsRoundTripExactly) {
  const ModelSet ms = some_models();
  ASSERT_TRUE(save_models(ms, path("m.pbhmm")).ok());
  auto back = load_models(path("m.pbhmm"));
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(serialize_models(*back), serialize_models(ms));
  ASSERT_EQ(back->words().size(), ms.words().size());
  EXPECT_EQ(back->words().back().units, (std::vector<int>{0, 2}));
  EXPECT_TRUE(back->var_floor().isApprox(ms.var_floor()));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temporary left
}

// The disk failing at each step of a save (base::FaultyFileSystem): the error names the
// file and the reason, and the model file stays the one saved before, loadable.
TEST_F(IoTest, ADiskThatFailsAtAnyStepOfASaveKeepsTheOldModels) {
  using Fault = base::FaultyFileSystem::Fault;
  const std::string p = path("m.pbhmm");
  const ModelSet old = some_models();
  base::FaultyFileSystem disk;
  ASSERT_TRUE(save_models(old, p, disk).ok());
  ModelSet changed = some_models();
  (void)changed.add_word("V", {"u1"});
  for (const auto& [fault, reason] : {std::pair{Fault::kShortWrite, ": write failed: No space left on device"},
                                      std::pair{Fault::kFailedSync, ": fsync failed: Input/output error"},
                                      std::pair{Fault::kFailedRename, ": rename failed: Invalid cross-device link"}}) {
    disk.arm(fault);
    const Status s = save_models(changed, p, disk);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message().rfind(p, 0), 0u) << s.error().message();
    EXPECT_NE(s.error().message().find(reason), std::string::npos) << s.error().message();
    auto back = load_models(p);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(serialize_models(*back), serialize_models(old));
  }
  disk.arm(Fault::kCrashBeforeRename);
  EXPECT_THROW((void)save_models(changed, p, disk), base::FaultyFileSystem::SimulatedCrash);
  auto back = load_models(p);
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(serialize_models(*back), serialize_models(old));
  EXPECT_EQ(disk.fired(), 4u);
}

TEST_F(IoTest, TruncatedCorruptAndForeignFilesAreRefused) {
  const std::string good = serialize_models(some_models());
  const std::string p = path("m.pbhmm");
  auto load_bytes = [&](const std::string& bytes) {
    write("m.pbhmm", bytes);
    return load_models(p);
  };
  auto t = load_bytes(good.substr(0, good.size() - 10));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message(), p + ": truncated or padded: header promises " + std::to_string(good.size() - 24) +
                                     " bytes of data, file has " + std::to_string(good.size() - 34));
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  auto c = load_bytes(flipped);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message(), p + ": checksum mismatch; the file is corrupt");
  auto f = load_bytes("hello world, this is not a model file");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message(), p + ": not a PBI model file (bad or missing header); expected one written by 'pbi model'");
  std::string newer = good;
  newer[8] = 9;
  auto v = load_bytes(newer);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().message(), p + ": format version 9 is newer than this build reads (1); update PBI");
  auto missing = load_models(path("nope.pbhmm"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message(), path("nope.pbhmm") + ": cannot open: No such file or directory");
}

TEST_F(IoTest, ValidContainerWithInvalidModelIsRefused) {
  ModelSet ms = some_models();
  ms.mutable_units()[1].states[0].vars(2, 1) = 0.0;  // would divide by zero
  auto r = parse_models(serialize_models(ms), "x.pbhmm");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message(), "x.pbhmm: unit 'u1' state 1 mixture 2: variance[2] = 0 must be finite and > 0");
}

TEST_F(IoTest, TransformRoundTrip) {
  MllrTransform t;
  t.dim = 2;
  t.base_signature = "sig";
  t.gaussian_class = {0, 1, 1};
  MllrTransform::Class k;
  k.w = Eigen::MatrixXd::Random(2, 3);
  k.h = Eigen::Vector2d(1.5, 0.5);
  k.occupancy = 12;
  t.classes = {k, k};
  t.classes[1].h.resize(0);
  ASSERT_TRUE(save_transform(t, path("x.pbx")).ok());
  auto back = load_transform(path("x.pbx"));
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(back->gaussian_class, t.gaussian_class);
  EXPECT_TRUE(back->classes[0].w.isApprox(k.w));
  EXPECT_EQ(back->classes[1].h.size(), 0);
  auto wrong = parse_models(serialize_transform(t), "x.pbx");  // a transform is not a model
  ASSERT_FALSE(wrong.ok());
}

TEST_F(IoTest, FrameFilesAndManifest) {
  write("a.txt", "# glove\n1 2 3\n\n4 5 6\n");
  auto f = read_frames(path("a.txt"));
  ASSERT_TRUE(f.ok()) << f.error().message();
  ASSERT_EQ(f->rows(), 3);
  ASSERT_EQ(f->cols(), 2);
  EXPECT_EQ((*f)(2, 1), 6);
  write("b.txt", "1 2 3\n4 x 6\n");
  EXPECT_EQ(read_frames(path("b.txt")).error().message(), path("b.txt") + ":2: field 2 'x' is not a number");
  write("c.txt", "1 2 3\n4 5\n");
  EXPECT_EQ(read_frames(path("c.txt")).error().message(), path("c.txt") + ":2: 2 values, line 1 has 3");
  write("d.txt", "1 2 3\n4 nan 6\n");
  EXPECT_EQ(read_frames(path("d.txt")).error().message(),
            path("d.txt") + ":2: field 2 is nan; frames must be finite numbers");
  write("m.txt", "a.txt PTI WVF\n\n# comment\nb.txt\n");
  EXPECT_EQ(read_manifest(path("m.txt")).error().message(),
            path("m.txt") + ":4: 'b.txt' has no labels; expected: <frame file> <label> [<label> ...]");
  write("m2.txt", "a.txt PTI WVF\nd.txt GBG\n");
  auto corpus = load_corpus(dir_.string(), path("m2.txt"));
  ASSERT_FALSE(corpus.ok());
  EXPECT_EQ(corpus.error().message(), path("d.txt") + ":2: field 2 is nan; frames must be finite numbers");
  write("m3.txt", "a.txt PTI WVF\n");
  auto ok = load_corpus(dir_.string(), path("m3.txt"));
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->front().labels, (std::vector<std::string>{"PTI", "WVF"}));
  ASSERT_TRUE(write_frames(*f, path("out.txt")).ok());
  EXPECT_TRUE(read_frames(path("out.txt"))->isApprox(*f));
}

}  // namespace
}  // namespace pbi::hmm
