#!/usr/bin/env python3
"""Generates JSON conversion for every type of an IDL file, next to fastddsgen's C++.

The `pbi` tool prints samples as JSON and reads samples from JSON; rather than a
hand-written copy of each type, this reads the same IDL that fastddsgen compiles and
emits, for every struct and enum:

    nlohmann::ordered_json to_json(const T&);
    void from_json(const nlohmann::ordered_json&, T&, const std::string& path);  // strict

plus `TypeName<T>::value`, the IDL scoped name both DDS vendors register, and
`for_each_type(F)` that calls F.template operator()<T>(name) per struct.
It understands the subset of IDL that idl/*.idl uses: modules, typedefs, enums,
@final structs, @key, primitive types, string, sequence<T> and one-dimensional arrays.

With two more outputs it also writes, in a header of its own (so that pbi_reflect.hpp and
what includes it stay as they are):

    std::optional<std::string> first_non_finite(const T&);  // "pose.x", or nullopt

Files whose content would not change are not rewritten.

usage: gen_json.py IDL HEADER_INCLUDE OUT_HPP OUT_CPP [FINITE_HPP FINITE_CPP]
"""
import re
import sys

PRIMITIVES = {
    "double": "number", "float": "number",
    "long long": "integer", "unsigned long long": "integer",
    "long": "integer", "unsigned long": "integer",
    "short": "integer", "unsigned short": "integer",
    "octet": "integer", "char": "integer", "boolean": "boolean", "string": "string",
}
CPP_TYPES = {
    "long long": "int64_t", "unsigned long long": "uint64_t", "long": "int32_t",
    "unsigned long": "uint32_t", "short": "int16_t", "unsigned short": "uint16_t",
    "octet": "uint8_t", "char": "char", "double": "double", "float": "float",
    "boolean": "bool", "string": "std::string",
}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def parse(text):
    """Returns (namespace, typedefs, enums, structs) in declaration order."""
    text = strip_comments(text)
    tokens = re.findall(r"[A-Za-z_][A-Za-z_0-9]*|@[A-Za-z_]+|<|>|\{|\}|;|\[|\]|[0-9]+|,|=|\"[^\"]*\"", text)
    pos = 0
    ns, typedefs, enums, structs = [], {}, {}, []

    def peek(k=0):
        return tokens[pos + k] if pos + k < len(tokens) else None

    def take(expected=None):
        nonlocal pos
        tok = tokens[pos]
        if expected is not None and tok != expected:
            raise SyntaxError(f"expected '{expected}', found '{tok}' (token {pos})")
        pos += 1
        return tok

    def parse_type():
        if peek() == "sequence":
            take("sequence"); take("<")
            inner = parse_type()
            if peek() == ",":
                take(","); take()
            take(">")
            return ("sequence", inner)
        words = [take()]
        while words[-1] in ("unsigned", "long") and peek() in ("long", "short"):
            words.append(take())
        name = " ".join(words)
        return ("name", name)

    depth_ns = []
    while pos < len(tokens):
        tok = take()
        if tok == "module":
            depth_ns.append(take()); take("{")
            ns = list(depth_ns)
        elif tok == "}":
            depth_ns.pop()
            if peek() == ";":
                take(";")
        elif tok == "typedef":
            t = parse_type(); name = take(); take(";")
            typedefs[name] = t
        elif tok == "enum":
            name = take(); take("{")
            values = []
            while peek() != "}":
                values.append(take())
                if peek() == ",":
                    take(",")
            take("}"); take(";")
            enums[name] = values
        elif tok == "const":
            while take() != ";":
                pass
        elif tok.startswith("@"):
            continue
        elif tok == "struct":
            name = take(); take("{")
            fields = []
            while peek() != "}":
                key = False
                while peek().startswith("@"):
                    key = key or take() == "@key"
                t = parse_type()
                fname = take()
                array = None
                if peek() == "[":
                    take("["); array = int(take()); take("]")
                take(";")
                fields.append({"name": fname, "type": t, "array": array, "key": key})
            take("}"); take(";")
            structs.append((name, fields))
        else:
            raise SyntaxError(f"unexpected '{tok}' at token {pos}")
    return ns, typedefs, enums, structs


