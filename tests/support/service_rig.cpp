#include "service_rig.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

namespace pbi::testing {

namespace fs = std::filesystem;

ServiceRig::ServiceRig(const std::string& name) : name_(name)
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("pbi-" + name + "-" + std::to_string(::getpid()) + "-" + (info != nullptr ? info->name() : "rig"));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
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
    std::error_code ec;
    fs::remove_all(dir_, ec);
}

std::string ServiceRig::write(const std::string& name, const std::string& text) const
{
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
}

std::string ServiceRig::deploy(const std::string& relative) { return std::string(PBI_SOURCE_DIR) + "/deploy/" + relative; }

Process& ServiceRig::start(const std::string& program, std::vector<std::string> args)
{
    args.insert(args.begin(), bin_dir() + "/" + program);
    services_.push_back({program, std::make_unique<Process>(std::move(args), env_)});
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
