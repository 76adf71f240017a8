// Typed primitive parameters built in one line: every producer of tasks and commands
// (tests, interpretation, GUIs) writes calls like Goto(position = (1, 2)).
//   auto goto_p = msg::primitive_call("Goto", {msg::point_parameter("position", 1.0, 2.0)});
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <pbi_idl/pbi.h>

namespace pbi::msg {

inline Parameter scalar_parameter(const std::string& name, double value)
{
    Parameter p;
    p.name(name);
    p.kind(PARAMETER_SCALAR);
    p.values({value});
    return p;
}

// A point on the floor (z = 0).
inline Parameter point_parameter(const std::string& name, double x, double y)
{
    Parameter p;
    p.name(name);
    p.kind(PARAMETER_POINT);
    Point3 q;
    q.x(x);
    q.y(y);
    p.points({q});
    return p;
}

inline Parameter word_parameter(const std::string& name, const std::string& word)
{
    Parameter p;
    p.name(name);
    p.kind(PARAMETER_WORD);
    p.word(word);
    return p;
}

inline PrimitiveCall primitive_call(const std::string& primitive, std::vector<Parameter> parameters = {})
{
    PrimitiveCall c;
    c.primitive(primitive);
    c.parameters(std::move(parameters));
    return c;
}

}  // namespace pbi::msg
