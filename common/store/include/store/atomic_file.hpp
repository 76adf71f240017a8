// Replacing a file so that a crash (kill -9, power loss after the fsyncs) at any moment
// leaves either the old contents or the new, never a mix or nothing:
//   write <path>.tmp.<pid>, fsync it, rename it over <path>, fsync the directory.
//   store::write_file_atomically("library.pb", bytes);   // throws StoreError
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pbi::store {

// Every store failure; the message names the file and what went wrong.
class StoreError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::filesystem::path& path, std::string_view data);

// The whole file; an empty string and `exists = false` when it is absent.
std::string read_file(const std::filesystem::path& path, bool& exists);

// Removes leftovers "<path>.tmp.*" of writers that died before their rename.
void remove_stale_temporaries(const std::filesystem::path& path);

}  // namespace pbi::store
