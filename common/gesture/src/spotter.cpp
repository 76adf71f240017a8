#include "gesture/spotter.hpp"

#include <algorithm>
#include <cmath>

#include "gesture/models.hpp"

namespace pbi::gesture {

namespace {

constexpr double kPi = 3.14159265358979323846;

Param word_param(const std::string& name, std::string_view w)
{
    Param p;
    p.name = name;
    p.kind = Param::Kind::kWord;
    p.word = std::string(w);
    return p;
}

Param scalar_param(const std::string& name, double v)
{
    Param p;
    p.name = name;
    p.kind = Param::Kind::kScalar;
    p.values = {v};
    return p;
}

Param point_param(const std::string& name, const Eigen::Vector3d& v)
{
    Param p;
    p.name = name;
    p.kind = Param::Kind::kPoint;
    p.points = {v};
    return p;
}

double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    const size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
    double hi = v[m];
    if (v.size() % 2 == 1) return hi;
    const double lo = *std::max_element(v.begin(), v.begin() + static_cast<long>(m));
    return 0.5 * (lo + hi);
}

bool pairable(const SpottedGesture& g)
{
    return g.hands != Hands::kBoth && (g.cls == hand::GestureClass::kPoint || g.symbol == "GPW");
}

}  // namespace

const Param* SpottedGesture::param(const std::string& name) const
{
    for (const Param& p : params) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

// ---------------------------------------------------------------- HandSpotter

base::Expected<std::unique_ptr<HandSpotter>> HandSpotter::create(const hmm::ModelSet& models, hand::Side side,
                                                                 const SpotterOptions& options)
{
    if (base::Status s = check_models(models, "gesture models"); !s) return s.error();
    if (models.dim() != kFeatureDim) {
        return base::Error("gesture models have " + std::to_string(models.dim()) + " dimensions, the features " +
                           std::to_string(kFeatureDim) + ": train them on pbi-gesture's features");
    }
    std::unique_ptr<HandSpotter> h(new HandSpotter(models, side, options));
    if (options.decision_margin > 0) {
        DecoderOptions d;
        d.beam = options.beam;
        d.margin = options.decision_margin;
        d.word_insertion_penalty = options.word_insertion_penalty;
        d.garbage = std::string(hand::kGarbage);
        auto dec = SpottingDecoder::create(models, d);
        if (!dec) return dec.error();
        h->dec_.emplace(std::move(*dec));
    } else {
        auto net = hmm::Network::word_loop(models);
        if (!net) return net.error();
        hmm::RecognizerOptions ro;
        ro.beam = options.beam;
        ro.word_insertion_penalty = options.word_insertion_penalty;
        ro.max_delay = options.max_delay;
        auto rec = hmm::Recognizer::create(models, *net, ro);
        if (!rec) return rec.error();
        h->rec_.emplace(std::move(*rec));
    }
    return h;
}

HandSpotter::HandSpotter(const hmm::ModelSet& models, hand::Side side, const SpotterOptions& options)
    : models_(&models), side_(side), options_(options)
{
}

const hand::HandSample* HandSpotter::at(long frame) const
{
    const long first = frames_ - static_cast<long>(history_.size());
    if (frame < first || frame >= frames_) return nullptr;
    return &history_[static_cast<size_t>(frame - first)];
}

void HandSpotter::feed(const Eigen::VectorXd& f, std::vector<SpottedGesture>& out)
{
    auto words = dec_ ? dec_->push(f) : rec_->push(f);
    ++fed_;
    if (!words) return;  // cannot happen: samples are validated, features finite
    convert(*words, out);
}

void HandSpotter::convert(const std::vector<hmm::RecognisedWord>& words, std::vector<SpottedGesture>& out)
{
    for (const hmm::RecognisedWord& w : words) {
        last_words_.push_back(w);
        if (last_words_.size() > 64) last_words_.erase(last_words_.begin());
        const hand::GestureDef* def = hand::find_gesture(w.name);
        if (def == nullptr || def->cls == hand::GestureClass::kGarbage) continue;
        if (w.end - w.start + 1 < options_.min_frames) continue;
        SpottedGesture g;
        g.symbol = def->symbol;
        g.cls = def->cls;
        g.hands = side_ == hand::Side::kLeft ? Hands::kLeft : Hands::kRight;
        g.start_frame = rec_origin_ + w.start;
        g.end_frame = rec_origin_ + std::max(w.start, w.end);
        g.decided_frame = frames_ - 1;
        g.score = w.score / std::max(1, w.end - w.start + 1);
        if (const hand::HandSample* s = at(g.start_frame)) g.start_ns = s->stamp_ns;
        if (const hand::HandSample* s = at(g.end_frame)) g.end_ns = s->stamp_ns;
        if (!history_.empty()) {
            g.decided_ns = history_.back().stamp_ns;
            g.user_id = history_.back().user_id;
        }
        parameters(g);
        out.push_back(std::move(g));
    }
}

void HandSpotter::parameters(SpottedGesture& g) const
{
    g.params.push_back(word_param("class", hand::class_name(g.cls)));
    const double duration = std::max(1e-3, static_cast<double>(g.end_ns - g.start_ns) * 1e-9);
    if (g.cls == hand::GestureClass::kPoint) {
        const long len = g.end_frame - g.start_frame + 1;
        const long from = g.end_frame - std::max(1L, static_cast<long>(std::lround(options_.point_tail * len))) + 1;
        std::vector<double> xs, ys, ox, oy, oz;
        for (long f = from; f <= g.end_frame; ++f) {
            const hand::HandSample* s = at(f);
            if (s == nullptr) continue;
            const hand::Ray r = hand::index_ray(s->angles, side_, s->wrist, options_.geometry);
            ox.push_back(r.origin.x());
            oy.push_back(r.origin.y());
            oz.push_back(r.origin.z());
            if (auto hit = hand::floor_hit(r, options_.max_range)) {
                xs.push_back(hit->x());
                ys.push_back(hit->y());
            }
        }
        // A target needs most of the still part of the gesture to point at the floor.
        if (!xs.empty() && xs.size() * 2 >= ox.size()) {
            g.params.push_back(point_param("target", Eigen::Vector3d(median(xs), median(ys), 0.0)));
        }
        if (!ox.empty()) g.params.push_back(point_param("origin", Eigen::Vector3d(median(ox), median(oy), median(oz))));
    } else if (g.cls == hand::GestureClass::kWaive) {
        g.params.push_back(word_param("direction", g.symbol == "WVF" ? "forward" : "backward"));
        double path = 0;
        for (long f = g.start_frame + 1; f <= g.end_frame; ++f) {
            const hand::HandSample* a = at(f - 1);
            const hand::HandSample* b = at(f);
            if (a != nullptr && b != nullptr) path += (b->wrist.translation() - a->wrist.translation()).norm();
        }
        g.params.push_back(scalar_param("speed", path / duration));
        g.params.push_back(scalar_param("frequency", 1.0 / duration));
    } else if (g.cls == hand::GestureClass::kTurn) {
        const bool clockwise = g.symbol == "TNO";
        g.params.push_back(word_param("direction", clockwise ? "clockwise" : "counterclockwise"));
        g.params.push_back(scalar_param("rate", (clockwise ? -2.0 : 2.0) * kPi / duration));
    }
}

std::vector<SpottedGesture> HandSpotter::push(const hand::HandSample& s)
{
    std::vector<SpottedGesture> out;
    if (frames_ > 0 && static_cast<double>(s.stamp_ns - last_stamp_) * 1e-9 > options_.max_gap) {
        out = finish();
    }
    last_stamp_ = s.stamp_ns;
    history_.push_back(s);
    if (static_cast<int>(history_.size()) > options_.history) history_.pop_front();
    ++frames_;
    if (auto f = stream_.push(s.angles)) feed(*f, out);
    return out;
}

std::vector<SpottedGesture> HandSpotter::finish()
{
    std::vector<SpottedGesture> out;
    for (const Eigen::VectorXd& f : stream_.flush()) feed(f, out);
    convert(dec_ ? dec_->finish() : rec_->finish(), out);
    if (dec_) {
        dec_->reset();
    } else {
        rec_->reset();
    }
    stream_.reset();
    rec_origin_ = frames_;
    fed_ = 0;
    return out;
}

base::Status HandSpotter::set_models(const hmm::ModelSet& models, std::vector<SpottedGesture>& decided)
{
    auto created = create(models, side_, options_);
    if (!created) return created.error();
    decided.clear();
    convert(dec_ ? dec_->finish() : rec_->finish(), decided);
    models_ = &models;
    rec_ = std::move(created.value()->rec_);
    dec_ = std::move(created.value()->dec_);
    // The next feature out of the stream is the new decoder's frame 0.
    rec_origin_ += fed_;
    fed_ = 0;
    return {};
}

// ---------------------------------------------------------------- two hands

std::optional<SpottedGesture> pair_hands(const SpottedGesture& l, const SpottedGesture& r)
{
    if (!pairable(l) || !pairable(r) || l.cls != r.cls) return std::nullopt;
    if (l.hands != Hands::kLeft || r.hands != Hands::kRight) return std::nullopt;
    // Overlap in time.
    if (l.start_ns > r.end_ns || r.start_ns > l.end_ns) return std::nullopt;
    SpottedGesture g;
    g.cls = l.cls;
    g.symbol = std::string(l.cls == hand::GestureClass::kPoint ? hand::kTwoHandPoint : hand::kTwoHandGrasp);
    g.hands = Hands::kBoth;
    g.user_id = l.user_id.empty() ? r.user_id : l.user_id;
    g.start_ns = std::min(l.start_ns, r.start_ns);
    g.end_ns = std::max(l.end_ns, r.end_ns);
    g.decided_ns = std::max(l.decided_ns, r.decided_ns);
    g.start_frame = std::min(l.start_frame, r.start_frame);
    g.end_frame = std::max(l.end_frame, r.end_frame);
    g.decided_frame = std::max(l.decided_frame, r.decided_frame);
    g.score = 0.5 * (l.score + r.score);
    g.params.push_back(word_param("class", hand::class_name(g.cls)));
    if (g.cls == hand::GestureClass::kPoint) {
        const Param* lt = l.param("target");
        const Param* rt = r.param("target");
        if (lt != nullptr && rt != nullptr) {
            Param p;
            p.name = "corners";
            p.kind = Param::Kind::kPoints;
            p.points = {lt->points[0], rt->points[0]};
            g.params.push_back(p);
        }
    }
    return g;
}

base::Expected<std::unique_ptr<GestureSpotter>> GestureSpotter::create(const hmm::ModelSet& models,
                                                                       const SpotterOptions& options)
{
    auto l = HandSpotter::create(models, hand::Side::kLeft, options);
    if (!l) return l.error();
    auto r = HandSpotter::create(models, hand::Side::kRight, options);
    if (!r) return r.error();
    return std::unique_ptr<GestureSpotter>(new GestureSpotter(std::move(l.value()), std::move(r.value()), options));
}

void GestureSpotter::arrive(SpottedGesture g, std::vector<SpottedGesture>& out)
{
    if (!pairable(g)) {
        out.push_back(std::move(g));
        return;
    }
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
        if (it->hands == g.hands) continue;
        const bool g_left = g.hands == Hands::kLeft;
        if (auto both = g_left ? pair_hands(g, *it) : pair_hands(*it, g)) {
            pending_.erase(it);
            out.push_back(std::move(*both));
            return;
        }
    }
    pending_.push_back(std::move(g));
}

