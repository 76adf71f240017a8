#include "bus/type_support.hpp"

#include <algorithm>

namespace pbi::bus {

using eprosima::fastcdr::Cdr;
using eprosima::fastcdr::FastBuffer;

std::size_t encode(const TypeOps& ops, const void* sample, char* buf, std::size_t cap)
{
    FastBuffer fb(buf, cap);
    Cdr cdr(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    try {
        cdr.serialize_encapsulation();
        ops.serialize(sample, cdr);
    } catch (const eprosima::fastcdr::exception::Exception&) {
        return 0;  // the buffer is too small
    }
    return cdr.getSerializedDataLength();
}

namespace {
// `prefix`: a payload that ends early is fine, the fields before its end are read.
bool decode_impl(const TypeOps& ops, void* sample, const char* buf, std::size_t len, bool prefix) noexcept
{
    if (len < kEncapsulationSize) {
        return false;
    }
    // Fast CDR reads from a non-const buffer but does not write to it.
    FastBuffer fb(const_cast<char*>(buf), len);
    Cdr cdr(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    try {
        cdr.read_encapsulation();
        ops.deserialize(sample, cdr);
    } catch (const eprosima::fastcdr::exception::Exception&) {
        return prefix;  // truncated, or a length field larger than the data
    } catch (const std::exception&) {
        return false;  // a corrupt sequence length asked for more memory than exists
    }
    return true;
}
}  // namespace

bool decode(const TypeOps& ops, void* sample, const char* buf, std::size_t len) noexcept
{
    return decode_impl(ops, sample, buf, len, false);
}

bool decode_prefix(const TypeOps& ops, void* sample, const char* buf, std::size_t len) noexcept
{
    return decode_impl(ops, sample, buf, len, true);
}

std::vector<unsigned char> encode_key_payload(const TypeOps& ops, const void* sample)
{
    std::vector<char> buf(std::max<std::size_t>(16, ops.cdr_size(sample)) + 8 + kEncapsulationSize, 0);
    FastBuffer fb(buf.data(), buf.size());
    Cdr cdr(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    cdr.serialize_encapsulation();
    ops.serialize_key(sample, cdr);
    return std::vector<unsigned char>(buf.begin(), buf.begin() + static_cast<long>(cdr.getSerializedDataLength()));
}

std::vector<char> encode_key(const TypeOps& ops, const void* sample)
{
    // The key is part of the sample, so the sample's size bounds it (a key string may be
    // longer than fastddsgen's 255-character bound).
    std::vector<char> buf(std::max<std::size_t>(16, ops.cdr_size(sample)) + 8, 0);
    FastBuffer fb(buf.data(), buf.size());
    Cdr cdr(fb, Cdr::BIG_ENDIANNESS);
    ops.serialize_key(sample, cdr);
    buf.resize(cdr.getSerializedDataLength());
    return buf;
}

}  // namespace pbi::bus
