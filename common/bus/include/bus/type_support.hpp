// The vendor-neutral description of a topic type: how to make, serialize and key a
// sample of it. Every backend carries the same CDR bytes (XCDR1, the encoding both
// Fast DDS and Cyclone DDS use for @final types), produced by the fastddsgen types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <pbi_idl/pbi_reflect.hpp>

namespace pbi::bus {

struct TypeOps {
    const char* type_name;          // IDL scoped name, e.g. "pbi::msg::RobotState"
    std::size_t max_cdr_size;       // fastddsgen's bound (unbounded sequences count 100)
    bool has_key;
    std::size_t key_max_cdr_size;
    void* (*create)();
    void (*destroy)(void*);
    void (*assign)(void* dst, const void* src);
    std::size_t (*cdr_size)(const void*);
    void (*serialize)(const void*, eprosima::fastcdr::Cdr&);
    void (*deserialize)(void*, eprosima::fastcdr::Cdr&);
    void (*serialize_key)(const void*, eprosima::fastcdr::Cdr&);
};

template <class T>
const TypeOps& type_ops()
{
    static const TypeOps ops{
        msg::TypeName<T>::value,
        T::getMaxCdrSerializedSize(),
        T::isKeyDefined(),
        T::getKeyMaxCdrSerializedSize(),
        [] { return static_cast<void*>(new T()); },
        [](void* p) { delete static_cast<T*>(p); },
        [](void* d, const void* s) { *static_cast<T*>(d) = *static_cast<const T*>(s); },
        [](const void* p) { return T::getCdrSerializedSize(*static_cast<const T*>(p)); },
        [](const void* p, eprosima::fastcdr::Cdr& cdr) { static_cast<const T*>(p)->serialize(cdr); },
        [](void* p, eprosima::fastcdr::Cdr& cdr) { static_cast<T*>(p)->deserialize(cdr); },
        [](const void* p, eprosima::fastcdr::Cdr& cdr) { static_cast<const T*>(p)->serializeKey(cdr); },
    };
    return ops;
}

// A sample of a type known only by its TypeOps, owned: made on construction, destroyed
// with this object (tools that treat every topic alike).
struct OwnedSample {
    explicit OwnedSample(const TypeOps& o) : ops(o), data(o.create()) {}
    ~OwnedSample() { ops.destroy(data); }
    OwnedSample(const OwnedSample&) = delete;
    OwnedSample& operator=(const OwnedSample&) = delete;
    const TypeOps& ops;
    void* const data;
};

constexpr std::size_t kEncapsulationSize = 4;

// Serialized size of a sample including the 4-byte encapsulation header.
inline std::size_t encoded_size(const TypeOps& ops, const void* sample)
{
    return ops.cdr_size(sample) + kEncapsulationSize;
}

// Writes encapsulation + CDR into buf; returns the bytes written, 0 if cap is too small.
std::size_t encode(const TypeOps& ops, const void* sample, char* buf, std::size_t cap);

// Reads encapsulation + CDR. Returns false, leaving `sample` unspecified, on malformed
// or truncated data; never throws.
bool decode(const TypeOps& ops, void* sample, const char* buf, std::size_t len) noexcept;

// Reads as much of a sample as `buf` holds, e.g. a key-only payload: PBI types put their
// key fields first. False when not even the encapsulation header is there.
bool decode_prefix(const TypeOps& ops, void* sample, const char* buf, std::size_t len) noexcept;

// The key serialized big-endian, as DDS key hashes are computed from.
std::vector<char> encode_key(const TypeOps& ops, const void* sample);

// The key fields alone as a payload (encapsulation + CDR), as a dispose carries them.
std::vector<unsigned char> encode_key_payload(const TypeOps& ops, const void* sample);

}  // namespace pbi::bus
