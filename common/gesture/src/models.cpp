#include "gesture/models.hpp"

#include <sstream>

namespace pbi::gesture {

hmm::ModelSet make_models(const ModelShape& shape)
{
    hmm::ModelSet ms(shape.dim);
    for (const hand::GestureDef& g : hand::vocabulary()) {
        for (const std::string& u : g.units) {
            if (ms.find_unit(u) >= 0) {
                continue;
            }
            hmm::Topology t{.num_states = shape.static_states, .self_loop = shape.self_loop, .num_mixtures = shape.mixtures};
            const bool dynamic = g.cls == hand::GestureClass::kWaive || g.cls == hand::GestureClass::kTurn;
            // A stroke or a half circle passes through many distinct postures quickly.
            const int stroke_states = shape.stroke_states;
            if (dynamic && u == g.units[0]) {
                // A preparation state that the entry may skip, then the first stroke.
                ms.add_unit(u, hmm::Topology{.num_states = stroke_states + 1, .self_loop = shape.self_loop,
                                             .num_mixtures = shape.mixtures});
                hmm::Unit& unit = ms.mutable_units().back();
                unit.trans(0, 1) = 0.5;
                unit.trans(0, 2) = 0.5;
                continue;
            }
            if (dynamic && u != "sp") t.num_states = stroke_states;
            if (u == "sp") {
                t = hmm::Topology{.num_states = 1, .self_loop = 0.5, .tee = 0.5, .num_mixtures = shape.mixtures};
            } else if (g.cls == hand::GestureClass::kGarbage) {
                t.num_mixtures = shape.garbage_mixtures;
            }
            ms.add_unit(u, t);
        }
        // Units are added above, so the word always resolves.
        (void)ms.add_word(g.symbol, g.units);
    }
    return ms;
}

std::string dictionary_text()
{
    std::ostringstream out;
    out << "# Gesture vocabulary (thesis Table 2): word and its units\n";
    for (const hand::GestureDef& g : hand::vocabulary()) {
        out << g.symbol;
        for (const std::string& u : g.units) {
            out << ' ' << u;
        }
        out << '\n';
    }
    return out.str();
}

base::Status check_models(const hmm::ModelSet& models, const std::string& name)
{
    for (const hand::GestureDef& g : hand::vocabulary()) {
        if (models.find_word(g.symbol) < 0) {
            return base::Error(name + ": gesture model set has no word '" + g.symbol +
                               "': train it with the vocabulary of common/hand (pbi-gesture train)");
        }
    }
    return {};
}

}  // namespace pbi::gesture
