// Every PBI topic with its type erased, for verbs that treat all topics alike.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "bus/bus.hpp"

namespace pbi::cli {

struct TopicEntry {
    std::string name;
    bus::Intent intent;
    const bus::TypeOps* ops;
    nlohmann::ordered_json (*to_json)(const void* sample);
    // Fills `sample` from JSON; throws json_support::FieldError naming the bad field.
    void (*from_json)(const nlohmann::ordered_json& j, void* sample);
};

const std::vector<TopicEntry>& topic_table();
// nullptr when `name` is not a PBI topic.
const TopicEntry* find_topic(std::string_view name);
// "pbi/glove, pbi/audio, ..." for error messages.
std::string topic_names();

}  // namespace pbi::cli
