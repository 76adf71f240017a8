#include "foxglove/offers.hpp"

#include "foxglove/scene.hpp"
#include "record/bus_bridge.hpp"
#include "record/schema.hpp"

namespace pbi::foxglove {

std::vector<Offer> offers_for(const std::set<std::string>& topics)
{
    std::vector<Offer> out;
    for (const auto& t : record::bus_topics()) {
        if (topics.count(t.name) == 0) continue;
        Offer o;
        o.channel = {0, t.name, std::string(record::kMessageEncoding), t.ops->type_name, std::string(record::pbi_idl_text()),
                     std::string(record::kSchemaEncoding)};
        o.latest_per_key = t.intent == bus::Intent::kState || t.intent == bus::Intent::kSensorStream;
        o.cached = t.intent == bus::Intent::kState;
        o.sources = {t.name};
        out.push_back(std::move(o));
    }
    for (const auto& d : derived_channels()) {
        bool any = false;
        for (const char* s : d.sources) any = any || topics.count(s) != 0;
        if (!any) continue;
        Offer o;
        o.channel = {0, d.topic, "json", d.schema_name, std::string(json_schema(d.schema_name)), "jsonschema"};
        o.latest_per_key = true;
        o.cached = d.cached;
        o.sources.assign(d.sources.begin(), d.sources.end());
        out.push_back(std::move(o));
    }
    return out;
}

}  // namespace pbi::foxglove
