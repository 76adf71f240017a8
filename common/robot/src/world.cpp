#include "robot/world.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace pbi::robot {

bool World::collides(Vec2 c, double r) const
{
    return clearance(c) < r;
}

double World::clearance(Vec2 c) const
{
    double d = std::min({c.x - room.min.x, room.max.x - c.x, c.y - room.min.y, room.max.y - c.y});
    auto consider = [&](const Box& b) {
        if (b.contains(c)) {
            d = std::min(d, -std::min({c.x - b.min.x, b.max.x - c.x, c.y - b.min.y, b.max.y - c.y}));
        } else {
            d = std::min(d, b.distance_to(c));
        }
    };
    for (const Box& b : obstacles) consider(b);
    for (const auto& [id, b] : placed) consider(b);
    return d;
}

namespace {

std::string fmt(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

// Pellets along each edge of each box, `offset` outside it, evenly spaced.
void pellets_around(World& w, double grams, double offset)
{
    const int per_edge = static_cast<int>(std::lround(grams / (kPelletMassKg * 1000)));
    for (const Box& b : w.obstacles) {
        const Box o{{b.min.x - offset, b.min.y - offset}, {b.max.x + offset, b.max.y + offset}};
        const Vec2 corners[4] = {o.min, {o.max.x, o.min.y}, o.max, {o.min.x, o.max.y}};
        for (int e = 0; e < 4; ++e) {
            const Vec2 a = corners[e], z = corners[(e + 1) % 4];
            for (int i = 0; i < per_edge; ++i) {
                const Vec2 p = a + (z - a) * ((i + 0.5) / per_edge);
                if (!w.occupied(p)) {
                    w.pellets.push_back(p);
                }
            }
        }
    }
}

}  // namespace

Expected<World> parse_world(const std::string& text, const std::string& source)
{
    World w;
    w.source = source;
    bool have_room = false;
    struct Deferred {
        int line;
        double grams, offset;
    };
    std::vector<Deferred> around;
    std::vector<std::pair<int, Vec2>> pellets;
    std::vector<int> box_lines;
    std::istringstream in(text);
    std::string raw;
    int line_no = 0;
    auto fail = [&](const std::string& what) { return Error{source + ":" + std::to_string(line_no) + ": " + what}; };
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string line = raw.substr(0, raw.find('#'));
        std::istringstream words(line);
        std::string keyword;
        if (!(words >> keyword)) {
            continue;
        }
        std::vector<double> nums;
        std::string tok;
        while (words >> tok) {
            char* end = nullptr;
            const double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0' || !std::isfinite(v)) {
                return fail("'" + keyword + "': expected a finite number, got \"" + tok + "\"");
            }
            nums.push_back(v);
        }
        auto need = [&](std::size_t n, const char* form) -> std::optional<Error> {
            if (nums.size() != n) {
                return fail("'" + keyword + "' takes " + std::to_string(n) + " numbers (" + form + "), got " +
                            std::to_string(nums.size()));
            }
            return std::nullopt;
        };
        if (keyword == "room" || keyword == "box") {
            if (auto e = need(4, "XMIN YMIN XMAX YMAX")) {
                return *e;
            }
            const Box b{{nums[0], nums[1]}, {nums[2], nums[3]}};
            if (!(b.min.x < b.max.x && b.min.y < b.max.y)) {
                return fail("'" + keyword + "': XMIN < XMAX and YMIN < YMAX needed, got " + fmt(nums[0]) + " " +
                            fmt(nums[1]) + " " + fmt(nums[2]) + " " + fmt(nums[3]));
            }
            if (keyword == "room") {
                if (have_room) {
                    return fail("a second 'room': a world has exactly one");
                }
                if (!b.contains({0, 0})) {
                    return fail("'room' must contain home (0, 0), the world origin");
                }
                w.room = b;
                have_room = true;
            } else {
                w.obstacles.push_back(b);
                box_lines.push_back(line_no);
            }
        } else if (keyword == "pellet") {
            if (auto e = need(2, "X Y")) {
                return *e;
            }
            pellets.emplace_back(line_no, Vec2{nums[0], nums[1]});
        } else if (keyword == "pellets_around_boxes") {
            if (auto e = need(2, "GRAMS OFFSET")) {
                return *e;
            }
            if (nums[0] < 0 || nums[1] < 0) {
                return fail("'pellets_around_boxes': GRAMS and OFFSET must be >= 0, got " + fmt(nums[0]) + " " +
                            fmt(nums[1]));
            }
            if (nums[0] > 1000) {  // 5000 pellets per edge; more only makes the simulation slow
                return fail("'pellets_around_boxes': GRAMS must be at most 1000 per edge, got " + fmt(nums[0]));
            }
            around.push_back({line_no, nums[0], nums[1]});
        } else {
            return fail("unknown keyword '" + keyword + "'; expected room, box, pellet or pellets_around_boxes");
        }
    }
    if (!have_room) {
        return Error{source + ": no 'room XMIN YMIN XMAX YMAX' line; a world needs one"};
    }
    for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
        const Box& b = w.obstacles[i];
        line_no = box_lines[i];
        if (!w.room.contains(b.min) || !w.room.contains(b.max)) {
            return fail("'box' lies (partly) outside the room");
        }
        if (b.contains({0, 0})) {
            return fail("'box' covers home (0, 0), where the robot starts and docks");
        }
    }
    for (const auto& [ln, p] : pellets) {
        line_no = ln;
        if (w.occupied(p)) {
            return fail("'pellet' at (" + fmt(p.x) + ", " + fmt(p.y) + ") is inside an obstacle or outside the room");
        }
        w.pellets.push_back(p);
    }
    // At most 100000 pellets placed around boxes in all (each costs a collision check
    // against every box): more is a typo, and would make the parse take minutes.
    double planned = 0;
    for (const auto& a : around) {
        planned += std::round(a.grams / (kPelletMassKg * 1000)) * 4 * static_cast<double>(w.obstacles.size());
        if (planned > 100000) {
            line_no = a.line;
            return fail("'pellets_around_boxes': more than 100000 pellets around the " +
                        std::to_string(w.obstacles.size()) + " boxes");
        }
    }
    for (const auto& a : around) {
        pellets_around(w, a.grams, a.offset);
    }
    return w;
}