def resolve(t, typedefs):
    while t[0] == "name" and t[1] in typedefs:
        t = typedefs[t[1]]
    return t


def write_if_changed(path, text):
    try:
        if open(path).read() == text:
            return
    except OSError:
        pass
    open(path, "w").write(text)


def emit_finite(idl_path, header_include, ns, typedefs, structs, out_hpp, out_cpp):
    nsq = "::".join(ns)
    struct_names = [s for s, _ in structs]
    floating = {}  # struct -> whether it holds a double or float anywhere

    def has_float(t):
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            return has_float(t[1])
        if t[1] in ("double", "float"):
            return True
        if t[1] in struct_names:
            return floating.get(t[1], False)
        return False

    for s_name, fields in structs:  # IDL order: a struct's members are declared before it
        floating[s_name] = any(has_float(f["type"]) for f in fields)

    def finite_stmt(t, expr, path, depth):
        # Statements returning the path (a std::string expression) of the first non-finite
        # value in `expr`.
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            i = f"i{depth}"
            inner = finite_stmt(t[1], f"{expr}[{i}]", f'{path} + "[" + std::to_string({i}) + "]"', depth + 1)
            return f"for (std::size_t {i} = 0; {i} < {expr}.size(); ++{i}) {{ {inner} }}"
        if t[1] in ("double", "float"):
            return f"if (!std::isfinite({expr})) return {path};"
        return f'if (auto p = first_non_finite({expr})) return {path} + "." + *p;'

    h = ["// Generated by idl/gen_json.py from " + idl_path.split("/")[-1] + "; do not edit.",
         "#pragma once\n#include <optional>\n#include <string>",
         f'#include "{header_include}"\n', f"namespace {nsq} {{\n",
         "// The path of the first NaN or infinite double/float field of v (nested and in",
         "// sequences, e.g. \"pose.x\" or \"primitives[1].parameters[0].values[0]\"); nullopt when",
         "// every one is finite. Services refuse such samples where they enter."]
    c = ["// Generated by idl/gen_json.py; do not edit.",
         f'#include "{out_hpp.split("/")[-1]}"\n#include <cmath>\n', f"namespace {nsq} {{\n"]
    for s_name, fields in structs:
        h.append(f"std::optional<std::string> first_non_finite(const {s_name}& v);")
        c.append(f"std::optional<std::string> first_non_finite([[maybe_unused]] const {s_name}& v)\n{{")
        for f in fields:
            if not has_float(f["type"]):
                continue
            expr = f"v.{f['name']}()"
            path = f'std::string("{f["name"]}")'
            if f["array"]:
                inner = finite_stmt(f["type"], f"{expr}[i]", f'{path} + "[" + std::to_string(i) + "]"', 1)
                c.append(f"    for (std::size_t i = 0; i < {expr}.size(); ++i) {{ {inner} }}")
            else:
                c.append("    " + finite_stmt(f["type"], expr, path, 0))
        c.append("    return std::nullopt;\n}\n")
    h.append(f"\n}}  // namespace {nsq}")
    c.append(f"}}  // namespace {nsq}")
    write_if_changed(out_hpp, "\n".join(h) + "\n")
    write_if_changed(out_cpp, "\n".join(c) + "\n")


