// The QoS table of services/robot/README.md ("A client in another language") against the
// code, so that a client written from the README alone meets PBI's readers and writers:
// every topic of topics.hpp with its DDS type name, the IDL's @key and qos_for(intent).
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <type_traits>

#include <gtest/gtest.h>

#include <pbi_idl/pbi_reflect.hpp>

#include "bus/topics.hpp"

namespace pbi::bus {
namespace {

std::string read(const char* path)
{
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The @key field of the IDL struct a type name ends in, "—" when it has none.
std::string idl_key(const std::string& idl, const std::string& type_name)
{
    const std::string name = type_name.substr(type_name.rfind(':') + 1);
    const auto at = idl.find("struct " + name + " {");
    if (at == std::string::npos) {
        return "(no struct " + name + " in the IDL)";
    }
    const std::string body = idl.substr(at, idl.find("\n};", at) - at);
    std::smatch m;
    return std::regex_search(body, m, std::regex(R"(@key\s+\w+\s+(\w+);)")) ? m[1].str() : "—";
}

TEST(RobotReadme, QosTableIsTheCode)
{
    const std::string readme = read(PBI_ROBOT_README);
    const auto from = readme.find("## A client in another language");
    ASSERT_NE(from, std::string::npos) << PBI_ROBOT_README << ": no section \"A client in another language\"";
    const std::string section = readme.substr(from, readme.find("\n## ", from + 1) - from);
    std::map<std::string, std::string> rows;  // topic -> its row
    std::istringstream lines(section);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("| `", 0) == 0) {
            rows[line.substr(3, line.find('`', 3) - 3)] = line;
        }
    }
    const std::string idl = read(PBI_IDL_FILE);
    std::size_t topics = 0;
    for_each_topic([&](const auto& topic) {
        using T = typename std::decay_t<decltype(topic)>::Type;
        const Qos q = qos_for(topic.intent);
        const std::string row = std::string("| `") + topic.name + "` | `" + msg::TypeName<T>::value + "` | " +
                                idl_key(idl, msg::TypeName<T>::value) + " | " + (q.reliable ? "reliable" : "best effort") +
                                " | " + (q.transient_local ? "transient local" : "volatile") + " | " +
                                (q.keep_all ? "keep all" : "keep last " + std::to_string(q.depth)) + " |";
        EXPECT_EQ(rows[topic.name], row) << PBI_ROBOT_README;
        ++topics;
    });
    EXPECT_EQ(rows.size(), topics) << PBI_ROBOT_README << " lists a topic topics.hpp does not have";
    const Qos command = qos_for(Intent::kCommand);
    EXPECT_NE(section.find("holds at most " + std::to_string(command.reader_backlog) + " unread"), std::string::npos);
    EXPECT_NE(section.find("heartbeat every " + std::to_string(kHeartbeatPeriodMs) + " ms"), std::string::npos);
}

}  // namespace
}  // namespace pbi::bus