Expected<World> load_world(const std::string& path)
{
    std::ifstream f(path);
    if (!f) {
        return Error{path + ": cannot read the world file"};
    }
    std::ostringstream text;
    text << f.rdbuf();
    return parse_world(text.str(), path);
}

World random_world(uint64_t seed, const RandomWorldOptions& o)
{
    std::mt19937_64 rng(seed);
    World w;
    w.source = "random_world(" + std::to_string(seed) + ")";
    w.room = {{-0.5, -o.height / 2}, {o.width - 0.5, o.height / 2}};
    std::uniform_real_distribution<double> side(0.3, 0.9);
    std::uniform_real_distribution<double> ux(w.room.min.x, w.room.max.x);
    std::uniform_real_distribution<double> uy(w.room.min.y, w.room.max.y);
    for (int tries = 0; static_cast<int>(w.obstacles.size()) < o.boxes && tries < 10000; ++tries) {
        const double sx = side(rng), sy = side(rng);
        const Vec2 c{ux(rng), uy(rng)};
        const Box b{{c.x - sx / 2, c.y - sy / 2}, {c.x + sx / 2, c.y + sy / 2}};
        const Box grown{{b.min.x - o.gap, b.min.y - o.gap}, {b.max.x + o.gap, b.max.y + o.gap}};
        bool ok = w.room.contains(grown.min) && w.room.contains(grown.max) && !grown.contains({0, 0});
        for (const Box& other : w.obstacles) {
            ok = ok && (grown.max.x < other.min.x || grown.min.x > other.max.x || grown.max.y < other.min.y ||
                        grown.min.y > other.max.y);
        }
        if (ok) {
            w.obstacles.push_back(b);
        }
    }
    return w;
}

}  // namespace pbi::robot
