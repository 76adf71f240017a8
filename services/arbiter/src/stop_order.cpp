#include "arbiter_service/stop_order.hpp"

#include <algorithm>

#include "arbiter_service/overload.hpp"

namespace pbi::arbiter_service {

bool StopOrder::arrive(const msg::TaskRequest& r, uint64_t seq)
{
    const bool drops_all = drops_every_task(r);
    if (is_execute(r) && !drops_all && overtaken(r, seq)) {
        return false;
    }
    if (drops_all) {
        stopped(r, seq);
    }
    return true;
}

void StopOrder::stopped(const msg::TaskRequest& r, uint64_t seq)
{
    auto& s = newest_[r.robot_id()];
    s = std::max(s, seq);
}

bool StopOrder::overtaken(const msg::TaskRequest& r, uint64_t seq) const
{
    const auto it = newest_.find(r.robot_id());
    return it != newest_.end() && seq < it->second;
}

}  // namespace pbi::arbiter_service
