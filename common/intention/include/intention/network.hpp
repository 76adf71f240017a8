// lambda_net and its recognizer (thesis 6.1.1 Figure 15, 6.2 Figure 16).
//
// The network joins the program models at one shared garbage state s00 (state 0). From
// s00 there are P + 1 arcs, its self-loop and one into each program's start state. In the
// thesis's form (Garbage::kThesis) all have a = 1 / (P + 1), so staying in s00 costs
// ln(P + 1) a step and the garbage state weakens as the library grows. The default
// (Garbage::kFixedMass) gives "some program starts now" a fixed mass alpha, split among
// the programs: a_00 = 1 - alpha, a_0p = alpha / P (the intention README derives why the
// false-alarm rate then stays flat in P). Figure 16 scores every one of them with the same value psi_mn:
// equation 14's psi of the arc (m, n) -- among all arcs not leaving s00 -- whose mean is
// nearest to o_t in the Mahalanobis distance of equation 15 (Figure 20). Inside a program
// the trained b_ij applies. So an observation within about 3 sigma of some arc can beat
// the garbage state; anything else leaves s00 the most likely state.
//
// step() is Figure 16 as written: token passing in the linear domain; a token that is
// positive but whose product underflows -- falls below epsilon, so that no subnormal
// number is ever computed -- becomes epsilon; one token per state
// (the best); all tokens normalised to sum 1 after every observation; the best state
// reported. Tokens of states never reached stay exactly 0. s00 passes the same value to
// itself and to every start state, so in the thesis's form they tie while garbage wins; the
// tie goes to s00 (the lowest index).
//
// The network copies what it needs from the models at construction (they may be
// destroyed afterwards). Not thread-safe; one step is O(number of states).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "intention/model.hpp"

namespace pbi::intention {

enum class Garbage {
    kThesis,     // every arc out of s00 a = 1 / (P + 1) (Figure 15)
    kFixedMass,  // a_00 = 1 - alpha, each a_0p = alpha / P
};

struct NetworkOptions {
    double epsilon = 1e-300;  // a token that underflows to 0 takes this value
    Garbage garbage = Garbage::kFixedMass;
    double alpha = 0.02;      // kFixedMass: prior per 5 Hz step that some program starts
};

class Network {
public:
    Network() : Network(std::vector<const ProgramModel*>{}) {}
    explicit Network(const std::vector<const ProgramModel*>& models, NetworkOptions options = {});

    std::size_t state_count() const { return program_of_.size(); }
    std::size_t program_count() const { return names_.size(); }
    // "s00" for the garbage state, then "<program>/<k>" with k the state's index in its
    // program (0 start, 1..N the primitives, N + 1 end), in network order.
    const std::vector<std::string>& labels() const { return labels_; }
    // -1 for s00, else the index of the state's program (program_name).
    int program_of(std::size_t state) const { return program_of_[state]; }
    uint32_t index_in_program(std::size_t state) const { return index_[state]; }
    const std::string& program_name(std::size_t program) const { return names_[program]; }
    std::size_t program_offset(std::size_t program) const { return offset_[program]; }
    std::size_t program_states(std::size_t program) const { return count_[program]; }

    // All tokens 0, s00's 1.
    void reset();
    // One observation (t is not used).
    void step(const Observation& o);
    // delta_t(i) after the last step, normalised (sum 1).
    const std::vector<double>& tokens() const { return tokens_; }
    // ln delta_t(i) (-inf for 0): the next step starts from them, and the trellis shows them.
    const std::vector<double>& log_tokens() const { return log_tokens_; }
    std::size_t best() const { return best_; }
    // ln of the largest a_ij b_ij(o) over the arcs inside the programs: what the best
    // program path could gain on o (-inf in an empty network). The Monitor calibrates the
    // garbage level on it.
    double max_log_arc(const Observation& o) const;
    // The garbage state's emission: psi of the nearest arc (Figure 16, nullopt) or a fixed
    // level exp(log_level) (the Monitor calibrates it over the programs' area, monitor.hpp).
    void set_garbage_level(std::optional<double> log_level);
    std::optional<double> garbage_level() const { return log_level_; }
    // The psi_mn chosen for the arcs out of s00 at the last step, and its arc's
    // Mahalanobis distance.
    double garbage_psi() const { return garbage_psi_; }
    double nearest_distance() const { return nearest_r_; }
    uint64_t steps() const { return steps_; }

private:
    // One arc, laid out for the step loop. log_scale = ln a + ln N's normaliser + ln of
    // the heading density's constant factor; the heading terms by kind: kNarrow
    // (sigma^2 <= 1: k = 0 and the nearer k = +-1, the rest below 1e-17 relative),
    // kMedium (1 < sigma^2 <= pi: also the other k = +-1 and the nearer k = +-2),
    // kFourier (sigma^2 > pi: p = 1..3 with h1..h3 = rho^(p^2)).
    // kCone: a Goto's GoalCone (model.hpp), cones_[cone]; log_scale = ln a - ln sqrt(2 pi)
    // (the across sigma, the bearing's spread and psi depend on the pose).
    enum Kind : uint8_t { kNarrow, kMedium, kFourier, kCone };
    struct FlatArc {
        double mx, my, i00, i01, i11;
        double log_scale;
        double psi;
        double mu;
        double h1, h2, h3;  // kNarrow / kMedium: h1 = 1 / (2 sigma^2)
        Kind kind;
        uint32_t cone;
    };
    struct FlatCone {
        GoalCone cone;
        double log_heading_max;  // ln of the heading factor's largest value
    };
    FlatArc flatten(const Arc& a);
    // token * a_ij * b_ij(o) for an arc, given ln(token), o's squared Mahalanobis
    // distance r2 to it and its heading theta in (-pi, pi]; 0 when it is surely below
    // exp(log_floor).
    static double arc_value(const FlatArc& a, double r2, double theta, double log_token, double log_floor);
    // The same for a kCone arc, given its r2 (beyond the ends and across).
    double cone_value(const FlatArc& a, const Observation& o, double r2, double log_token, double log_floor) const;
    // o's squared distance to an arc (equation 15; for a cone along and across).
    double distance2(const FlatArc& a, const Observation& o) const
    {
        if (a.kind == kCone) {
            return cones_[a.cone].cone.mahalanobis2(o.x, o.y);
        }
        const double dx = o.x - a.mx, dy = o.y - a.my;
        return a.i00 * dx * dx + 2 * a.i01 * dx * dy + a.i11 * dy * dy;
    }

    NetworkOptions options_;
    std::vector<std::string> names_;
    std::vector<std::size_t> offset_, count_;
    std::vector<int> program_of_;
    std::vector<uint32_t> index_;
    std::vector<std::string> labels_;
    std::vector<FlatArc> self_, next_;   // per state (index 0, s00's, unused); next_ unused for end states
    std::vector<FlatCone> cones_;
    std::vector<uint8_t> has_next_;
    std::vector<double> tokens_, scratch_, log_tokens_;
    std::size_t best_ = 0;
    double stay_ = 1, enter_ = 1;        // a_00 and each a_0p
    std::optional<double> log_level_;
    double level_ = 0;
    double garbage_psi_ = 0;
    double nearest_r_ = 0;
    uint64_t steps_ = 0;
};

}  // namespace pbi::intention
