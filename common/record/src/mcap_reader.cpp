#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>

#include <lz4frame.h>
#include <zstd.h>

#include "record/mcap.hpp"
#include "wire.hpp"

namespace pbi::record {

namespace {

constexpr uint64_t kFooterRecord = 1 + 8 + 8 + 8 + 4;

std::string hex(unsigned v)
{
    std::ostringstream o;
    o << "0x" << std::hex << v;
    return o.str();
}

bool parse_schema(wire::In& in, Schema& s)
{
    s.id = in.u16();
    s.name = in.str();
    s.encoding = in.str();
    s.data = in.str();
    return !in.bad && s.id != 0;
}

bool parse_channel(wire::In& in, Channel& c)
{
    c.id = in.u16();
    c.schema_id = in.u16();
    c.topic = in.str();
    c.message_encoding = in.str();
    c.metadata = in.string_map();
    return !in.bad;
}

bool parse_message(wire::In& in, Message& m)
{
    m.channel_id = in.u16();
    m.sequence = in.u32();
    m.log_time = in.u64();
    m.publish_time = in.u64();
    if (in.bad) {
        return false;
    }
    m.data.assign(in.here(), in.here() + in.left());
    return true;
}

}  // namespace

std::unique_ptr<Reader> Reader::open(const std::string& path, Status& status)
{
    std::unique_ptr<Reader> r(new Reader());
    r->path_ = path;
    r->fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (r->fd_ < 0) {
        status = base::Error(path + ": cannot open: " + std::strerror(errno));
        return nullptr;
    }
    struct stat st {};
    if (fstat(r->fd_, &st) != 0) {
        status = base::Error(path + ": cannot stat: " + std::strerror(errno));
        return nullptr;
    }
    r->file_size_ = static_cast<uint64_t>(st.st_size);
    unsigned char magic[8] = {};
    if (!r->read_at(0, magic, 8) || std::memcmp(magic, kMagic, 8) != 0) {
        status = base::Error(path + ": offset 0: not an MCAP file (no MCAP magic); is it a recording?");
        return nullptr;
    }
    // Header, right after the magic.
    unsigned char head[9];
    if (r->read_at(8, head, 9) && head[0] == wire::kHeader) {
        uint64_t len = 0;
        std::memcpy(&len, head + 1, 8);
        if (len < 1 << 20 && 17 + len <= r->file_size_) {
            std::vector<std::byte> content(len);
            r->read_at(17, content.data(), len);
            wire::In in(content.data(), content.size());
            r->summary_.profile = in.str();
            r->summary_.library = in.str();
        }
    } else {
        r->summary_.problems.push_back(path + ": offset 8: no header record after the magic");
    }
    if (!r->read_summary()) {
        r->scan_data_section();
    }
    status = {};
    return r;
}

Reader::~Reader()
{
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

bool Reader::read_at(uint64_t offset, void* buf, std::size_t n) const
{
    if (offset > file_size_ || n > file_size_ - offset) {
        return false;
    }
    auto* p = static_cast<char*>(buf);
    while (n > 0) {
        const ssize_t k = ::pread(fd_, p, n, static_cast<off_t>(offset));
        if (k < 0 && errno == EINTR) {
            continue;
        }
        if (k <= 0) {
            return false;
        }
        p += k;
        n -= static_cast<std::size_t>(k);
        offset += static_cast<uint64_t>(k);
    }
    return true;
}

bool Reader::read_summary()
{
    auto problem = [&](uint64_t at, const std::string& what) {
        summary_.problems.push_back(path_ + ": offset " + std::to_string(at) + ": " + what);
        return false;
    };
    if (file_size_ < 8 + kFooterRecord + 8) {
        return problem(file_size_, "file ends before a footer (truncated, or the recorder was killed); "
                                   "reading the data section as far as it is intact");
    }
    const uint64_t footer_at = file_size_ - 8 - kFooterRecord;
    unsigned char tail[kFooterRecord + 8];
    if (!read_at(footer_at, tail, sizeof tail)) {
        return problem(footer_at, "cannot read the footer");
    }
    uint64_t len = 0;
    std::memcpy(&len, tail + 1, 8);
    if (std::memcmp(tail + kFooterRecord, kMagic, 8) != 0 || tail[0] != wire::kFooter || len != 20) {
        return problem(file_size_, "no footer and closing magic (truncated, or the recorder was killed); "
                                   "reading the data section as far as it is intact");
    }
    uint64_t summary_start = 0, summary_offset_start = 0;
    uint32_t summary_crc = 0;
    std::memcpy(&summary_start, tail + 9, 8);
    std::memcpy(&summary_offset_start, tail + 17, 8);
    std::memcpy(&summary_crc, tail + 25, 4);
    if (summary_start == 0) {
        return false;  // a file without summary: scan it (not a problem)
    }
    if (summary_start < 8 || summary_start > footer_at ||
        (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
        return problem(footer_at, "footer points outside the file (summary_start " + std::to_string(summary_start) +
                                      ")");
    }
    std::vector<std::byte> s(footer_at + 1 + 8 + 16 - summary_start);
    if (!read_at(summary_start, s.data(), s.size())) {
        return problem(summary_start, "cannot read the summary");
    }
    if (summary_crc != 0 && crc32(s.data(), s.size()) != summary_crc) {
        return problem(summary_start, "summary CRC mismatch (stored " + hex(summary_crc) + ", computed " +
                                          hex(crc32(s.data(), s.size())) + "); reading the data section instead");
    }
    FileSummary found;
    found.profile = summary_.profile;
    found.library = summary_.library;
    found.problems = summary_.problems;
    const uint64_t end = (summary_offset_start != 0 ? summary_offset_start : footer_at) - summary_start;
    wire::In all(s.data(), static_cast<std::size_t>(end));
    bool have_stats = false;
    while (all.left() > 0) {
        const uint64_t at = summary_start + all.pos();
        const uint8_t op = all.u8();
        const uint64_t n = all.u64();
        wire::In in = all.sub(n);
        if (all.bad) {
            return problem(at, "summary record " + hex(op) + " runs past the summary section");
        }
        if (op == wire::kSchema) {
            Schema x;
            if (!parse_schema(in, x)) {
                return problem(at, "malformed schema record in the summary");
            }
            found.schemas[x.id] = x;
        } else if (op == wire::kChannel) {
            Channel x;
            if (!parse_channel(in, x)) {
                return problem(at, "malformed channel record in the summary");
            }
            found.channels[x.id] = x;
        } else if (op == wire::kStatistics) {
            Statistics& t = found.statistics;
            t.message_count = in.u64();
            t.schema_count = in.u16();
            t.channel_count = in.u32();
            t.attachment_count = in.u32();
            t.metadata_count = in.u32();
            t.chunk_count = in.u32();
            t.message_start_time = in.u64();
            t.message_end_time = in.u64();
            t.channel_message_counts = in.channel_map();
            if (in.bad) {
                return problem(at, "malformed statistics record in the summary");
            }
            have_stats = true;
        } else if (op == wire::kChunkIndex) {
            ChunkIndex c;
            c.message_start_time = in.u64();
            c.message_end_time = in.u64();
            c.chunk_start_offset = in.u64();
            c.chunk_length = in.u64();
            c.message_index_offsets = in.channel_map();
            c.message_index_length = in.u64();
            c.compression = in.str();
            c.compressed_size = in.u64();
            c.uncompressed_size = in.u64();
            if (in.bad || c.chunk_start_offset + c.chunk_length > summary_start) {
                return problem(at, "malformed chunk index in the summary");
            }
            found.chunks.push_back(std::move(c));
        }
    }
    if (!have_stats) {
        // Count from the chunks' message indexes would need them read; scan instead.
        return problem(summary_start, "summary has no statistics record; reading the data section instead");
    }
    found.has_summary = true;
    summary_ = std::move(found);
    return true;
}

void Reader::scan_data_section()
{
    summary_.has_summary = false;
    summary_.chunks.clear();
    Statistics& t = summary_.statistics;
    t = Statistics{};
    uint64_t pos = 8;
    std::vector<std::byte> content;
    while (pos < file_size_) {
        unsigned char head[9];
        if (!read_at(pos, head, 9)) {
            summary_.problems.push_back(path_ + ": offset " + std::to_string(pos) +
                                        ": file ends inside a record header; read up to here");
            break;
        }
        const uint8_t op = head[0];
        uint64_t len = 0;
        std::memcpy(&len, head + 1, 8);
        if (len > file_size_ - pos - 9) {
            summary_.problems.push_back(path_ + ": offset " + std::to_string(pos) + ": record " + hex(op) +
                                        " of " + std::to_string(len) + " bytes runs past the end of the file (" +
                                        std::to_string(file_size_) + " bytes): truncated; read up to here");
            break;
        }
        if (op == wire::kDataEnd || op == wire::kFooter) {
            break;
        }
        const uint64_t body = pos + 9;
        if (op == wire::kSchema || op == wire::kChannel || op == wire::kMessage || op == wire::kMetadata) {
            content.resize(len);
            read_at(body, content.data(), len);
            wire::In in(content.data(), content.size());
            if (op == wire::kSchema) {
                Schema x;
                if (parse_schema(in, x)) {
                    summary_.schemas[x.id] = x;
                }
            } else if (op == wire::kChannel) {
                Channel x;
                if (parse_channel(in, x)) {
                    summary_.channels[x.id] = x;
                }
            } else if (op == wire::kMetadata) {
                ++t.metadata_count;
            } else {
                Message m;
                if (parse_message(in, m)) {
                    loose_.push_back(std::move(m));
                }
            }
        } else if (op == wire::kChunk) {
            unsigned char ch[8 + 8 + 8 + 4 + 4 + 64] = {};
            const std::size_t k = static_cast<std::size_t>(std::min<uint64_t>(len, sizeof ch));
            read_at(body, ch, k);
            wire::In in(reinterpret_cast<const std::byte*>(ch), k);
            ChunkIndex c;
            c.message_start_time = in.u64();
            c.message_end_time = in.u64();
            c.uncompressed_size = in.u64();
            (void)in.u32();
            c.compression = in.str();
            c.compressed_size = in.u64();
            c.chunk_start_offset = pos;
            c.chunk_length = 9 + len;
            if (!in.bad) {
                summary_.chunks.push_back(std::move(c));
            } else {
                summary_.problems.push_back(path_ + ": offset " + std::to_string(pos) + ": malformed chunk header");
            }
        }
        pos = body + len;
    }
    // Count what can be read, so that `info` tells the truth about a damaged file.
    auto count = [&t](const Message& m) {
        if (t.message_count == 0) {
            t.message_start_time = t.message_end_time = m.log_time;
        }
        t.message_start_time = std::min(t.message_start_time, m.log_time);
        t.message_end_time = std::max(t.message_end_time, m.log_time);
        ++t.message_count;
        ++t.channel_message_counts[m.channel_id];
    };
    std::vector<ChunkIndex> good;
    for (const auto& c : summary_.chunks) {
        std::vector<Message> ms;
        std::string problem;
        if (!chunk_messages(c, ms, problem)) {
            summary_.problems.push_back(problem);
            continue;
        }
        good.push_back(c);
        for (const auto& m : ms) count(m);
    }
    for (const auto& m : loose_) count(m);
    summary_.chunks = std::move(good);
    t.chunk_count = static_cast<uint32_t>(summary_.chunks.size());
    t.schema_count = static_cast<uint16_t>(summary_.schemas.size());
    t.channel_count = static_cast<uint32_t>(summary_.channels.size());
}

// Makes room after `got` bytes of decompressed output, doubling up to `limit` (the chunk
// header's uncompressed size): a damaged header that claims gigabytes then costs only
// what the data really decompresses to.
static void grow_toward(std::vector<std::byte>& out, std::size_t got, uint64_t limit)
{
    if (got == out.size() && got < limit) {
        out.resize(static_cast<std::size_t>(std::min<uint64_t>(limit, std::max<uint64_t>(64 * 1024, 2 * uint64_t{got}))));
    }
}

bool Reader::chunk_messages(const ChunkIndex& ci, std::vector<Message>& out, std::string& problem)
{
    const std::string where = path_ + ": offset " + std::to_string(ci.chunk_start_offset) + ": chunk: ";
    if (ci.chunk_length < 9 || ci.chunk_length > (uint64_t{1} << 34)) {
        problem = where + "implausible length " + std::to_string(ci.chunk_length);
        return false;
    }
    if (ci.chunk_start_offset > file_size_ || ci.chunk_length > file_size_ - ci.chunk_start_offset) {
        problem = where + "runs past the end of the file";  // checked before the buffer is made
        return false;
    }
    std::vector<std::byte> rec(ci.chunk_length);
    if (!read_at(ci.chunk_start_offset, rec.data(), rec.size())) {
        problem = where + "cannot be read";
        return false;
    }
    wire::In all(rec.data(), rec.size());
    const uint8_t op = all.u8();
    wire::In in = all.sub(all.u64());
    if (op != wire::kChunk || all.bad) {
        problem = where + "not a chunk record (opcode " + hex(op) + ")";
        return false;
    }
    (void)in.u64();
    (void)in.u64();
    const uint64_t usize = in.u64();
    const uint32_t crc = in.u32();
    const std::string compression = in.str();
    wire::In payload = in.sub(in.u64());
    if (in.bad || usize > (uint64_t{1} << 34)) {
        problem = where + "malformed chunk header";
        return false;
    }
    std::vector<std::byte> records;
    if (compression.empty()) {
        records.assign(payload.here(), payload.here() + payload.left());
    } else if (compression == "zstd") {
        ZSTD_DCtx* dctx = ZSTD_createDCtx();
        ZSTD_inBuffer src{payload.here(), payload.left(), 0};
        std::size_t got = 0, rc = 1;
        while (rc != 0 || src.pos < src.size) {  // rc 0: a frame ended; more input: the next frame
            grow_toward(records, got, usize);
            ZSTD_outBuffer dst{records.data(), records.size(), got};
            const std::size_t src_before = src.pos;
            rc = ZSTD_decompressStream(dctx, &dst, &src);
            const bool progress = dst.pos != got || src.pos != src_before;  // none: output full or input cut
            got = dst.pos;
            if (ZSTD_isError(rc) || !progress) {
                break;
            }
        }
        ZSTD_freeDCtx(dctx);
        if (ZSTD_isError(rc) || rc != 0 || src.pos != src.size || got != usize) {
            problem = where + "zstd: " + (ZSTD_isError(rc) ? ZSTD_getErrorName(rc) : "size differs from the header") +
                      "; chunk skipped";
            return false;
        }
        records.resize(got);
    } else if (compression == "lz4") {
        LZ4F_dctx* dctx = nullptr;
        LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION);
        std::size_t got = 0, used = 0;
        std::size_t rc = 1;
        while (rc != 0 && !LZ4F_isError(rc) && used < payload.left()) {
            grow_toward(records, got, usize);
            std::size_t dst_size = records.size() - got;
            std::size_t src_size = payload.left() - used;
            rc = LZ4F_decompress(dctx, records.data() + got, &dst_size, payload.here() + used, &src_size, nullptr);
            got += dst_size;
            used += src_size;
            if (dst_size == 0 && src_size == 0) {
                break;
            }
        }
        LZ4F_freeDecompressionContext(dctx);
        if (LZ4F_isError(rc) || rc != 0 || got != usize) {
            problem = where + "lz4: " + (LZ4F_isError(rc) ? LZ4F_getErrorName(rc) : "incomplete frame") +
                      "; chunk skipped";
            return false;
        }
        records.resize(got);
    } else {
        problem = where + "unknown compression '" + compression + "'; chunk skipped";
        return false;
    }
    if (crc != 0 && crc32(records.data(), records.size()) != crc) {
        problem = where + "CRC mismatch (stored " + hex(crc) + ", computed " +
                  hex(crc32(records.data(), records.size())) + "): corrupt; chunk skipped";
        return false;
    }
    wire::In r(records.data(), records.size());
    while (r.left() > 0) {
        const uint8_t rop = r.u8();
        wire::In body = r.sub(r.u64());
        if (r.bad) {
            problem = where + "record inside the chunk runs past its end";
            return false;
        }
        if (rop == wire::kMessage) {
            Message m;
            if (!parse_message(body, m)) {
                problem = where + "malformed message record";
                return false;
            }
            out.push_back(std::move(m));
        } else if (rop == wire::kSchema) {
            Schema x;
            if (parse_schema(body, x)) {
                summary_.schemas.try_emplace(x.id, x);
            }
        } else if (rop == wire::kChannel) {
            Channel x;
            if (parse_channel(body, x)) {
                summary_.channels.try_emplace(x.id, x);
            }
        }
    }
    return true;
}

Status Reader::for_each_message(const MessageCallback& f)
{
    std::vector<ChunkIndex> chunks = summary_.chunks;
    std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
        return a.message_start_time < b.message_start_time;
    });
    std::vector<Message> loose = loose_;
    std::stable_sort(loose.begin(), loose.end(),
                     [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    std::size_t next_loose = 0;
    Status result;
    std::size_t i = 0;
    while (i < chunks.size() || next_loose < loose.size()) {
        // A group of chunks whose time ranges overlap is merged as one.
        std::vector<Message> group;
        uint64_t group_end = 0;
        const bool loose_only = i >= chunks.size();
        if (!loose_only) {
            group_end = chunks[i].message_end_time;
            std::size_t j = i;
            while (j < chunks.size() && (j == i || chunks[j].message_start_time <= group_end)) {
                group_end = std::max(group_end, chunks[j].message_end_time);
                std::string problem;
                if (!chunk_messages(chunks[j], group, problem)) {
                    if (std::find(summary_.problems.begin(), summary_.problems.end(), problem) ==
                        summary_.problems.end()) {
                        summary_.problems.push_back(problem);
                    }
                    result = base::Error(problem);
                }
                ++j;
            }
            i = j;
        } else {
            group_end = UINT64_MAX;
        }
        while (next_loose < loose.size() && loose[next_loose].log_time <= group_end) {
            group.push_back(std::move(loose[next_loose++]));
        }
        std::stable_sort(group.begin(), group.end(),
                         [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
        for (const auto& m : group) {
            if (!f(m)) {
                return result;
            }
        }
    }
    return result;
}

}  // namespace pbi::record
