#include "hand/vocabulary.hpp"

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

}  // namespace pbi::hand
