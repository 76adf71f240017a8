#include "gesture_service/core.hpp"

#include <spdlog/spdlog.h>

#include "gesture/models.hpp"
#include "gesture/msg.hpp"
#include "hand/msg.hpp"
#include "hmm/io.hpp"
#include "hmm/mllr.hpp"

namespace pbi::gesture_service {

std::unique_ptr<GestureCore> GestureCore::create(const GestureConfig& config)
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
    if (hmm::Status s = gesture::check_models(*models, config.models); !s) throw app::ConfigError(s.error().message());
    return std::unique_ptr<GestureCore>(new GestureCore(config, std::move(models)));
}

GestureCore::GestureCore(const GestureConfig& config, std::unique_ptr<hmm::ModelSet> models)
    : config_(config), models_(std::move(models)),
      validator_(hand::SampleValidator::Options{.max_age_ns = static_cast<std::int64_t>(config.max_age * 1e9)})
{
    auto s = gesture::GestureSpotter::create(*models_, config_.spotter_options());
    if (!s) throw app::ConfigError(config_.models + ": " + s.error().message());
    spotter_ = std::move(*s);
    if (config_.adapt_online) {
        gesture::OnlineAdaptation::Options o;
        o.chunk_frames = static_cast<int>(config_.adapt_chunk * 60.0);
        o.penalty = config_.penalty;
        online_ = std::make_unique<gesture::OnlineAdaptation>(*models_, o);
    }
}

std::vector<msg::GestureEvent> GestureCore::publishable(std::vector<gesture::SpottedGesture> gestures)
{
    std::vector<msg::GestureEvent> out;
    for (const gesture::SpottedGesture& g : gestures) {
        ++counters_.events;
        out.push_back(gesture::to_msg(g, "gesture-" + std::to_string(g.start_ns) + "-" + std::to_string(counters_.events)));
    }
    return out;
}

std::vector<msg::GestureEvent> GestureCore::on_sample(const msg::GloveSample& m, std::int64_t now_ns)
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
    std::vector<gesture::SpottedGesture> out = spotter_->push(*s);
    if (online_) {
        if (auto adapted = online_->add(s->side, s->angles)) {
            latest_ = std::move(adapted);
            spdlog::info("adapted models ready (update {}): last transcript of {} words", online_->updates(),
                         online_->last_transcript().size());
        }
        const int h = s->side == hand::Side::kLeft ? 0 : 1;
        gesture::HandSpotter& spotter = spotter_->hand(s->side);
        if (latest_ && in_use_[h] != latest_ && spotter.in_garbage()) {
            std::vector<gesture::SpottedGesture> decided;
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

std::vector<msg::GestureEvent> GestureCore::on_idle(std::int64_t now_ns)
{
    ++counters_.idle;
    return publishable(spotter_->idle(now_ns));
}

}  // namespace pbi::gesture_service
