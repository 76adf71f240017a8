// pbi-gesture's tools (its train / corpus / adapt subcommands) as library functions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gesture_service/tools.hpp"
#include "hmm/io.hpp"
#include "temp_dir.hpp"

namespace pbi::gesture_service {
namespace {

namespace fs = std::filesystem;

const std::string kModels = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";

std::string read(const fs::path& p)
{
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(GestureTools, ACorpusFolderHasAManifestLineAndAFramesFilePerSentence)
{
    const testing::TempDir tmp("gesture-tools");
    const fs::path dir = tmp.path() / "corpus";
    ASSERT_EQ(write_corpus(dir.string(), 3, 2, {}), 0);
    std::istringstream manifest(read(dir / "manifest.txt"));
    const std::vector<hmm::Sentence> sentences = user_sentences(3, 2, {});
    ASSERT_EQ(sentences.size(), 2u);
    std::string line;
    for (const hmm::Sentence& s : sentences) {
        ASSERT_TRUE(std::getline(manifest, line));
        std::istringstream words(line);
        std::string file, label;
        words >> file;
        std::vector<std::string> labels;
        while (words >> label) labels.push_back(label);
        EXPECT_EQ(labels, s.labels) << line;
        auto frames = hmm::read_frames((dir / file).string());
        ASSERT_TRUE(frames.ok()) << frames.error().message();
        EXPECT_EQ(frames->cols(), s.frames.cols());
        EXPECT_TRUE(frames->isApprox(s.frames, 1e-6)) << file;
    }
    EXPECT_FALSE(std::getline(manifest, line)) << "one line per sentence";
    EXPECT_FALSE(read(dir / "dict.txt").empty());
}

TEST(GestureTools, AUsersSentencesDependOnItsSeedOnly)
{
    const auto a = user_sentences(4, 1, {});
    const auto b = user_sentences(4, 1, {});
    const auto c = user_sentences(5, 1, {});
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a[0].labels, b[0].labels);
    EXPECT_EQ(a[0].frames, b[0].frames);
    EXPECT_FALSE(a[0].frames.cols() == c[0].frames.cols() && a[0].frames == c[0].frames);
}

TEST(GestureTools, AdaptWritesATransformThatAppliesToTheModels)
{
    const testing::TempDir tmp("gesture-tools");
    const std::string out = tmp.file("user.xform");
    ASSERT_EQ(adapt(kModels, 9, 4, out), 0);
    auto t = hmm::load_transform(out);
    ASSERT_TRUE(t.ok()) << t.error().message();
    auto models = hmm::load_models(kModels);
    ASSERT_TRUE(models.ok());
    EXPECT_TRUE(hmm::apply(*models, *t).ok());
}

TEST(GestureTools, FailuresAreExitCodeOne)
{
    const testing::TempDir tmp("gesture-tools");
    EXPECT_EQ(adapt("/nonexistent/gesture.hmm", 9, 2, tmp.file("never.xform")), 1);
    EXPECT_EQ(tmp.entries(), 0u);
    EXPECT_EQ(adapt(kModels, 9, 2, "/nonexistent/dir/user.xform"), 1);
}

}  // namespace
}  // namespace pbi::gesture_service
