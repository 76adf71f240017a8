#include "robot/geometry.hpp"

#include <sstream>

namespace pbi::robot {

std::string to_text(Vec2 p)
{
    std::ostringstream s;
    s.precision(3);
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
}

std::string to_text(double v)
{
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
}

}  // namespace pbi::robot
