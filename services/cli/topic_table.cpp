#include "topic_table.hpp"

#include <pbi_idl/pbi_reflect.hpp>

namespace pbi::cli {

const std::vector<TopicEntry>& topic_table()
{
    static const std::vector<TopicEntry> table = [] {
        std::vector<TopicEntry> t;
        bus::for_each_topic([&]<class T>(const bus::Topic<T>& topic) {
            t.push_back(TopicEntry{
                topic.name,
                topic.intent,
                &bus::type_ops<T>(),
                [](const void* s) { return msg::to_json(*static_cast<const T*>(s)); },
                [](const nlohmann::ordered_json& j, void* s) { msg::from_json(j, *static_cast<T*>(s), ""); },
            });
        });
        return t;
    }();
    return table;
}

const TopicEntry* find_topic(std::string_view name)
{
    for (const auto& e : topic_table()) {
        if (e.name == name) {
            return &e;
        }
    }
    return nullptr;
}

std::string topic_names()
{
    std::string all;
    for (const auto& e : topic_table()) {
        all += (all.empty() ? "" : ", ") + e.name;
    }
    return all;
}

}  // namespace pbi::cli