void GestureSpotter::release(std::int64_t now_ns, std::vector<SpottedGesture>& out)
{
    const auto window = static_cast<std::int64_t>(options_.pair_window * 1e9);
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (now_ns >= it->decided_ns + window) {
            out.push_back(std::move(*it));
            it = pending_.erase(it);
        } else {
            ++it;
        }
    }
}

std::vector<SpottedGesture> GestureSpotter::push(const hand::HandSample& s)
{
    std::vector<SpottedGesture> out;
    for (SpottedGesture& g : hand(s.side).push(s)) arrive(std::move(g), out);
    release(s.stamp_ns, out);
    return out;
}

std::vector<SpottedGesture> GestureSpotter::idle(std::int64_t now_ns)
{
    std::vector<SpottedGesture> out;
    const auto gap = static_cast<std::int64_t>(options_.idle_timeout * 1e9);
    for (HandSpotter* h : {left_.get(), right_.get()}) {
        if (h->open() && now_ns - h->last_stamp() > gap) {
            for (SpottedGesture& g : h->finish()) arrive(std::move(g), out);
        }
    }
    release(now_ns, out);
    return out;
}

std::vector<SpottedGesture> GestureSpotter::finish()
{
    std::vector<SpottedGesture> out;
    for (SpottedGesture& g : left_->finish()) arrive(std::move(g), out);
    for (SpottedGesture& g : right_->finish()) arrive(std::move(g), out);
    for (SpottedGesture& g : pending_) out.push_back(std::move(g));
    pending_.clear();
    return out;
}

}  // namespace pbi::gesture
