#pragma once

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "record/mcap.hpp"

namespace pbi::record::test {

// A fresh directory under /tmp for this test process.
inline std::filesystem::path temp_dir(const std::string& name)
{
    auto d = std::filesystem::temp_directory_path() / ("pbi-record-" + name + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

inline std::vector<unsigned char> slurp(const std::filesystem::path& p)
{
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
}

inline void spit(const std::filesystem::path& p, const std::vector<unsigned char>& b)
{
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

template <class T>
T le(const std::vector<unsigned char>& b, std::size_t at)
{
    T v{};
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}

// The payload of message i: deterministic, with a length that varies.
inline std::vector<std::byte> payload(uint32_t i)
{
    std::vector<std::byte> d(16 + i % 37);
    for (std::size_t k = 0; k < d.size(); ++k) {
        d[k] = static_cast<std::byte>((i * 31 + k * 7) & 0xFF);
    }
    return d;
}

inline std::vector<Message> read_all(Reader& r, Status* status = nullptr)
{
    std::vector<Message> all;
    Status st = r.for_each_message([&](const Message& m) {
        all.push_back(m);
        return true;
    });
    if (status) {
        *status = st;
    }
    return all;
}

}  // namespace pbi::record::test
