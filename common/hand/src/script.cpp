#include "hand/script.hpp"

#include <cmath>
#include <sstream>

#include "hand/vocabulary.hpp"

namespace pbi::hand {

namespace {

bool number(std::istringstream& in, double& out)
{
    std::string tok;
    if (!(in >> tok)) return false;
    try {
        size_t used = 0;
        out = std::stod(tok, &used);
        return used == tok.size() && std::isfinite(out);
    } catch (const std::exception&) {
        return false;
    }
}

std::string symbols_list()
{
    std::string s;
    for (const std::string& g : gesture_symbols()) s += (s.empty() ? "" : " ") + g;
    return s;
}

}  // namespace

base::Expected<ScriptStep> parse_step(const std::string& text)
{
    ScriptStep st;
    st.text = text;
    std::istringstream in(text);
    std::string word;
    auto bad = [&](const std::string& why) { return base::Error("script step '" + text + "': " + why); };
    if (!(in >> word)) return bad("empty step");
    if (word == "left" || word == "right" || word == "both") {
        st.left = word != "right";
        st.right = word != "left";
        if (!(in >> word)) return bad("expected a gesture, 'garbage' after '" + std::string(st.left && st.right ? "both" : st.left ? "left" : "right") + "'");
    }
    if (word == "pause" || word == "garbage") {
        st.kind = word == "pause" ? ScriptStep::Kind::kPause : ScriptStep::Kind::kRandom;
        if (st.kind == ScriptStep::Kind::kPause) st.left = st.right = true;
        if (!number(in, st.seconds) || st.seconds <= 0 || st.seconds > 3600)
            return bad("expected the seconds after '" + word + "' (0 < S <= 3600)");
        if (in >> word) return bad("unexpected '" + word + "' at the end");
        return st;
    }
    const GestureDef* g = find_gesture(word);
    if (g == nullptr || g->cls == GestureClass::kGarbage)
        return bad("unknown gesture '" + word + "' (expected one of " + symbols_list() + ", garbage or pause)");
    st.symbol = word;
    while (in >> word) {
        if (word == "at" || word == "and") {
            if (g->cls != GestureClass::kPoint) return bad("'" + word + "' needs a pointing gesture (PTI PTL PTX)");
            double x = 0, y = 0;
            if (!number(in, x) || !number(in, y)) return bad("expected two numbers (x y in metres) after '" + word + "'");
            st.targets.emplace_back(x, y);
        } else if (word == "hold") {
            if (!number(in, st.hold) || st.hold < 0 || st.hold > 60) return bad("expected seconds after 'hold' (0 to 60)");
        } else if (word == "cycles") {
            double c = 0;
            if (!number(in, c) || c < 1 || c > 100 || c != std::floor(c)) return bad("expected a whole number after 'cycles' (1 to 100)");
            st.cycles = static_cast<int>(c);
        } else if (word == "for") {
            if (!number(in, st.seconds) || st.seconds <= 0 || st.seconds > 600) return bad("expected seconds after 'for'");
            st.cycles = std::max(1, static_cast<int>(std::lround(st.seconds / (g->cls == GestureClass::kTurn ? 0.75 : 0.55))));
        } else {
            return bad("unexpected '" + word + "' (expected at, and, hold, cycles or for)");
        }
    }
    const size_t hands = (st.left ? 1u : 0u) + (st.right ? 1u : 0u);
    if (g->cls == GestureClass::kPoint && st.targets.size() > hands)
        return bad("more targets than pointing hands");
    if (g->cls == GestureClass::kPoint && hands == 2 && st.targets.size() == 1)
        return bad("both hands point: give a target for each ('at X Y and X Y')");
    return st;
}

base::Expected<std::vector<ScriptStep>> parse_script(const std::vector<std::string>& steps)
{
    std::vector<ScriptStep> out;
    for (size_t i = 0; i < steps.size(); ++i) {
        auto s = parse_step(steps[i]);
        if (!s) return base::Error("step " + std::to_string(i + 1) + ": " + s.error().message());
        out.push_back(std::move(*s));
    }
    if (out.empty()) return base::Error("the script has no steps");
    return out;
}

ScriptRun perform_script(const UserProfile& user, const std::vector<ScriptStep>& steps, const SimulatedWorld& world,
                         std::uint64_t seed)
{
    Performer left(user, Side::kLeft, seed * 2 + 1), right(user, Side::kRight, seed * 2 + 2);
    Performer* hands[2] = {&left, &right};
    left.rest(0.5);
    right.rest(0.5);
    for (const ScriptStep& st : steps) {
        const bool acts[2] = {st.left, st.right};
        int k = 0;
        for (int h = 0; h < 2; ++h) {
            Performer& p = *hands[h];
            if (!acts[h]) continue;
            switch (st.kind) {
            case ScriptStep::Kind::kPause: p.rest(st.seconds); break;
            case ScriptStep::Kind::kRandom: p.garbage(st.seconds); break;
            case ScriptStep::Kind::kGesture: {
                GestureRequest r;
                r.symbol = st.symbol;
                r.hold = st.hold;
                r.cycles = st.cycles;
                if (!st.targets.empty()) r.target = st.targets[std::min(static_cast<size_t>(k), st.targets.size() - 1)];
                p.perform(r);
                break;
            }
            }
            ++k;
        }
        // The idle hand rests while the other acts; both then wait for the slower.
        const size_t n = std::max(left.frames().size(), right.frames().size());
        for (Performer* p : hands) {
            const double missing = static_cast<double>(n - p->frames().size()) / kRateHz;
            if (missing <= 0) continue;
            const bool idle = !acts[p == &left ? 0 : 1];
            if (idle && missing > 0.5) {
                p->rest(missing);
            } else {
                p->hold(missing);
            }
            while (p->frames().size() < n) p->hold(1.0 / kRateHz);
        }
    }
    left.rest(0.8);
    right.rest(0.8);
    ScriptRun run;
    TransmitterMount real = world.configured;
    real.position += world.transmitter_error;
    for (int h = 0; h < 2; ++h) {
        Performer& p = *hands[h];
        GloveSimulator glove(user, p.side(), real, world.configured, seed * 2 + 11 + static_cast<std::uint64_t>(h));
        const size_t n = std::min(left.frames().size(), right.frames().size());
        for (size_t i = 0; i < n; ++i) run.readings[static_cast<size_t>(h)].push_back(glove.measure(p.frames()[i]));
        run.truth[static_cast<size_t>(h)] = p.truth();
    }
    return run;
}

}  // namespace pbi::hand
