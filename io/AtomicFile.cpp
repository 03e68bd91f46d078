#include "io/AtomicFile.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace cgdem::io {

namespace {

std::string osReason(int errorNumber) { return std::strerror(errorNumber); }

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what, int errorNumber) {
    throw OutputError(fmt::format("{}: {}: {}", path.string(), what, osReason(errorNumber)));
}

// Closes the descriptor and removes the temp file unless released, so every early exit (including an
// exception thrown by a caller's writer) cleans up after itself.
class TempFile {
public:
    explicit TempFile(const std::filesystem::path& finalPath) : finalPath_(finalPath) {
        // Hidden, unique per process and call: concurrent writers of the same final name never share a
        // temp file, and a leftover from a killed run is recognisable by its name.
        static std::atomic<unsigned> counter{0};
        const std::filesystem::path folder = finalPath.has_parent_path() ? finalPath.parent_path() : ".";
        tempPath_ = folder / fmt::format(".{}.tmp{}-{}", finalPath.filename().string(), ::getpid(), counter++);
        descriptor_ = ::open(tempPath_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (descriptor_ < 0) fail(finalPath_, fmt::format("cannot create temporary file '{}'", tempPath_.string()), errno);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    ~TempFile() {
        if (descriptor_ >= 0) ::close(descriptor_);
        if (!committed_) ::unlink(tempPath_.c_str());
    }

    const std::filesystem::path& path() const { return tempPath_; }

    void write(std::string_view contents) {
        const char* data = contents.data();
        std::size_t remaining = contents.size();
        while (remaining > 0) {
            const ssize_t written = ::write(descriptor_, data, remaining);
            if (written < 0) {
                if (errno == EINTR) continue;
                fail(finalPath_, "write failed", errno);
            }
            data += written;
            remaining -= static_cast<std::size_t>(written);
        }
    }

    // The writer callback wrote through its own descriptor; reopen so fsync covers its data too.
    void reopenAfterExternalWrite() {
        ::close(descriptor_);
        descriptor_ = ::open(tempPath_.c_str(), O_RDONLY | O_CLOEXEC);
        if (descriptor_ < 0) fail(finalPath_, fmt::format("temporary file '{}' vanished", tempPath_.string()), errno);
    }

    void commit() {
        // fsync reports delayed write errors (ENOSPC, EIO) that write() may not have seen yet.
        if (::fsync(descriptor_) != 0) fail(finalPath_, "fsync failed", errno);
        const int descriptor = descriptor_;
        descriptor_ = -1;
        if (::close(descriptor) != 0) fail(finalPath_, "close failed", errno);
        if (::rename(tempPath_.c_str(), finalPath_.c_str()) != 0) fail(finalPath_, "rename failed", errno);
        committed_ = true;
        syncFolder();
    }

private:
    void syncFolder() const {
        const std::filesystem::path folder = finalPath_.has_parent_path() ? finalPath_.parent_path() : ".";
        const int folderDescriptor = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (folderDescriptor < 0) return;   // the file is complete under its name; only durability is at stake
        const int result = ::fsync(folderDescriptor);
        const int errorNumber = errno;
        ::close(folderDescriptor);
        // Some file systems do not support fsync on folders (EINVAL); anything else is a real I/O error.
        if (result != 0 && errorNumber != EINVAL) fail(finalPath_, "fsync of the folder failed", errorNumber);
    }

    std::filesystem::path finalPath_;
    std::filesystem::path tempPath_;
    int descriptor_ = -1;
    bool committed_ = false;
};

} // namespace

void createOutputFolder(const std::filesystem::path& folder, std::string_view what) {
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (!error && !std::filesystem::is_directory(folder, error))
        error = std::make_error_code(std::errc::not_a_directory);
    if (error) throw OutputError(fmt::format("{}: cannot create the {}: {}", folder.string(), what, error.message()));
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
    TempFile temp(path);
    temp.write(contents);
    temp.commit();
}

void writeFileAtomicallyWith(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& tempPath)>& writeTemp) {
    TempFile temp(path);
    writeTemp(temp.path());
    temp.reopenAfterExternalWrite();
    temp.commit();
}

} // namespace cgdem::io
