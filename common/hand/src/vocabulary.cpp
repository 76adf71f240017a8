#include "hand/vocabulary.hpp"

#include <sstream>

namespace pbi::hand {

const std::vector<GestureDef>& vocabulary()
{
    static const std::vector<GestureDef> v = {
        {"PTI", GestureClass::kPoint, {"pti"}, "point with the index finger"},
        {"PTL", GestureClass::kPoint, {"ptl"}, "point with the index finger, thumb up"},
        {"PTX", GestureClass::kPoint, {"ptx"}, "point with index and middle finger, thumb up"},
        {"GPW", GestureClass::kGrasp, {"gpw"}, "power grasp: a closed fist"},
        {"GPC", GestureClass::kGrasp, {"gpc"}, "precision grasp: thumb and index pinch"},
        {"WVF", GestureClass::kWaive, {"wvf1", "wvf2", "sp"}, "waive forward: the open hand flaps in the palm's direction"},
        {"WVB", GestureClass::kWaive, {"wvb1", "wvb2", "sp"}, "waive backward: the fingers beckon towards the user"},
        {"TNI", GestureClass::kTurn, {"tni1", "tni2"}, "turn counter-clockwise: the hand circles as if on a knob"},
        {"TNO", GestureClass::kTurn, {"tno1", "tno2"}, "turn clockwise"},
        {"OPN", GestureClass::kOpen, {"opn", "sp"}, "open hand, fingers spread"},
        {"GBG", GestureClass::kGarbage, {"gbg"}, "garbage: any other hand motion"},
    };
    return v;
}

const GestureDef* find_gesture(std::string_view symbol)
{
    for (const GestureDef& g : vocabulary()) {
        if (g.symbol == symbol) {
            return &g;
        }
    }
    return nullptr;
}

std::vector<std::string> gesture_symbols()
{
    std::vector<std::string> out;
    for (const GestureDef& g : vocabulary()) {
        if (g.cls != GestureClass::kGarbage) {
            out.push_back(g.symbol);
        }
    }
    return out;
}

std::string_view class_name(GestureClass cls)
{
    switch (cls) {
    case GestureClass::kPoint: return "Point";
    case GestureClass::kGrasp: return "Grasp";
    case GestureClass::kWaive: return "Waive";
    case GestureClass::kTurn: return "Turn";
    case GestureClass::kOpen: return "Open";
    case GestureClass::kGarbage: return "Garbage";
    }
    return "?";
}

hmm::ModelSet make_models(const ModelShape& shape)
{
    hmm::ModelSet ms(shape.dim);
    for (const GestureDef& g : vocabulary()) {
        for (const std::string& u : g.units) {
            if (ms.find_unit(u) >= 0) {
                continue;
            }
            hmm::Topology t{.num_states = shape.static_states, .self_loop = shape.self_loop, .num_mixtures = shape.mixtures};
            const bool dynamic = g.cls == GestureClass::kWaive || g.cls == GestureClass::kTurn;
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
            } else if (g.cls == GestureClass::kGarbage) {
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
    for (const GestureDef& g : vocabulary()) {
        out << g.symbol;
        for (const std::string& u : g.units) {
            out << ' ' << u;
        }
        out << '\n';
    }
    return out.str();
}

hmm::Status check_models(const hmm::ModelSet& models, const std::string& name)
{
    for (const GestureDef& g : vocabulary()) {
        if (models.find_word(g.symbol) < 0) {
            return hmm::Error(name + ": gesture model set has no word '" + g.symbol +
                              "': train it with the vocabulary of common/hand (pbi-gesture train)");
        }
    }
    return {};
}

}  // namespace pbi::hand
