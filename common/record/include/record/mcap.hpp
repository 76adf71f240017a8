// MCAP files, written and read from the specification (https://mcap.dev/spec, version 0):
// magic, header, schemas and channels, chunked messages (zstd, lz4 frame or none) each
// followed by its message indexes, data end with the data section CRC, and a summary
// (schemas, channels, statistics, chunk indexes, summary offsets) closed by a footer
// with the summary CRC.
//
// Nothing here knows about DDS: a message is a channel id, two times and some bytes.
//
// Errors are values: every call that can fail returns a Status whose message names the
// file, the byte offset and what was wrong. No call throws on bad file contents.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.hpp"

namespace pbi::record {

// An error is one line: "<file>: offset <n>: <what>".
using Status = base::Status;

enum class Compression { kNone, kZstd, kLz4 };
// "", "zstd", "lz4" as the spec spells them.
std::string_view to_string(Compression c);
// nullopt when `name` is none of "none", "", "zstd", "lz4".
std::optional<Compression> parse_compression(std::string_view name);

inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

struct Schema {
    uint16_t id = 0;
    std::string name;      // e.g. "pbi::msg::RobotState"
    std::string encoding;  // e.g. "omgidl"
    std::string data;      // e.g. the IDL text
};

struct Channel {
    uint16_t id = 0;
    uint16_t schema_id = 0;
    std::string topic;
    std::string message_encoding;  // e.g. "cdr"
    std::map<std::string, std::string> metadata;
};

struct Message {
    uint16_t channel_id = 0;
    uint32_t sequence = 0;
    uint64_t log_time = 0;      // ns: when the recorder received it
    uint64_t publish_time = 0;  // ns: when the writer wrote it
    std::vector<std::byte> data;
};

struct Statistics {
    uint64_t message_count = 0;
    uint16_t schema_count = 0;
    uint32_t channel_count = 0;
    uint32_t attachment_count = 0;
    uint32_t metadata_count = 0;
    uint32_t chunk_count = 0;
    uint64_t message_start_time = 0;
    uint64_t message_end_time = 0;
    std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ChunkIndex {
    uint64_t message_start_time = 0;
    uint64_t message_end_time = 0;
    uint64_t chunk_start_offset = 0;
    uint64_t chunk_length = 0;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length = 0;
    std::string compression;
    uint64_t compressed_size = 0;
    uint64_t uncompressed_size = 0;
};

struct WriterOptions {
    Compression compression = Compression::kZstd;
    std::size_t chunk_size = 1 << 20;  // bytes of uncompressed records per chunk before it is written
    int zstd_level = 1;                // 1 (fast) .. 19 (small)
    std::string profile;               // Header.profile; "" for none
    std::string library = "pbi-record";
};

// Writes one MCAP file. Not thread-safe: one thread writes (the recorder's writer thread).
// A finished chunk reaches the kernel (write(2)) before write() returns, so a process
// killed with SIGKILL leaves a file readable up to its last finished chunk.
class Writer {
public:
    // Creates or truncates `path` and writes the magic and header.
    static std::unique_ptr<Writer> open(const std::string& path, const WriterOptions& options, Status& status);
    ~Writer();  // closes the file if close() was not called (summary included)
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    // Schema and channel records are written at once, outside any chunk, so a reader
    // of a truncated file knows them before it meets their messages. Ids start at 1.
    uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
    uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                         const std::map<std::string, std::string>& metadata);
    // A metadata record ("name" and string pairs), written at once.
    Status write_metadata(const std::string& name, const std::map<std::string, std::string>& values);
    // Appends to the open chunk; writes the chunk when it reaches chunk_size.
    Status write(const Message& message);
    // Same, without copying the data into a Message first.
    Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                 const void* data, std::size_t size);
    // Writes the open chunk now (if any messages are in it).
    Status flush();
    // Finishes the file: last chunk, data end, summary, footer, magic. Idempotent.
    Status close();

    // Bytes in the file so far, plus the open chunk's uncompressed records.
    uint64_t size() const;
    const Statistics& statistics() const { return stats_; }
    const std::string& path() const { return path_; }

private:
    Writer() = default;
    Status write_out(const void* data, std::size_t n);
    Status write_chunk();

    std::string path_;
    WriterOptions options_;
    int fd_ = -1;
    bool closed_ = false;
    uint64_t offset_ = 0;    // bytes written to the file
    uint32_t data_crc_ = 0;  // running CRC32 of everything written before Data End
    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    Statistics stats_;
    std::vector<ChunkIndex> chunk_indexes_;
    std::vector<uint64_t> metadata_offsets_;
    std::vector<std::pair<std::string, uint64_t>> metadata_index_;  // name, length per record
    // The open chunk.
    std::vector<std::byte> chunk_;
    uint64_t chunk_start_ = 0, chunk_end_ = 0;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_entries_;
    std::vector<std::byte> compressed_;
};

// What a reader found: the file's records and every problem met on the way.
struct FileSummary {
    std::string profile, library;
    std::map<uint16_t, Schema> schemas;
    std::map<uint16_t, Channel> channels;
    Statistics statistics;  // counted from the messages that could be read
    std::vector<ChunkIndex> chunks;
    bool has_summary = false;  // a valid footer and summary section were found
    // One line per problem ("<file>: offset <n>: chunk CRC mismatch ..."); empty for an
    // intact file. A file with problems is still read as far as it is intact.
    std::vector<std::string> problems;
};

// Reads an MCAP file. With an intact summary, the chunk indexes are used; otherwise
// (truncated, killed writer, corrupt summary) the data section is scanned from the start
// and every record up to the first unreadable one is used; a chunk whose CRC or
// decompression fails is skipped and reported, the rest of the file still read.
class Reader {
public:
    // Fails only when the file cannot be opened or does not start with the MCAP magic.
    static std::unique_ptr<Reader> open(const std::string& path, Status& status);
    ~Reader();
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    const FileSummary& summary() const { return summary_; }

    // Calls f for every message in log-time order (ties keep file order) until f returns
    // false. Problems met while reading chunks are appended to summary().problems.
    // Returns !ok if a chunk could not be read (the callback still saw all others).
    using MessageCallback = std::function<bool(const Message&)>;
    Status for_each_message(const MessageCallback& f);

private:
    Reader() = default;
    bool read_at(uint64_t offset, void* buf, std::size_t n) const;
    void scan_data_section();
    bool read_summary();
    bool chunk_messages(const ChunkIndex& ci, std::vector<Message>& out, std::string& problem);

    std::string path_;
    int fd_ = -1;
    uint64_t file_size_ = 0;
    FileSummary summary_;
    // Messages found outside chunks (other writers may write those).
    std::vector<Message> loose_;
};

// CRC32 (IEEE 802.3, reflected, as zlib computes it). `crc` is the value so far.
uint32_t crc32(const void* data, std::size_t n, uint32_t crc = 0);

}  // namespace pbi::record
