#include "speech/stream.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::speech {

namespace {
int frames_of(double seconds)
{
    return std::max(1, static_cast<int>(std::lround(seconds * kSampleRate / kSamplesPerFrame)));
}
}  // namespace

EnergyVad::EnergyVad(const VadConfig& config)
    : config_(config),
      onset_(frames_of(config.onset_s)),
      hangover_(frames_of(config.hangover_s)),
      window_(config.floor_window_s > 0 ? frames_of(config.floor_window_s) : 0)
{
}

double EnergyVad::energy_db(const int16_t* samples, int count)
{
    double sum = 0;
    for (int i = 0; i < count; ++i) {
        sum += static_cast<double>(samples[i]) * samples[i];
    }
    return 10.0 * std::log10(sum / std::max(1, count) + 1.0);
}

void EnergyVad::reset()
{
    in_speech_ = false;
    run_ = 0;
}

EnergyVad::Edge EnergyVad::frame(const int16_t* samples)
{
    const double e = energy_db(samples, kSamplesPerFrame);
    if (floor_ < 0) {
        floor_ = e;
    }
    if (window_ > 0) {
        const int64_t n = frames_++;
        while (!window_min_.empty() && window_min_.back().second >= e) window_min_.pop_back();
        window_min_.emplace_back(n, e);
        while (window_min_.front().first <= n - window_) window_min_.pop_front();
        if (n + 1 >= window_ && window_min_.front().second > floor_ + config_.threshold_db) {
            floor_ = window_min_.front().second;
        }
    }
    const bool loud = e > std::max(floor_ + (in_speech_ ? std::min(config_.release_db, config_.threshold_db)
                                                        : config_.threshold_db),
                                   config_.min_speech_db);
    if (!in_speech_) {
        if (e < floor_) {
            floor_ = e;
        } else if (!loud) {
            floor_ = std::min(e, floor_ + config_.floor_rise_db_per_s * kSamplesPerFrame / kSampleRate);
        }
        run_ = loud ? run_ + 1 : 0;
        if (run_ >= onset_) {
            in_speech_ = true;
            run_ = 0;
            return Edge::kStart;
        }
        return Edge::kNone;
    }
    run_ = loud ? 0 : run_ + 1;
    if (run_ >= hangover_) {
        in_speech_ = false;
        run_ = 0;
        return Edge::kEnd;
    }
    return Edge::kNone;
}

StreamRecognizer::StreamRecognizer(Recognizer& recognizer, const VadConfig& vad)
    : rec_(recognizer),
      config_(vad),
      vad_(vad),
      preroll_samples_(static_cast<size_t>(std::max(0.0, vad.preroll_s) * kSampleRate)),
      early_frames_(vad.early_hangover_s > 0 ? frames_of(vad.early_hangover_s) : 0)
{
}

int64_t StreamRecognizer::time_of(int64_t sample) const
{
    return anchor_ns_ + (sample - anchor_sample_) * 1'000'000'000 / kSampleRate;
}

std::vector<Utterance> StreamRecognizer::push(const int16_t* samples, size_t count, int64_t stamp_ns)
{
    anchor_sample_ = total_ + static_cast<int64_t>(pending_.size());
    anchor_ns_ = stamp_ns;
    std::vector<Utterance> out;
    size_t i = 0;
    if (!pending_.empty()) {
        const size_t take = std::min(count, static_cast<size_t>(kSamplesPerFrame) - pending_.size());
        pending_.insert(pending_.end(), samples, samples + take);
        i = take;
        if (pending_.size() == static_cast<size_t>(kSamplesPerFrame)) {
            process_frame(pending_.data(), out);
            pending_.clear();
        }
    }
    for (; i + kSamplesPerFrame <= count; i += kSamplesPerFrame) {
        process_frame(samples + i, out);
    }
    pending_.insert(pending_.end(), samples + i, samples + count);
    return out;
}

