#include "gesture_service/config.hpp"

namespace pbi::gesture_service {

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

gesture::SpotterOptions GestureConfig::spotter_options() const
{
    gesture::SpotterOptions o;
    o.beam = beam;
    o.word_insertion_penalty = penalty;
    o.max_delay = max_delay;
    o.decision_margin = decision_margin;
    o.pair_window = pair_window;
    o.max_gap = max_gap;
    o.idle_timeout = idle_timeout;
    return o;
}

}  // namespace pbi::gesture_service
