#include "robot/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

namespace pbi::robot {

CostMap::CostMap(const ProbabilityGrid& map, const PlannerParams& params)
    : grid_(map), lethal_(static_cast<std::size_t>(map.spec().width) * map.spec().height, 0),
      penalty_(lethal_.size(), 0.0f)
{
    const GridSpec& s = map.spec();
    const double lethal_r = params.robot_radius + params.margin;
    const double reach = lethal_r + params.clearance;
    const int k = static_cast<int>(std::ceil(reach / s.resolution));
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            if (map.probability(Cell{i, j}) <= params.occupied_threshold) {
                continue;
            }
            for (int dj = -k; dj <= k; ++dj) {
                for (int di = -k; di <= k; ++di) {
                    const Cell c{i + di, j + dj};
                    if (!map.inside(c)) {
                        continue;
                    }
                    const double d = std::hypot(di, dj) * s.resolution;
                    const std::size_t n = map.index(c);
                    if (d < lethal_r) {
                        lethal_[n] = 1;
                    } else if (d < reach) {
                        const float p = static_cast<float>(params.clearance_weight * (1 - (d - lethal_r) / params.clearance));
                        penalty_[n] = std::max(penalty_[n], p);
                    }
                }
            }
        }
    }
}

bool CostMap::line_free(Vec2 a, Vec2 b) const
{
    const double len = distance(a, b);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (grid_.spec().resolution * 0.5))));
    for (int s = 0; s <= steps; ++s) {
        if (lethal(a + (b - a) * (static_cast<double>(s) / steps))) {
            return false;
        }
    }
    return true;
}

Expected<std::vector<Vec2>> plan_path(const ProbabilityGrid& map, Vec2 start, Vec2 goal, const PlannerParams& params)
{
    const GridSpec& s = map.spec();
    if (!map.inside(goal)) {
        return Error{"goal " + to_text(goal) + " is outside the robot's map"};
    }
    if (!map.inside(start)) {
        return Error{"the robot's believed position " + to_text(start) + " is outside its map"};
    }
    const CostMap cost(map, params);
    if (cost.lethal(goal)) {
        return Error{"goal " + to_text(goal) + " is inside or within the robot's radius of an obstacle it has found"};
    }
    Cell from = map.cell(start);
    const Cell to = map.cell(goal);
    std::vector<Vec2> prefix;
    if (cost.lethal(from)) {
        // After a bump the robot's centre may sit in the grown obstacle: leave it by the
        // nearest free cell.
        const int k = static_cast<int>(std::ceil(params.start_escape / s.resolution));
        double best = std::numeric_limits<double>::infinity();
        Cell found = from;
        for (int dj = -k; dj <= k; ++dj) {
            for (int di = -k; di <= k; ++di) {
                const Cell c{from.i + di, from.j + dj};
                const double d = std::hypot(di, dj);
                if (d < best && map.inside(c) && !cost.lethal(c)) {
                    best = d;
                    found = c;
                }
            }
        }
        if (found == from) {
            return Error{"the robot at " + to_text(start) + " is boxed in by obstacles it has found"};
        }
        from = found;
        prefix.push_back(map.center(from));
    }
    const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
    std::vector<float> g(n, std::numeric_limits<float>::infinity());
    std::vector<int32_t> parent(n, -1);
    std::vector<uint8_t> closed(n, 0);
    using Item = std::pair<float, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    auto h = [&](Cell c) {
        const double dx = std::abs(c.i - to.i), dy = std::abs(c.j - to.j);
        return static_cast<float>(std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
    };
    const int32_t start_idx = static_cast<int32_t>(map.index(from));
    const int32_t goal_idx = static_cast<int32_t>(map.index(to));
    g[start_idx] = 0;
    open.push({h(from), start_idx});
    static const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1};
    static const int dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    bool reached = false;
    while (!open.empty()) {
        const auto [f, idx] = open.top();
        open.pop();
        if (closed[idx]) {
            continue;
        }
        closed[idx] = 1;
        if (idx == goal_idx) {
            reached = true;
            break;
        }
        const Cell c{idx % s.width, idx / s.width};
        for (int k = 0; k < 8; ++k) {
            const Cell nb{c.i + di[k], c.j + dj[k]};
            if (cost.lethal(nb)) {
                continue;
            }
            if (k >= 4 && (cost.lethal(Cell{c.i + di[k], c.j}) || cost.lethal(Cell{c.i, c.j + dj[k]}))) {
                continue;  // no corner cutting
            }
            const int32_t ni = static_cast<int32_t>(map.index(nb));
            const float step = (k < 4 ? 1.0f : static_cast<float>(std::sqrt(2.0))) * (1.0f + static_cast<float>(cost.penalty(nb)));
            if (g[idx] + step < g[ni]) {
                g[ni] = g[idx] + step;
                parent[ni] = idx;
                open.push({g[ni] + h(nb), ni});
            }
        }
    }
    if (!reached) {
        return Error{"no path from " + to_text(start) + " to " + to_text(goal) + ": the obstacles found so far wall it in"};
    }
    std::vector<Vec2> cells;
    for (int32_t idx = goal_idx; idx != -1; idx = parent[idx]) {
        cells.push_back(map.center(Cell{idx % s.width, idx / s.width}));
    }
    std::reverse(cells.begin(), cells.end());
    cells.back() = goal;
    // Line-of-sight shortening, from the start.
    std::vector<Vec2> path = prefix;
    Vec2 anchor = prefix.empty() ? start : prefix.back();
    std::size_t i = 0;
    while (i + 1 < cells.size()) {
        std::size_t j = cells.size() - 1;
        while (j > i + 1 && !cost.line_free(anchor, cells[j])) {
            --j;
        }
        path.push_back(cells[j]);
        anchor = cells[j];
        i = j;
    }
    if (path.empty() || !(path.back() == goal)) {
        path.push_back(goal);
    }
    return path;
}

}  // namespace pbi::robot
