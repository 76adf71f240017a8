#include "backend.hpp"

namespace pbi::bus {

Participant::Participant(const BusConfig& config) : config_(config)
{
    config_.validate();
    core_ = detail::make_core(config_);
}

Participant::~Participant() = default;

std::unique_ptr<detail::Writer> Participant::writer(const char* topic, Intent intent, const TypeOps& ops)
{
    return detail::make_writer(core_, topic, intent, ops);
}

std::unique_ptr<detail::Reader> Participant::reader(const char* topic, Intent intent, const TypeOps& ops,
                                                    detail::SampleHandler handler)
{
    return detail::make_reader(core_, topic, intent, ops, std::move(handler));
}

std::vector<EndpointInfo> Participant::endpoints() const { return detail::endpoints(*core_); }

bool Participant::wait_for_endpoints(const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                                     Timeout timeout) const
{
    return detail::wait_for_endpoints(*core_, pred, timeout);
}

const char* Participant::vendor() { return detail::vendor_name(); }

std::string Participant::guid() const { return detail::participant_guid(*core_); }

}  // namespace pbi::bus
