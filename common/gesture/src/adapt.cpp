#include "gesture/adapt.hpp"

#include <cmath>

#include "hmm/recognizer.hpp"

namespace pbi::gesture {

namespace {

// Normal equations of sum_t w (x - a mu - b)^2 per channel.
struct Acc {
    Eigen::VectorXd smm, sm, s1, smx, sx;
    double frames = 0;
    explicit Acc(int d)
        : smm(Eigen::VectorXd::Zero(d)), sm(Eigen::VectorXd::Zero(d)), s1(Eigen::VectorXd::Zero(d)),
          smx(Eigen::VectorXd::Zero(d)), sx(Eigen::VectorXd::Zero(d)) {}
    void add(const Eigen::VectorXd& x, const Eigen::VectorXd& mu, const Eigen::VectorXd& var, double gamma)
    {
        const Eigen::VectorXd w = gamma * var.cwiseInverse();
        smm += w.cwiseProduct(mu).cwiseProduct(mu);
        sm += w.cwiseProduct(mu);
        s1 += w;
        smx += w.cwiseProduct(mu).cwiseProduct(x);
        sx += w.cwiseProduct(x);
        frames += gamma;
    }
    void merge(const Acc& o)
    {
        smm += o.smm, sm += o.sm, s1 += o.s1, smx += o.smx, sx += o.sx;
        frames += o.frames;
    }
};

// Solves per channel, pulled towards (a0, b0) with weight lambda * (s1 / frames).
void solve(const Acc& acc, const Eigen::VectorXd& a0, const Eigen::VectorXd& b0, double lambda_frames,
           Eigen::VectorXd& a, Eigen::VectorXd& b)
{
    const int d = static_cast<int>(acc.s1.size());
    a = a0;
    b = b0;
    if (acc.frames <= 0) return;
    for (int i = 0; i < d; ++i) {
        const double lam = lambda_frames * acc.s1(i) / acc.frames;
        const double m11 = acc.smm(i) + lam, m12 = acc.sm(i), m22 = acc.s1(i) + lam;
        const double r1 = acc.smx(i) + lam * a0(i), r2 = acc.sx(i) + lam * b0(i);
        const double det = m11 * m22 - m12 * m12;
        if (std::abs(det) < 1e-9 * (m11 * m22 + 1e-300)) {
            // The channel's means barely vary: an offset only.
            if (m22 > 0) b(i) = (r2 - m12 * a0(i)) / m22;
            continue;
        }
        const double ai = (r1 * m22 - r2 * m12) / det;
        const double bi = (m11 * r2 - m12 * r1) / det;
        if (std::isfinite(ai) && std::isfinite(bi) && ai > 0.2 && ai < 5.0) {
            a(i) = ai;
            b(i) = bi;
        }
    }
}

}  // namespace

base::Expected<hmm::MllrTransform> adapt_diagonal(const hmm::ModelSet& base, const std::vector<hmm::Sentence>& data,
                                                  const DiagonalAdaptOptions& o, DiagonalAdaptReport* report)
{
    const int dim = base.dim();
    const int units = static_cast<int>(base.units().size());
    // Gaussian -> unit.
    std::vector<int> unit_of_state(static_cast<size_t>(base.num_states()));
    for (int u = 0; u < units; ++u) {
        for (int s = 0; s < base.units()[static_cast<size_t>(u)].num_states(); ++s) {
            unit_of_state[static_cast<size_t>(base.state_index(u, s))] = u;
        }
    }
    hmm::MllrTransform t;
    t.dim = dim;
    t.base_signature = hmm::model_signature(base);
    t.gaussian_class.assign(static_cast<size_t>(base.num_gaussians()), 0);
    DiagonalAdaptReport rep;
    hmm::ModelSet current = base;
    for (int pass = 0; pass < std::max(1, o.passes); ++pass) {
        Acc global(dim);
        std::vector<Acc> per_unit(static_cast<size_t>(units), Acc(dim));
        rep = DiagonalAdaptReport{};
        for (const hmm::Sentence& s : data) {
            auto al = hmm::force_align(current, s.labels, s.frames);
            if (!al || hmm::is_log_zero(al->log_likelihood)) {
                ++rep.sentences_skipped;
                continue;
            }
            ++rep.sentences_used;
            for (int f = 0; f < static_cast<int>(al->states.size()); ++f) {
                const int gs = al->states[static_cast<size_t>(f)];
                const hmm::State& cur = current.state(gs);
                const hmm::State& b = base.state(gs);
                const Eigen::VectorXd x = s.frames.col(f);
                // Component posteriors under the current models.
                Eigen::VectorXd lp(cur.num_mixtures());
                for (int m = 0; m < cur.num_mixtures(); ++m) {
                    const Eigen::ArrayXd diff = (x - cur.means.col(m)).array();
                    lp(m) = std::log(cur.weights(m)) -
                            0.5 * ((diff * diff / cur.vars.col(m).array()).sum() + cur.vars.col(m).array().log().sum());
                }
                const Eigen::VectorXd post = (lp.array() - lp.maxCoeff()).exp();
                const double z = post.sum();
                Acc& ua = per_unit[static_cast<size_t>(unit_of_state[static_cast<size_t>(gs)])];
                for (int m = 0; m < cur.num_mixtures(); ++m) {
                    const double g = post(m) / z;
                    if (g < 1e-4) continue;
                    global.add(x, b.means.col(m), b.vars.col(m), g);
                    ua.add(x, b.means.col(m), b.vars.col(m), g);
                }
                ++rep.frames;
            }
        }
        if (rep.sentences_used == 0) {
            return base::Error("adaptation: none of the " + std::to_string(data.size()) +
                               " sentences could be aligned to its labels");
        }
        Eigen::VectorXd ag, bg;
        solve(global, Eigen::VectorXd::Ones(dim), Eigen::VectorXd::Zero(dim), 0.0, ag, bg);
        t.classes.clear();
        auto make_class = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, double occ) {
            hmm::MllrTransform::Class c;
            c.w = Eigen::MatrixXd::Zero(dim, dim + 1);
            c.w.col(0) = b;
            c.w.rightCols(dim).diagonal() = a;
            c.occupancy = occ;
            t.classes.push_back(std::move(c));
        };
        make_class(ag, bg, global.frames);
        std::vector<int> class_of_unit(static_cast<size_t>(units), 0);
        if (o.per_unit) {
            for (int u = 0; u < units; ++u) {
                const Acc& ua = per_unit[static_cast<size_t>(u)];
                if (ua.frames < o.min_frames) continue;
                Eigen::VectorXd au, bu;
                solve(ua, ag, bg, o.prior, au, bu);
                class_of_unit[static_cast<size_t>(u)] = static_cast<int>(t.classes.size());
                make_class(au, bu, ua.frames);
                ++rep.unit_transforms;
            }
        }
        for (int gs = 0; gs < base.num_states(); ++gs) {
            for (int m = 0; m < base.state(gs).num_mixtures(); ++m) {
                t.gaussian_class[static_cast<size_t>(base.first_gaussian(gs) + m)] =
                    class_of_unit[static_cast<size_t>(unit_of_state[static_cast<size_t>(gs)])];
            }
        }
        auto adapted = hmm::apply(base, t);
        if (!adapted) return adapted.error();
        current = std::move(*adapted);
    }
    if (report != nullptr) *report = rep;
    return t;
}

}  // namespace pbi::gesture
