#include "service_rig.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>

#include <gtest/gtest.h>

#include "service_command.hpp"

namespace pbi::testing {

ServiceRig::ServiceRig(const std::string& name) : name_(name), dir_(name)
{
    const std::string partition = unique_partition();
    env_ = {partition};
    ::setenv("PBI_PARTITION", partition.substr(partition.find('=') + 1).c_str(), 1);
}

ServiceRig::~ServiceRig()
{
    stop_all();
    logs_.clear();  // readers and writers before their participant
    publishers_.clear();
    participant_.reset();
}

std::string ServiceRig::write(const std::string& name, const std::string& text) const { return dir_.write(name, text); }

std::string ServiceRig::deploy(const std::string& relative) { return std::string(PBI_SOURCE_DIR) + "/deploy/" + relative; }

Process& ServiceRig::start(const std::string& program, const std::vector<std::string>& args)
{
    services_.push_back({program, std::make_unique<Process>(service_command(program, args), env_)});
    return *services_.back().process;
}

Process& ServiceRig::start_logged(const std::string& program, const std::vector<std::string>& args)
{
    services_.push_back({program, std::make_unique<Process>(logged_command(program, args), env_)});
    return *services_.back().process;
}

void ServiceRig::stop_all()
{
    for (auto it = services_.rbegin(); it != services_.rend(); ++it) {
        it->process->signal(SIGTERM);
        EXPECT_EQ(it->process->wait(std::chrono::seconds(10)), std::optional<int>(0))
            << it->program << " did not exit 0 within 10 s of SIGTERM";
    }
    services_.clear();
}

bus::Participant& ServiceRig::bus()
{
    if (!participant_) {
        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env(name_ + "-test"));
    }
    return *participant_;
}

}  // namespace pbi::testing