def emit(idl_path, header_include, out_hpp, out_cpp, finite_hpp=None, finite_cpp=None):
    ns, typedefs, enums, structs = parse(open(idl_path).read())
    if finite_hpp:
        emit_finite(idl_path, header_include, ns, typedefs, structs, finite_hpp, finite_cpp)
    nsq = "::".join(ns)
    struct_names = [s for s, _ in structs]

    def to_expr(t, expr):
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            return f"seq_to_json({expr}, [](const auto& e) {{ return {to_expr(t[1], 'e')}; }})"
        name = t[1]
        if name in PRIMITIVES:
            if name in ("double", "float"):
                return f"number_to_json({expr})"
            return f"nlohmann::ordered_json({expr})"
        return f"to_json({expr})"

    def from_stmt(t, src, dst, path):
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            inner = from_stmt(t[1], "v", "e", "p")
            return (f"seq_from_json({src}, {dst}, {path}, [](const nlohmann::ordered_json& v, auto& e, "
                    f"const std::string& p) {{ {inner} }});")
        name = t[1]
        if name in PRIMITIVES:
            return f"scalar_from_json<{CPP_TYPES[name]}>({src}, {dst}, {path});"
        return f"from_json({src}, {dst}, {path});"

    h = []
    h.append("// Generated by idl/gen_json.py from " + idl_path.split("/")[-1] + "; do not edit.")
    h.append("#pragma once\n#include <functional>\n#include <string>\n#include <string_view>\n#include <nlohmann/json.hpp>")
    h.append(f'#include "{header_include}"\n')
    h.append(f"namespace {nsq} {{\n")
    h.append("// The IDL scoped name of a struct, the type name both DDS vendors register.")
    h.append("template <class T>\nstruct TypeName;")
    for s in struct_names:
        h.append(f'template <>\nstruct TypeName<{s}> {{\n    static constexpr const char* value = "{nsq}::{s}";\n}};')
    h.append("")
    for e in enums:
        h.append(f"nlohmann::ordered_json to_json(const {e}& v);")
        h.append(f"void from_json(const nlohmann::ordered_json& j, {e}& v, const std::string& path);")
    for s in struct_names:
        h.append(f"nlohmann::ordered_json to_json(const {s}& v);")
        h.append(f"void from_json(const nlohmann::ordered_json& j, {s}& v, const std::string& path);")
        h.append(f"void fill_example({s}& v, uint32_t seed);")
        h.append(f"void map_times({s}& v, const std::function<int64_t(int64_t)>& f);")
    h.append("")
    h.append("// map_times(v, f) replaces every TimeNs field t of v (nested ones too) by f(t), e.g.")
    h.append("// to move a recorded sample's time stamps to the time it is replayed at.")
    h.append("// A sample with every field set to a value other than its default (numbers from")
    h.append("// `seed`, two elements per sequence), for round-trip and interop tests.")
    h.append("template <class T>\nT make_example(uint32_t seed)\n{\n    T v;\n    fill_example(v, seed);\n    return v;\n}")
    h.append("\n// Calls f.template operator()<T>(\"" + nsq + "::T\") for every struct of the IDL.")
    h.append("template <class F>\nvoid for_each_type(F&& f)\n{")
    for s in struct_names:
        h.append(f'    f.template operator()<{s}>("{nsq}::{s}");')
    h.append("}\n")
    h.append(f"}}  // namespace {nsq}")
    write_if_changed(out_hpp, "\n".join(h) + "\n")

    c = []
    c.append("// Generated by idl/gen_json.py; do not edit.")
    c.append(f'#include "{out_hpp.split("/")[-1]}"\n#include <pbi_idl/json_support.hpp>\n')
    c.append(f"namespace {nsq} {{\nusing namespace ::pbi::json_support;\n")
    for e, values in enums.items():
        c.append(f"nlohmann::ordered_json to_json(const {e}& v)\n{{\n    switch (v) {{")
        for v in values:
            c.append(f'    case {v}: return "{v}";')
        c.append("    }\n    return static_cast<int64_t>(v);\n}\n")
        c.append(f"void from_json(const nlohmann::ordered_json& j, {e}& v, const std::string& path)\n{{")
        c.append("    static const std::pair<const char*, " + e + "> names[] = {" +
                 ", ".join(f'{{"{v}", {v}}}' for v in values) + "};")
        c.append("    v = enum_from_json(j, path, names);\n}\n")
    for s, fields in structs:
        c.append(f"nlohmann::ordered_json to_json(const {s}& v)\n{{\n    nlohmann::ordered_json j = nlohmann::ordered_json::object();")
        for f in fields:
            if f["array"]:
                c.append(f'    j["{f["name"]}"] = seq_to_json(v.{f["name"]}(), [](const auto& e) '
                         f'{{ return {to_expr(f["type"], "e")}; }});')
            else:
                c.append(f'    j["{f["name"]}"] = {to_expr(f["type"], "v." + f["name"] + "()")};')
        c.append("    return j;\n}\n")
        c.append(f"void from_json(const nlohmann::ordered_json& j, {s}& v, const std::string& path)\n{{")
        names = ", ".join(f'"{f["name"]}"' for f in fields)
        c.append(f"    static const char* const fields[] = {{{names}}};")
        c.append(f'    require_object(j, path, "{s}", fields);')
        for f in fields:
            fp = f'join(path, "{f["name"]}")'
            c.append(f'    if (auto it = j.find("{f["name"]}"); it != j.end()) {{')
            if f["array"]:
                inner = from_stmt(f["type"], "x", "e", "p")
                c.append(f'        array_from_json(*it, v.{f["name"]}(), {fp}, [](const nlohmann::ordered_json& x, '
                         f'auto& e, const std::string& p) {{ {inner} }});')
            else:
                c.append("        " + from_stmt(f["type"], "*it", f'v.{f["name"]}()', fp))
            c.append("    }")
        c.append("}\n")
    def fill_stmt(t, dst, k):
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            inner = fill_stmt(t[1], "e", k)
            return (f"{dst}.resize(2); for (std::size_t i = 0; i < {dst}.size(); ++i) "
                    f"{{ auto& e = {dst}[i]; const uint32_t s = seed + static_cast<uint32_t>(i) + 1; "
                    f"{inner.replace('seed', 's')} }}")
        name = t[1]
        if name in enums:
            n = len(enums[name])
            return f"{dst} = static_cast<{name}>((seed + {k}) % {n} == 0 ? 1 % {n} : (seed + {k}) % {n});"
        if name == "string":
            return f'{dst} = "v" + std::to_string(seed) + "-{k}";'
        if name == "boolean":
            return f"{dst} = true;"
        if name in ("double", "float"):
            return f"{dst} = static_cast<{CPP_TYPES[name]}>(seed) + {k}.25;"
        if name in CPP_TYPES:
            return f"{dst} = static_cast<{CPP_TYPES[name]}>(seed + {k} + 1);"
        return f"fill_example({dst}, seed + {k});"

    for s_name, fields in structs:
        c.append(f"void fill_example({s_name}& v, uint32_t seed)\n{{")
        for k, f in enumerate(fields):
            if f["array"]:
                inner = fill_stmt(f["type"], "e", k)
                c.append(f"    for (std::size_t i = 0; i < v.{f['name']}().size(); ++i) {{ auto& e = v.{f['name']}()[i]; "
                         f"const uint32_t s = seed + static_cast<uint32_t>(i); {inner.replace('seed', 's')} }}")
            else:
                c.append("    " + fill_stmt(f["type"], f"v.{f['name']}()", k))
        c.append("}\n")
    def time_stmt(t, dst):
        # Statement mapping `dst` (a TimeNs, a struct, or a sequence of them); "" if none.
        if t[0] == "name" and t[1] == "TimeNs":
            return f"{dst} = f({dst});"
        t = resolve(t, typedefs)
        if t[0] == "sequence":
            inner = time_stmt(t[1], "e")
            return f"for (auto& e : {dst}) {{ {inner} }}" if inner else ""
        if t[1] in struct_names:
            return f"map_times({dst}, f);"
        return ""

    for s_name, fields in structs:
        body = []
        for f in fields:
            if f["array"]:
                inner = time_stmt(f["type"], "e")
                if inner:
                    body.append(f"    for (auto& e : v.{f['name']}()) {{ {inner} }}")
            else:
                stmt = time_stmt(f["type"], f"v.{f['name']}()")
                if stmt:
                    body.append("    " + stmt.replace(f"v.{f['name']}() = f(v.{f['name']}());",
                                                     f"v.{f['name']}(f(v.{f['name']}()));"))
        unused = "" if body else " [[maybe_unused]]"
        c.append(f"void map_times([[maybe_unused]] {s_name}& v,{unused} const std::function<int64_t(int64_t)>& f)\n{{")
        c.extend(body)
        c.append("}\n")
    c.append(f"}}  // namespace {nsq}")
    write_if_changed(out_cpp, "\n".join(c) + "\n")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 7):
        sys.exit(__doc__)
    try:
        emit(*sys.argv[1:])
    except (SyntaxError, KeyError, IndexError) as err:
        sys.exit(f"gen_json.py: {sys.argv[1]}: {err}")
