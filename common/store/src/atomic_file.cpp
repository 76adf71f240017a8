#include "store/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace pbi::store {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const fs::path& path, const std::string& what, int err)
{
    throw StoreError(path.string() + ": " + what + ": " + std::strerror(err));
}

void fsync_fd(int fd, const fs::path& path, const char* what)
{
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        fail(path, what, err);
    }
}
}  // namespace

void write_file_atomically(const fs::path& path, std::string_view data)
{
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        fail(tmp, "cannot create", errno);
    }
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            const int err = errno;
            ::close(fd);
            ::unlink(tmp.c_str());
            fail(tmp, "write failed", err);
        }
        done += static_cast<std::size_t>(n);
    }
    fsync_fd(fd, tmp, "fsync failed");
    ::close(fd);
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        fail(path, "rename from " + tmp.filename().string() + " failed", err);
    }
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
        fail(dir, "cannot open directory to fsync", errno);
    }
    fsync_fd(dfd, dir, "fsync of the directory failed");
    ::close(dfd);
}

std::string read_file(const fs::path& path, bool& exists)
{
    std::ifstream in(path, std::ios::binary);
    exists = static_cast<bool>(in);
    if (!exists) {
        if (fs::exists(path)) {
            throw StoreError(path.string() + ": cannot read");
        }
        return {};
    }
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void remove_stale_temporaries(const fs::path& path)
{
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string prefix = path.filename().string() + ".tmp.";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) == 0) {
            fs::remove(e.path(), ec);
        }
    }
}

}  // namespace pbi::store
