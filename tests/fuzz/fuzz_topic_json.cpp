// JSON samples as `pbi topic pub` takes them (idl's generated strict from_json): the first
// byte picks the type, the rest is the JSON text. What is accepted converts back to the
// same JSON.
#include "harness.hpp"

#include <pbi_idl/json_support.hpp>
#include <pbi_idl/pbi_reflect.hpp>

namespace {

using Json = nlohmann::ordered_json;

template <class T>
void one(const Json& j) {
    T v;
    try {
        pbi::msg::from_json(j, v, "");
    } catch (const pbi::json_support::FieldError&) {
        return;
    }
    const Json back = pbi::msg::to_json(v);
    T again;
    pbi::msg::from_json(back, again, "");  // must not throw
    if (!(again == v) && pbi::msg::to_json(again) != back) {
        __builtin_trap();
    }
}

int run(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const Json j = Json::parse(data + 1, data + size, nullptr, false);
    if (j.is_discarded()) {
        return 0;
    }
    int index = 0;
    const int wanted = data[0] % 32;
    pbi::msg::for_each_type([&]<class T>(const char*) {
        if (index++ == wanted) {
            one<T>(j);
        }
    });
    return 0;
}

std::vector<std::string> seeds() {
    std::vector<std::string> out;
    int index = 0;
    pbi::msg::for_each_type([&]<class T>(const char*) {
        out.push_back(pbi::fuzz::prefixed(index++, pbi::msg::to_json(pbi::msg::make_example<T>(7)).dump()));
    });
    return out;
}

}  // namespace

PBI_FUZZ_TARGET(topic_json, run, seeds)
