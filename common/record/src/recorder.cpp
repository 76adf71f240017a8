#include "record/recorder.hpp"

#include <cstdio>

namespace pbi::record {

std::string split_file_name(const std::string& first, int n)
{
    if (n == 0) {
        return first;
    }
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%03d", n);
    const auto dot = first.rfind('.');
    const auto slash = first.rfind('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
        return first + suffix;
    }
    return first.substr(0, dot) + suffix + first.substr(dot);
}

std::unique_ptr<Recorder> Recorder::start(const RecorderOptions& options, std::string_view schema_text,
                                          Status& status)
{
    std::unique_ptr<Recorder> r(new Recorder());
    r->options_ = options;
    r->schema_text_ = std::string(schema_text);
    status = r->open_file();
    if (!status) {
        return nullptr;
    }
    r->thread_ = std::thread([p = r.get()] { p->run(); });
    return r;
}

Recorder::~Recorder()
{
    (void)stop();
}

std::size_t Recorder::add_topic(const RecordedTopic& topic)
{
    std::lock_guard lock(mutex_);
    topics_.push_back(topic);
    return topics_.size() - 1;
}

void Recorder::on_progress(std::function<void(const RecorderCounters&)> f)
{
    std::lock_guard lock(mutex_);
    progress_ = std::move(f);
}

bool Recorder::push(std::size_t topic, uint64_t log_time_ns, uint64_t publish_time_ns, std::vector<std::byte> data)
{
    {
        std::lock_guard lock(mutex_);
        ++counters_.received;
        if (stopping_ || queued_bytes_ + data.size() > options_.queue_bytes || topic >= topics_.size()) {
            ++counters_.dropped;
            ++counters_.dropped_by_topic[topic < topics_.size() ? topics_[topic].name : "?"];
            return false;
        }
        queued_bytes_ += data.size();
        queue_.push_back(detail::Queued{topic, log_time_ns, publish_time_ns, std::move(data)});
    }
    cv_.notify_one();
    return true;
}

Status Recorder::open_file()
{
    const std::string path = split_file_name(options_.output, file_number_);
    Status st;
    writer_ = Writer::open(path, options_.writer, st);
    if (!writer_) {
        return st;
    }
    channel_of_topic_.clear();
    schema_of_type_.clear();
    sequence_.clear();
    file_has_messages_ = false;
    std::lock_guard lock(mutex_);
    counters_.files.push_back(path);
    return {};
}

Status Recorder::write_one(detail::Queued& q)
{
    const bool split =
        file_has_messages_ &&
        ((options_.split_bytes > 0 && writer_->size() >= options_.split_bytes) ||
         (options_.split_seconds > 0 &&
          q.log_time >= file_start_time_ + static_cast<uint64_t>(options_.split_seconds * 1e9)));
    if (split) {
        RecorderCounters c = counters();
        (void)writer_->write_metadata("pbi.record", {{"dropped", std::to_string(c.dropped)},
                                                     {"received", std::to_string(c.received)}});
        if (Status st = writer_->close(); !st) {
            return st;
        }
        ++file_number_;
        if (Status st = open_file(); !st) {
            return st;
        }
    }
    if (!file_has_messages_) {
        file_start_time_ = q.log_time;
        file_has_messages_ = true;
    }
    auto ch = channel_of_topic_.find(q.topic);
    if (ch == channel_of_topic_.end()) {
        RecordedTopic t;
        {
            std::lock_guard lock(mutex_);
            t = topics_[q.topic];
        }
        auto sc = schema_of_type_.find(t.type_name);
        if (sc == schema_of_type_.end()) {
            sc = schema_of_type_.emplace(t.type_name, writer_->add_schema(t.type_name, "omgidl", schema_text_)).first;
        }
        ch = channel_of_topic_.emplace(q.topic, writer_->add_channel(sc->second, t.name, "cdr", {{"pbi.intent", t.intent}}))
                 .first;
    }
    const uint64_t chunks_before = writer_->statistics().chunk_count;
    Status st = writer_->write(ch->second, sequence_[q.topic]++, q.log_time, q.publish_time, q.data.data(), q.data.size());
    const bool chunked = writer_->statistics().chunk_count != chunks_before;
    std::function<void(const RecorderCounters&)> progress;
    RecorderCounters c;
    {
        std::lock_guard lock(mutex_);
        if (st) {
            ++counters_.written;
            written_cv_.notify_all();
        }
        if (chunked || split) {
            ++counters_.chunks;
            progress = progress_;
            c = counters_;
        }
    }
    if (progress) {
        progress(c);
    }
    return st;
}

void Recorder::run()
{
    std::unique_lock lock(mutex_);
    for (;;) {
        cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (queue_.empty() && stopping_) {
            return;
        }
        detail::Queued q = std::move(queue_.front());
        queue_.pop_front();
        queued_bytes_ -= q.data.size();
        lock.unlock();
        Status st = write_one(q);
        lock.lock();
        if (!st && error_) {
            error_ = st;
        }
    }
}

Status Recorder::stop()
{
    {
        std::lock_guard lock(mutex_);
        if (stopped_) {
            return error_;
        }
        stopped_ = true;
        stopping_ = true;
    }
    cv_.notify_all();
    written_cv_.notify_all();
    if (thread_.joinable()) {
        thread_.join();
    }
    if (writer_) {
        RecorderCounters c = counters();
        (void)writer_->write_metadata("pbi.record", {{"dropped", std::to_string(c.dropped)},
                                                     {"received", std::to_string(c.received)}});
        Status st = writer_->close();
        std::lock_guard lock(mutex_);
        if (!st && error_) {
            error_ = st;
        }
    }
    std::lock_guard lock(mutex_);
    return error_;
}

bool Recorder::wait_for_written(uint64_t n)
{
    std::unique_lock lock(mutex_);
    written_cv_.wait(lock, [&] { return counters_.written >= n || stopping_; });
    return counters_.written >= n;
}

RecorderCounters Recorder::counters() const
{
    std::lock_guard lock(mutex_);
    return counters_;
}

}  // namespace pbi::record
