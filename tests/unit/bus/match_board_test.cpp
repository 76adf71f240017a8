// The readiness board without DDS: a fake announcement writer records what the board
// writes, and the test plays the other participants' announcements into its handler.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <bus_idl/bus.h>

#include "match_board.hpp"

namespace pbi::bus::detail {
namespace {

using namespace std::chrono_literals;

class RecordingWriter final : public Writer {
public:
    Status write(const void* sample) override
    {
        {
            std::lock_guard lock(m_);
            written_.push_back(*static_cast<const pbi::bus::EndpointMatches*>(sample));
        }
        cv_.notify_all();
        return {};
    }
    Status dispose(const void* sample) override
    {
        std::lock_guard lock(m_);
        disposed_.push_back(static_cast<const pbi::bus::EndpointMatches*>(sample)->endpoint());
        return {};
    }
    std::size_t matched() const override { return 0; }
    bool wait_for_matched(std::size_t, Timeout) const override { return true; }
    bool wait_for_acknowledgments(Timeout) override { return true; }
    std::string guid() const override { return std::string(32, 'f'); }

    // What was written, once something was (the board's own thread writes).
    std::vector<pbi::bus::EndpointMatches> wait_written(Timeout timeout)
    {
        std::unique_lock lock(m_);
        cv_.wait_for(lock, timeout, [&] { return !written_.empty(); });
        return written_;
    }
    std::vector<std::string> disposed()
    {
        std::lock_guard lock(m_);
        return disposed_;
    }

private:
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<pbi::bus::EndpointMatches> written_;
    std::vector<std::string> disposed_;
};

class SilentReader final : public Reader {
public:
    bool take(void*, SampleInfo&) override { return false; }
    bool wait_for_data(Timeout) override { return false; }
    std::size_t matched() const override { return 0; }
    bool wait_for_matched(std::size_t, Timeout) const override { return true; }
    std::string guid() const override { return std::string(32, 'e'); }
};

const std::string kWriter = std::string(32, 'a');
const std::string kReader1 = std::string(32, 'b');
const std::string kReader2 = std::string(32, 'c');

class MatchBoardTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        auto w = std::make_unique<RecordingWriter>();
        writer_ = w.get();
        board_.start(std::move(w), std::make_unique<SilentReader>());
    }
    // A remote endpoint's announcement, as the board's reader would hand it over.
    void remote(const std::string& endpoint, std::vector<std::string> matched, bool valid = true)
    {
        pbi::bus::EndpointMatches m;
        m.endpoint(endpoint);
        m.matched(std::move(matched));
        SampleInfo info;
        info.valid_data = valid;
        board_.handler()(&m, info);
    }
    void set_peers(std::vector<std::string> peers)
    {
        std::lock_guard lock(peers_m_);
        peers_ = std::move(peers);
    }

    MatchBoard board_;
    RecordingWriter* writer_ = nullptr;
    std::mutex peers_m_;
    std::vector<std::string> peers_;  // what the local writer's listener has matched
    MatchBoard::MatchedNow matched_now = [this] {
        std::lock_guard lock(peers_m_);
        return peers_;
    };
};

TEST_F(MatchBoardTest, AMatchCountsOnlyOnceThePeerHasAnnouncedUs)
{
    auto local = board_.add(matched_now);
    board_.set_guid(local, kWriter);
    set_peers({kReader1});
    board_.changed(local);
    // This side has matched the reader; the reader has not said it matched us.
    EXPECT_FALSE(board_.wait_confirmed(local, 1, 200ms));
    remote(kReader1, {std::string(32, 'f')});  // matched someone else
    EXPECT_FALSE(board_.wait_confirmed(local, 1, 200ms));
    remote(kReader1, {std::string(32, 'f'), kWriter});
    EXPECT_TRUE(board_.wait_confirmed(local, 1, 5s));
    EXPECT_FALSE(board_.wait_confirmed(local, 2, 200ms)) << "one peer cannot count twice";
    board_.remove(local);
}

TEST_F(MatchBoardTest, AnAnnouncementFromAPeerThisSideHasNotMatchedDoesNotCount)
{
    auto local = board_.add(matched_now);
    board_.set_guid(local, kWriter);
    remote(kReader2, {kWriter});  // the reader matched us first: the usual other half
    EXPECT_FALSE(board_.wait_confirmed(local, 1, 200ms)) << "this side has not matched kReader2 yet";
    set_peers({kReader2});
    board_.changed(local);
    EXPECT_TRUE(board_.wait_confirmed(local, 1, 5s));
    remote(kReader2, {}, false);  // the reader went away (its announcement disposed)
    EXPECT_FALSE(board_.wait_confirmed(local, 1, 200ms));
    board_.remove(local);
}

TEST_F(MatchBoardTest, AnnouncesItsOwnMatchesAndDisposesThemWhenRemoved)
{
    auto local = board_.add(matched_now);
    set_peers({kReader1, kReader2});
    board_.changed(local);  // before the guid is known: nothing to announce yet
    board_.set_guid(local, kWriter);
    const auto written = writer_->wait_written(5s);
    ASSERT_FALSE(written.empty());
    EXPECT_EQ(written.back().endpoint(), kWriter);
    EXPECT_EQ(written.back().matched(), (std::vector<std::string>{kReader1, kReader2}));
    for (const auto& w : written) {
        EXPECT_FALSE(w.endpoint().empty()) << "announced before its guid was set";
    }
    board_.remove(local);
    EXPECT_EQ(writer_->disposed(), std::vector<std::string>{kWriter});
}

TEST(GuidHex, SixteenBytesAsThirtyTwoLowerCaseDigits)
{
    const unsigned char bytes[16] = {0x01, 0x0f, 0xab, 0xcd, 0, 0, 0, 0, 0, 0, 0, 0x10, 0, 0, 0x01, 0x03};
    EXPECT_EQ(guid_hex(bytes), "010fabcd000000000000001000000103");
}

}  // namespace
}  // namespace pbi::bus::detail