void StreamRecognizer::process_frame(const int16_t* frame, std::vector<Utterance>& out)
{
    const bool was_speech = vad_.in_speech();
    const EnergyVad::Edge edge = vad_.frame(frame);
    const int64_t frame_start = total_;
    total_ += kSamplesPerFrame;
    if (!was_speech && edge != EnergyVad::Edge::kStart) {
        preroll_.insert(preroll_.end(), frame, frame + kSamplesPerFrame);
        while (preroll_.size() > preroll_samples_ + static_cast<size_t>(kSamplesPerFrame) * vad_.onset_frames()) {
            preroll_.pop_front();
        }
        return;
    }
    if (edge == EnergyVad::Edge::kStart) {
        // The onset frames before this one are the newest of the preroll buffer.
        const int64_t onset_start = frame_start - static_cast<int64_t>(vad_.onset_frames() - 1) * kSamplesPerFrame;
        utt_start_ = std::max<int64_t>(0, onset_start);
        utt_origin_ = frame_start - static_cast<int64_t>(preroll_.size());
        rec_.begin();
        std::vector<int16_t> buffered(preroll_.begin(), preroll_.end());
        buffered.insert(buffered.end(), frame, frame + kSamplesPerFrame);
        rec_.feed(buffered.data(), buffered.size());
        preroll_.clear();
        last_partial_ = total_;
        last_partial_text_.clear();
        return;
    }
    rec_.feed(frame, kSamplesPerFrame);
    if (edge == EnergyVad::Edge::kEnd) {
        out.push_back(close_utterance(total_ - static_cast<int64_t>(vad_.hangover_frames()) * kSamplesPerFrame));
        return;
    }
    // A pause after a sentence nothing can continue ends the utterance now.
    if (const int quiet = vad_.quiet_run(); early_frames_ > 0 && quiet >= early_frames_ && quiet < vad_.hangover_frames() &&
        (early_final(Recognizer::words_of(rec_.partial())) || rec_.keyphrase_heard())) {
        out.push_back(close_utterance(total_ - static_cast<int64_t>(quiet) * kSamplesPerFrame));
        vad_.reset();
        return;
    }
    const bool too_long = static_cast<double>(total_ - utt_origin_) > config_.max_utterance_s * kSampleRate;
    if (too_long) {
        out.push_back(close_utterance(total_));
        vad_.reset();
        return;
    }
    const auto interval = static_cast<int64_t>(config_.partial_interval_s * kSampleRate);
    if (interval > 0 && total_ - last_partial_ >= interval) {
        last_partial_ = total_;
        std::string text = rec_.partial();
        if (!text.empty() && text != last_partial_text_) {
            last_partial_text_ = text;
            Utterance p;
            p.final = false;
            p.start_sample = utt_start_;
            p.end_sample = total_;
            p.start_ns = time_of(utt_start_);
            p.end_ns = time_of(total_);
            p.text = std::move(text);
            out.push_back(std::move(p));
        }
    }
}

bool StreamRecognizer::early_final(const std::vector<std::string>& words) const
{
    if (words.empty() || rec_.completion(words) != Recognizer::Completion::kFinal) return false;
    if (static_cast<int>(words.size()) >= std::max(1, config_.early_min_words)) return true;
    const auto& parses = config_.early_parses;
    return std::find(parses.begin(), parses.end(), rec_.parse(words)) != parses.end();
}

Utterance StreamRecognizer::close_utterance(int64_t last_loud_end_sample)
{
    const Decoded d = rec_.end();
    Utterance u;
    u.start_sample = utt_start_;
    u.end_sample = std::max(utt_start_, last_loud_end_sample);
    u.start_ns = time_of(u.start_sample);
    u.end_ns = time_of(u.end_sample);
    for (const auto& w : d.words) {
        u.words.push_back(
            {w.text, time_of(utt_origin_ + w.start_sample), time_of(utt_origin_ + w.end_sample), w.confidence});
    }
    u.text = d.text;
    u.parse = d.parse;
    u.score_per_frame = d.score_per_frame;
    u.features = d.features;
    u.confidence = d.confidence;
    u.accepted = d.accepted;
    u.keyphrase_heard = d.keyphrase_heard;
    return u;
}

std::vector<Utterance> StreamRecognizer::finish()
{
    std::vector<Utterance> out;
    if (vad_.in_speech()) {
        out.push_back(close_utterance(total_));
        vad_.reset();
    }
    pending_.clear();
    return out;
}

}  // namespace pbi::speech
