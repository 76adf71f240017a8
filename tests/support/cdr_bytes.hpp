// The CDR bytes the bus writes for a sample, to compare with what a recording holds:
//   EXPECT_EQ(recorded[i], example_bytes<msg::TaskRequest>(i));   // msg::make_example(i)
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <pbi_idl/pbi_reflect.hpp>

#include "bus/type_support.hpp"

namespace pbi::testing {

template <class T>
std::vector<std::byte> cdr_bytes(const T& sample)
{
    const auto& ops = bus::type_ops<T>();
    std::vector<std::byte> b(bus::encoded_size(ops, &sample));
    b.resize(bus::encode(ops, &sample, reinterpret_cast<char*>(b.data()), b.size()));
    return b;
}

// The bytes of msg::make_example<T>(seed), the sample every test tool publishes for `seed`.
template <class T>
std::vector<std::byte> example_bytes(uint32_t seed)
{
    return cdr_bytes(msg::make_example<T>(seed));
}

}  // namespace pbi::testing
