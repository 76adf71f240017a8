#include "gesture_service.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "hand/msg.hpp"
#include "hand/vocabulary.hpp"
#include "hmm/io.hpp"
#include "hmm/mllr.hpp"

namespace pbi::gesture {

std::optional<std::string> absurd(const msg::GloveSample& m)
{
    auto beyond = [](const std::string& field, double v, double limit) -> std::optional<std::string> {
        if (std::abs(v) > limit) {
            return field + " = " + fmt::format("{:g}", v) + " beyond +-" + fmt::format("{:g}", limit);
        }
        return std::nullopt;
    };
    if (m.hand() != msg::HAND_LEFT && m.hand() != msg::HAND_RIGHT) {
        return "hand = " + std::to_string(static_cast<int>(m.hand())) + " is not HAND_LEFT or HAND_RIGHT";
    }
    for (std::size_t j = 0; j < m.joint_angles().size(); ++j) {
        if (auto why = beyond("joint_angles[" + std::to_string(j) + "]", m.joint_angles()[j], kMaxJointAngle)) return why;
    }
    const msg::Pose3& w = m.wrist();
    for (auto [field, v] : {std::pair{"wrist.position.x", w.position().x()}, std::pair{"wrist.position.y", w.position().y()},
                            std::pair{"wrist.position.z", w.position().z()}}) {
        if (auto why = beyond(field, v, kMaxWristCoordinate)) return why;
    }
    for (auto [field, v] : {std::pair{"wrist.qw", w.qw()}, std::pair{"wrist.qx", w.qx()}, std::pair{"wrist.qy", w.qy()},
                            std::pair{"wrist.qz", w.qz()}}) {
        if (auto why = beyond(field, v, kMaxQuaternion)) return why;
    }
    return std::nullopt;
}

GestureConfig GestureConfig::load(app::ConfigFile& f)
{
    GestureConfig c;
    f.read("models", c.models);
    f.read("transform", c.transform);
    f.read("user_id", c.user_id);
    f.read("beam", c.beam, {.min = 1, .max = 1e6});
    f.read("penalty", c.penalty, {.min = -1e4, .max = 1e4});
    f.read("max_delay", c.max_delay, {.min = 1, .max = 6000});
    f.read("decision_margin", c.decision_margin, {.min = -1, .max = 1e6});
    f.read("pair_window", c.pair_window, {.min = 0, .max = 10});
    f.read("max_gap", c.max_gap, {.min = 0.02, .max = 60});
    f.read("idle_timeout", c.idle_timeout, {.min = 0.05, .max = 600});
    f.read("max_age", c.max_age, {.min = 0.001, .max = 60});
    f.read("adapt_online", c.adapt_online);
    f.read("adapt_chunk", c.adapt_chunk, {.min = 1, .max = 3600});
    f.read("log_level", c.log_level);
    f.reject_unknown();
    return c;
}

hand::SpotterOptions GestureConfig::spotter_options() const
{
    hand::SpotterOptions o;
    o.beam = beam;
    o.word_insertion_penalty = penalty;
    o.max_delay = max_delay;
    o.decision_margin = decision_margin;
    o.pair_window = pair_window;
    o.max_gap = max_gap;
    o.idle_timeout = idle_timeout;
    return o;
}

std::unique_ptr<GestureService> GestureService::create(const GestureConfig& config)
{
    auto loaded = hmm::load_models(config.models);
    if (!loaded) throw app::ConfigError(loaded.error().message());
    auto models = std::make_unique<hmm::ModelSet>(std::move(*loaded));
    if (!config.transform.empty()) {
        auto t = hmm::load_transform(config.transform);
        if (!t) throw app::ConfigError(t.error().message());
        auto adapted = hmm::apply(*models, *t);
        if (!adapted) throw app::ConfigError(config.transform + ": " + adapted.error().message());
        *models = std::move(*adapted);
    }
    if (hmm::Status s = hand::check_models(*models, config.models); !s) throw app::ConfigError(s.error().message());
    return std::unique_ptr<GestureService>(new GestureService(config, std::move(models)));
}

GestureService::GestureService(const GestureConfig& config, std::unique_ptr<hmm::ModelSet> models)
    : config_(config), models_(std::move(models)),
      validator_(hand::SampleValidator::Options{.max_age_ns = static_cast<std::int64_t>(config.max_age * 1e9)})
{
    auto s = hand::GestureSpotter::create(*models_, config_.spotter_options());
    if (!s) throw app::ConfigError(config_.models + ": " + s.error().message());
    spotter_ = std::move(*s);
    if (config_.adapt_online) {
        hand::OnlineAdaptation::Options o;
        o.chunk_frames = static_cast<int>(config_.adapt_chunk * 60.0);
        o.penalty = config_.penalty;
        online_ = std::make_unique<hand::OnlineAdaptation>(*models_, o);
    }
}

std::vector<msg::GestureEvent> GestureService::publishable(std::vector<hand::SpottedGesture> gestures)
{
    std::vector<msg::GestureEvent> out;
    for (const hand::SpottedGesture& g : gestures) {
        ++counters_.events;
        out.push_back(hand::to_msg(g, "gesture-" + std::to_string(g.start_ns) + "-" + std::to_string(counters_.events)));
    }
    return out;
}

std::vector<msg::GestureEvent> GestureService::on_sample(const msg::GloveSample& m, std::int64_t now_ns)
{
    ++counters_.samples;
    if (!config_.user_id.empty() && m.user_id() != config_.user_id) {
        ++counters_.other_users;
        return {};
    }
    auto s = hand::from_msg(m);
    std::string why = s ? validator_.check(*s, now_ns) : s.error().message();
    if (!why.empty()) {
        const long n = ++counters_.dropped;
        if (n <= 3 || n % 100 == 0) spdlog::warn("dropped a glove sample ({} so far): {}", n, why);
        return {};
    }
    std::vector<hand::SpottedGesture> out = spotter_->push(*s);
    if (online_) {
        if (auto adapted = online_->add(s->side, s->angles)) {
            latest_ = std::move(adapted);
            spdlog::info("adapted models ready (update {}): last transcript of {} words", online_->updates(),
                         online_->last_transcript().size());
        }
        const int h = s->side == hand::Side::kLeft ? 0 : 1;
        hand::HandSpotter& spotter = spotter_->hand(s->side);
        if (latest_ && in_use_[h] != latest_ && spotter.in_garbage()) {
            std::vector<hand::SpottedGesture> decided;
            if (hmm::Status st = spotter.set_models(*latest_, decided); st) {
                in_use_[h] = latest_;
                ++counters_.model_swaps;
                for (auto& g : decided) out.push_back(std::move(g));
            } else {
                spdlog::warn("adapted models refused: {}", st.error().message());
            }
        }
    }
    return publishable(std::move(out));
}

std::vector<msg::GestureEvent> GestureService::on_idle(std::int64_t now_ns)
{
    return publishable(spotter_->idle(now_ns));
}

}  // namespace pbi::gesture
