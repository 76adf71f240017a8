#include "robot/grid_map.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::robot {

ProbabilityGrid::ProbabilityGrid(GridSpec spec)
    : spec_(spec), log_odds_(static_cast<std::size_t>(std::max(0, spec.width)) * std::max(0, spec.height), 0.0f)
{
}

Cell ProbabilityGrid::cell(Vec2 p) const
{
    return {static_cast<int>(std::floor((p.x - spec_.origin.x) / spec_.resolution)),
            static_cast<int>(std::floor((p.y - spec_.origin.y) / spec_.resolution))};
}

Vec2 ProbabilityGrid::center(Cell c) const
{
    return {spec_.origin.x + (c.i + 0.5) * spec_.resolution, spec_.origin.y + (c.j + 0.5) * spec_.resolution};
}

double ProbabilityGrid::probability(Cell c) const
{
    if (!inside(c)) {
        return 0.5;
    }
    return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds_[index(c)])));
}

void ProbabilityGrid::observe_free(Vec2 c, double r)
{
    const Cell lo = cell({c.x - r, c.y - r}), hi = cell({c.x + r, c.y + r});
    bool changed = false;
    for (int j = std::max(0, lo.j); j <= std::min(spec_.height - 1, hi.j); ++j) {
        for (int i = std::max(0, lo.i); i <= std::min(spec_.width - 1, hi.i); ++i) {
            if (distance(center({i, j}), c) <= r) {
                float& l = log_odds_[index({i, j})];
                const float n = std::max(-kClamp, l + kFree);
                changed = changed || n != l;
                l = n;
            }
        }
    }
    revision_ += changed ? 1 : 0;
}

void ProbabilityGrid::observe_occupied(Vec2 p)
{
    const Cell c = cell(p);
    if (!inside(c)) {
        return;
    }
    float& l = log_odds_[index(c)];
    // A bump is strong evidence: it outweighs any number of earlier free passes.
    l = std::min(kClamp, std::max(l, 0.0f) + kOccupied);
    ++revision_;
}

std::vector<float> ProbabilityGrid::probabilities() const
{
    std::vector<float> out(log_odds_.size());
    std::transform(log_odds_.begin(), log_odds_.end(), out.begin(),
                   [](float l) { return static_cast<float>(1.0 / (1.0 + std::exp(-static_cast<double>(l)))); });
    return out;
}

}  // namespace pbi::robot
