#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <lz4frame.h>
#include <zstd.h>

#include "record/mcap.hpp"
#include "wire.hpp"

namespace pbi::record {

std::string_view to_string(Compression c)
{
    switch (c) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    }
    return "";
}

std::optional<Compression> parse_compression(std::string_view name)
{
    if (name.empty() || name == "none") {
        return Compression::kNone;
    }
    if (name == "zstd") {
        return Compression::kZstd;
    }
    if (name == "lz4") {
        return Compression::kLz4;
    }
    return std::nullopt;
}

std::unique_ptr<Writer> Writer::open(const std::string& path, const WriterOptions& options, Status& status)
{
    std::unique_ptr<Writer> w(new Writer());
    w->path_ = path;
    w->options_ = options;
    w->fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (w->fd_ < 0) {
        status = base::Error(path + ": cannot create: " + std::strerror(errno));
        return nullptr;
    }
    std::vector<std::byte> b;
    wire::Out out(b);
    out.raw(kMagic, sizeof kMagic);
    const auto at = out.begin_record(wire::kHeader);
    out.str(options.profile);
    out.str(options.library);
    out.end_record(at);
    status = w->write_out(b.data(), b.size());
    if (!status) {
        return nullptr;
    }
    w->chunk_.reserve(options.chunk_size + 4096);
    return w;
}

Writer::~Writer()
{
    if (fd_ >= 0) {
        (void)close();
        ::close(fd_);
    }
}

Status Writer::write_out(const void* data, std::size_t n)
{
    const auto* p = static_cast<const char*>(data);
    std::size_t left = n;
    while (left > 0) {
        const ssize_t k = ::write(fd_, p, left);
        if (k < 0) {
            if (errno == EINTR) {
                continue;
            }
            return base::Error(path_ + ": offset " + std::to_string(offset_) + ": write failed: " +
                               std::strerror(errno));
        }
        p += k;
        left -= static_cast<std::size_t>(k);
    }
    data_crc_ = crc32(data, n, data_crc_);
    offset_ += n;
    return {};
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data)
{
    Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
    std::vector<std::byte> b;
    wire::Out out(b);
    const auto at = out.begin_record(wire::kSchema);
    out.u16(s.id);
    out.str(s.name);
    out.str(s.encoding);
    out.str(s.data);  // uint32 length-prefixed bytes
    out.end_record(at);
    (void)write_out(b.data(), b.size());  // a failed write shows again on the next message
    schemas_.push_back(std::move(s));
    ++stats_.schema_count;
    return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata)
{
    Channel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
    std::vector<std::byte> b;
    wire::Out out(b);
    const auto at = out.begin_record(wire::kChannel);
    out.u16(c.id);
    out.u16(c.schema_id);
    out.str(c.topic);
    out.str(c.message_encoding);
    out.string_map(c.metadata);
    out.end_record(at);
    (void)write_out(b.data(), b.size());
    channels_.push_back(std::move(c));
    ++stats_.channel_count;
    return channels_.back().id;
}

Status Writer::write_metadata(const std::string& name, const std::map<std::string, std::string>& values)
{
    std::vector<std::byte> b;
    wire::Out out(b);
    const auto at = out.begin_record(wire::kMetadata);
    out.str(name);
    out.string_map(values);
    out.end_record(at);
    metadata_offsets_.push_back(offset_);
    metadata_index_.emplace_back(name, b.size());
    ++stats_.metadata_count;
    return write_out(b.data(), b.size());
}

Status Writer::write(const Message& m)
{
    return write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
}

Status Writer::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                     const void* data, std::size_t size)
{
    if (closed_) {
        return base::Error(path_ + ": write after close");
    }
    if (channel_id == 0 || channel_id > channels_.size()) {
        return base::Error(path_ + ": message on unknown channel " + std::to_string(channel_id));
    }
    const uint64_t at_in_chunk = chunk_.size();
    wire::Out out(chunk_);
    out.u8(wire::kMessage);
    out.u64(2 + 4 + 8 + 8 + size);
    out.u16(channel_id);
    out.u32(sequence);
    out.u64(log_time);
    out.u64(publish_time);
    out.raw(data, size);
    chunk_index_entries_[channel_id].emplace_back(log_time, at_in_chunk);
    if (at_in_chunk == 0) {
        chunk_start_ = chunk_end_ = log_time;
    }
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
    if (stats_.message_count == 0) {
        stats_.message_start_time = stats_.message_end_time = log_time;
    }
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
    ++stats_.message_count;
    ++stats_.channel_message_counts[channel_id];
    if (chunk_.size() >= options_.chunk_size) {
        return write_chunk();
    }
    return {};
}

Status Writer::flush()
{
    return write_chunk();
}

