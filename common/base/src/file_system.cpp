#include "base/file_system.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace pbi::base {

namespace {

Error failure(const std::string& path, const char* what, int err)
{
    return Error(path + ": " + what + ": " + std::strerror(err));
}

std::string parent_of(const std::string& path)
{
    const std::filesystem::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : ".";
}

// Writes all of `data` to `fd`, retrying on EINTR and on short writes.
Status write_all(int fd, const std::string& path, std::string_view data)
{
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            return failure(path, "write failed", errno);
        }
        done += static_cast<std::size_t>(n);
    }
    return {};
}

Status sync_path(const std::string& path, int flags, const char* what)
{
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
    if (fd < 0) return failure(path, "cannot open to fsync", errno);
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) return failure(path, what, err);
    return {};
}

class PosixFileSystem : public FileSystem {
public:
    Status write_file(const std::string& path, std::string_view data) override
    {
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) return failure(path, "cannot create", errno);
        Status s = write_all(fd, path, data);
        if (::close(fd) != 0 && s) s = failure(path, "close failed", errno);
        return s;
    }
    Status sync_file(const std::string& path) override { return sync_path(path, O_RDONLY, "fsync failed"); }
    Status rename(const std::string& from, const std::string& to) override
    {
        if (::rename(from.c_str(), to.c_str()) != 0) {
            return failure(to, ("rename from " + std::filesystem::path(from).filename().string() + " failed").c_str(),
                           errno);
        }
        return {};
    }
    Status sync_dir(const std::string& dir) override
    {
        return sync_path(dir, O_RDONLY | O_DIRECTORY, "fsync of the directory failed");
    }
    Status remove(const std::string& path) override
    {
        if (::unlink(path.c_str()) != 0 && errno != ENOENT) return failure(path, "cannot remove", errno);
        return {};
    }
    Expected<std::optional<std::string>> read_file(const std::string& path) override
    {
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) {
            if (errno == ENOENT) return std::optional<std::string>();
            return failure(path, "cannot open", errno);
        }
        std::string out;
        char buf[1 << 16];
        for (;;) {
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0) {
                if (errno == EINTR) continue;
                const int err = errno;
                ::close(fd);
                return failure(path, "cannot read", err);
            }
            if (n == 0) break;
            out.append(buf, static_cast<std::size_t>(n));
        }
        ::close(fd);
        return std::optional<std::string>(std::move(out));
    }
    Expected<std::vector<std::string>> list(const std::string& dir) override
    {
        std::vector<std::string> names;
        DIR* d = ::opendir(dir.c_str());
        if (d == nullptr) {
            if (errno == ENOENT) return names;
            return failure(dir, "cannot list", errno);
        }
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") names.push_back(name);
        }
        ::closedir(d);
        return names;
    }
};

}  // namespace

FileSystem& posix_file_system()
{
    static PosixFileSystem fs;
    return fs;
}

Status replace_file(FileSystem& fs, const std::string& path, std::string_view data)
{
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    Status s = fs.write_file(tmp, data);
    if (s) s = fs.sync_file(tmp);
    if (s) s = fs.rename(tmp, path);
    if (!s) {
        (void)fs.remove(tmp);  // the old contents stay; the failure named is the first one
        return s;
    }
    return fs.sync_dir(parent_of(path));
}

Status remove_stale_temporaries(FileSystem& fs, const std::string& path)
{
    const std::string dir = parent_of(path);
    const std::string prefix = std::filesystem::path(path).filename().string() + ".tmp.";
    auto names = fs.list(dir);
    if (!names) return names.error();
    for (const std::string& name : *names) {
        if (name.rfind(prefix, 0) == 0) {
            if (Status s = fs.remove((std::filesystem::path(dir) / name).string()); !s) return s;
        }
    }
    return {};
}

bool FaultyFileSystem::fire(Fault f)
{
    if (armed_ != f) return false;
    armed_ = Fault::kNone;
    ++fired_;
    return true;
}

Status FaultyFileSystem::write_file(const std::string& path, std::string_view data)
{
    if (fire(Fault::kShortWrite)) {
        (void)posix_file_system().write_file(path, data.substr(0, data.size() / 2));
        return failure(path, "write failed", ENOSPC);
    }
    return posix_file_system().write_file(path, data);
}

Status FaultyFileSystem::sync_file(const std::string& path)
{
    if (fire(Fault::kFailedSync)) return failure(path, "fsync failed", EIO);
    return posix_file_system().sync_file(path);
}

Status FaultyFileSystem::rename(const std::string& from, const std::string& to)
{
    if (fire(Fault::kCrashBeforeRename)) throw SimulatedCrash{to};
    if (fire(Fault::kFailedRename)) return failure(to, "rename failed", EXDEV);
    return posix_file_system().rename(from, to);
}

}  // namespace pbi::base
