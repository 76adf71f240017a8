// Little-endian primitives of MCAP records: an appender and a bounds-checked cursor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace pbi::record::wire {

enum Op : uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kAttachment = 0x09,
    kAttachmentIndex = 0x0A,
    kStatistics = 0x0B,
    kMetadata = 0x0C,
    kMetadataIndex = 0x0D,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

class Out {
public:
    explicit Out(std::vector<std::byte>& b) : b_(b) {}
    template <class T>
    void num(T v)
    {
        const std::size_t at = b_.size();
        b_.resize(at + sizeof v);
        std::memcpy(b_.data() + at, &v, sizeof v);  // little-endian host
    }
    void u8(uint8_t v) { num(v); }
    void u16(uint16_t v) { num(v); }
    void u32(uint32_t v) { num(v); }
    void u64(uint64_t v) { num(v); }
    void raw(const void* p, std::size_t n)
    {
        const std::size_t at = b_.size();
        b_.resize(at + n);
        if (n > 0) {
            std::memcpy(b_.data() + at, p, n);
        }
    }
    void str(const std::string& s)
    {
        u32(static_cast<uint32_t>(s.size()));
        raw(s.data(), s.size());
    }
    void string_map(const std::map<std::string, std::string>& m)
    {
        const std::size_t len_at = begin_len32();
        for (const auto& [k, v] : m) {
            str(k);
            str(v);
        }
        end_len32(len_at);
    }
    // A uint32 byte length to be filled in by end_len32.
    std::size_t begin_len32()
    {
        u32(0);
        return b_.size();
    }
    void end_len32(std::size_t at)
    {
        const auto n = static_cast<uint32_t>(b_.size() - at);
        std::memcpy(b_.data() + at - 4, &n, 4);
    }
    // Opcode and a uint64 record length to be filled in by end_record.
    std::size_t begin_record(uint8_t op)
    {
        u8(op);
        u64(0);
        return b_.size();
    }
    void end_record(std::size_t at)
    {
        const uint64_t n = b_.size() - at;
        std::memcpy(b_.data() + at - 8, &n, 8);
    }
    std::size_t size() const { return b_.size(); }

private:
    std::vector<std::byte>& b_;
};

// Reads fields from a record's content; any read past the end sets `bad` and yields 0/"".
class In {
public:
    In(const std::byte* p, std::size_t n) : p_(p), n_(n) {}
    template <class T>
    T num()
    {
        T v{};
        if (!need(sizeof v)) {
            return v;
        }
        std::memcpy(&v, p_ + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    uint8_t u8() { return num<uint8_t>(); }
    uint16_t u16() { return num<uint16_t>(); }
    uint32_t u32() { return num<uint32_t>(); }
    uint64_t u64() { return num<uint64_t>(); }
    std::string str()
    {
        const uint32_t len = u32();
        if (!need(len)) {
            return {};
        }
        std::string s(reinterpret_cast<const char*>(p_ + at_), len);
        at_ += len;
        return s;
    }
    std::map<std::string, std::string> string_map()
    {
        std::map<std::string, std::string> m;
        const uint32_t len = u32();
        if (!need(len)) {
            return m;
        }
        In sub(p_ + at_, len);
        while (!sub.bad && sub.left() > 0) {
            std::string k = sub.str();
            m[k] = sub.str();
        }
        bad = bad || sub.bad;
        at_ += len;
        return m;
    }
    // A sub-range of `len` bytes (e.g. an array's or chunk's contents).
    In sub(uint64_t len)
    {
        if (!need(len)) {
            return In(p_, 0);
        }
        In s(p_ + at_, static_cast<std::size_t>(len));
        at_ += static_cast<std::size_t>(len);
        return s;
    }
    // A Map<uint16, uint64>: channel id to a message count or an index offset.
    std::map<uint16_t, uint64_t> channel_map()
    {
        std::map<uint16_t, uint64_t> m;
        In s = sub(u32());
        while (!s.bad && s.left() > 0) {
            const uint16_t ch = s.u16();
            m[ch] = s.u64();
        }
        bad = bad || s.bad;
        return m;
    }
    const std::byte* here() const { return p_ + at_; }
    std::size_t left() const { return n_ - at_; }
    std::size_t pos() const { return at_; }
    bool bad = false;

private:
    bool need(uint64_t k)
    {
        if (bad || k > n_ - at_) {
            bad = true;
            return false;
        }
        return true;
    }
    const std::byte* p_;
    std::size_t n_;
    std::size_t at_ = 0;
};

}  // namespace pbi::record::wire