Status Writer::write_chunk()
{
    if (chunk_.empty()) {
        return {};
    }
    const uint32_t crc = crc32(chunk_.data(), chunk_.size());
    const std::byte* payload = chunk_.data();
    std::size_t payload_size = chunk_.size();
    if (options_.compression == Compression::kZstd) {
        compressed_.resize(ZSTD_compressBound(chunk_.size()));
        const std::size_t n =
            ZSTD_compress(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
        if (ZSTD_isError(n)) {
            return base::Error(path_ + ": zstd: " + ZSTD_getErrorName(n));
        }
        payload = compressed_.data();
        payload_size = n;
    } else if (options_.compression == Compression::kLz4) {
        LZ4F_preferences_t prefs{};
        prefs.frameInfo.contentSize = chunk_.size();
        compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), &prefs));
        const std::size_t n =
            LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), &prefs);
        if (LZ4F_isError(n)) {
            return base::Error(path_ + ": lz4: " + LZ4F_getErrorName(n));
        }
        payload = compressed_.data();
        payload_size = n;
    }
    const std::string compression(to_string(options_.compression));
    std::vector<std::byte> head;
    wire::Out out(head);
    out.u8(wire::kChunk);
    out.u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload_size);
    out.u64(chunk_start_);
    out.u64(chunk_end_);
    out.u64(chunk_.size());
    out.u32(crc);
    out.str(compression);
    out.u64(payload_size);

    ChunkIndex ci;
    ci.message_start_time = chunk_start_;
    ci.message_end_time = chunk_end_;
    ci.chunk_start_offset = offset_;
    ci.chunk_length = head.size() + payload_size;
    ci.compression = compression;
    ci.compressed_size = payload_size;
    ci.uncompressed_size = chunk_.size();

    // The message indexes, one per channel, right after the chunk.
    std::vector<std::byte> idx;
    wire::Out io(idx);
    const uint64_t idx_start = offset_ + ci.chunk_length;
    for (const auto& [channel, entries] : chunk_index_entries_) {
        ci.message_index_offsets[channel] = idx_start + idx.size();
        const auto at = io.begin_record(wire::kMessageIndex);
        io.u16(channel);
        const auto arr = io.begin_len32();
        for (const auto& [t, off] : entries) {
            io.u64(t);
            io.u64(off);
        }
        io.end_len32(arr);
        io.end_record(at);
    }
    ci.message_index_length = idx.size();
    // One write(2) per chunk: after a SIGKILL the file ends at a record boundary or
    // inside this chunk, never inside an earlier one.
    head.insert(head.end(), payload, payload + payload_size);
    head.insert(head.end(), idx.begin(), idx.end());
    if (Status st = write_out(head.data(), head.size()); !st) {
        return st;
    }
    chunk_indexes_.push_back(std::move(ci));
    ++stats_.chunk_count;
    chunk_.clear();
    chunk_index_entries_.clear();
    return {};
}

Status Writer::close()
{
    if (closed_) {
        return {};
    }
    if (Status st = write_chunk(); !st) {
        closed_ = true;
        return st;
    }
    closed_ = true;
    std::vector<std::byte> b;
    wire::Out out(b);
    {
        const auto at = out.begin_record(wire::kDataEnd);
        out.u32(data_crc_);
        out.end_record(at);
    }
    if (Status st = write_out(b.data(), b.size()); !st) {
        return st;
    }
    const uint64_t summary_start = offset_;
    std::vector<std::byte> s;
    wire::Out so(s);
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
    auto group = [&](uint8_t op, auto&& body) {
        const uint64_t start = s.size();
        body();
        if (s.size() > start) {
            groups.emplace_back(op, summary_start + start, s.size() - start);
        }
    };
    group(wire::kSchema, [&] {
        for (const auto& x : schemas_) {
            const auto at = so.begin_record(wire::kSchema);
            so.u16(x.id);
            so.str(x.name);
            so.str(x.encoding);
            so.str(x.data);
            so.end_record(at);
        }
    });
    group(wire::kChannel, [&] {
        for (const auto& x : channels_) {
            const auto at = so.begin_record(wire::kChannel);
            so.u16(x.id);
            so.u16(x.schema_id);
            so.str(x.topic);
            so.str(x.message_encoding);
            so.string_map(x.metadata);
            so.end_record(at);
        }
    });
    group(wire::kStatistics, [&] {
        const auto at = so.begin_record(wire::kStatistics);
        so.u64(stats_.message_count);
        so.u16(stats_.schema_count);
        so.u32(stats_.channel_count);
        so.u32(stats_.attachment_count);
        so.u32(stats_.metadata_count);
        so.u32(stats_.chunk_count);
        so.u64(stats_.message_start_time);
        so.u64(stats_.message_end_time);
        const auto m = so.begin_len32();
        for (const auto& [ch, n] : stats_.channel_message_counts) {
            so.u16(ch);
            so.u64(n);
        }
        so.end_len32(m);
        so.end_record(at);
    });
    group(wire::kMetadataIndex, [&] {
        for (std::size_t i = 0; i < metadata_offsets_.size(); ++i) {
            const auto at = so.begin_record(wire::kMetadataIndex);
            so.u64(metadata_offsets_[i]);
            so.u64(metadata_index_[i].second);
            so.str(metadata_index_[i].first);
            so.end_record(at);
        }
    });
    group(wire::kChunkIndex, [&] {
        for (const auto& c : chunk_indexes_) {
            const auto at = so.begin_record(wire::kChunkIndex);
            so.u64(c.message_start_time);
            so.u64(c.message_end_time);
            so.u64(c.chunk_start_offset);
            so.u64(c.chunk_length);
            const auto m = so.begin_len32();
            for (const auto& [ch, off] : c.message_index_offsets) {
                so.u16(ch);
                so.u64(off);
            }
            so.end_len32(m);
            so.u64(c.message_index_length);
            so.str(c.compression);
            so.u64(c.compressed_size);
            so.u64(c.uncompressed_size);
            so.end_record(at);
        }
    });
    const uint64_t summary_offset_start = summary_start + s.size();
    for (const auto& [op, start, len] : groups) {
        const auto at = so.begin_record(wire::kSummaryOffset);
        so.u8(op);
        so.u64(start);
        so.u64(len);
        so.end_record(at);
    }
    so.u8(wire::kFooter);
    so.u64(8 + 8 + 4);
    so.u64(summary_start);
    so.u64(summary_offset_start);
    so.u32(crc32(s.data(), s.size()));
    so.raw(kMagic, sizeof kMagic);
    return write_out(s.data(), s.size());
}

uint64_t Writer::size() const
{
    return offset_ + chunk_.size();
}

}  // namespace pbi::record
