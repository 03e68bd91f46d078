#include "mesh/ChildProcess.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define CGDEM_SANITIZER_RUNTIME 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CGDEM_SANITIZER_RUNTIME 1
#endif
#ifdef CGDEM_SANITIZER_RUNTIME
#include <sanitizer/common_interface_defs.h>
#endif

namespace cgdem::mesh {
namespace {

// The answer on the pipe: one kind byte, the payload length (8 bytes, native order: same machine), the
// payload. A child that dies part-way leaves fewer bytes than announced.
constexpr char valueTag = 'V', inputErrorTag = 'I', failureTag = 'F';

bool writeAll(int fd, const char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t written = ::write(fd, data, size);
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) return false;
        data += written;
        size -= static_cast<std::size_t>(written);
    }
    return true;
}

// The child's address space now (VmSize, the first field of /proc/self/statm, in pages): a sanitizer
// build reserves terabytes of shadow memory up front, so the limit is set relative to it.
std::uint64_t currentAddressSpace() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    if (!(statm >> pages)) return 0;
    return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

// noexcept: an exception that escaped (a message copy failing under the memory limit) would unwind into
// the parent's code in the child; it terminates the child instead, which the parent reports.
[[noreturn]] void runChild(int fd, const std::function<std::string()>& task, std::uint64_t memoryBudgetBytes,
                           pid_t parent) noexcept {
    // A child whose parent is gone (killed by a batch scheduler) stops instead of meshing on as an orphan.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(5);
#ifdef CGDEM_SANITIZER_RUNTIME
    // A fuzzer's death callback writes the input as a crash of its own process; a crash here is the child's,
    // which the parent turns into an InputError.
    __sanitizer_set_death_callback(nullptr);
#endif
    if (const int devNull = ::open("/dev/null", O_WRONLY); devNull >= 0) {
        ::dup2(devNull, STDOUT_FILENO);
        ::close(devNull);
    }
    if (memoryBudgetBytes > 0) {
        rlimit limit{};
        if (const std::uint64_t now = currentAddressSpace(); now > 0 && ::getrlimit(RLIMIT_AS, &limit) == 0) {
            // Only ever lowered: a limit the parent runs under (ulimit -v) stays in force.
            const auto wanted = static_cast<rlim_t>(now + memoryBudgetBytes);
            if (limit.rlim_cur == RLIM_INFINITY || wanted < limit.rlim_cur) limit.rlim_cur = wanted;
            ::setrlimit(RLIMIT_AS, &limit);
        }
    }
    char tag = valueTag;
    std::string payload;
    try {
        payload = task();
    } catch (const InputError& error) {
        tag = inputErrorTag;
        payload = error.what();
    } catch (const std::exception& error) {
        tag = failureTag;
        payload = error.what();
    } catch (...) {
        tag = failureTag;
        payload = "unknown exception";
    }
    const std::uint64_t length = payload.size();
    char header[1 + sizeof(length)];
    header[0] = tag;
    std::memcpy(header + 1, &length, sizeof(length));
    const bool sent = writeAll(fd, header, sizeof(header)) && writeAll(fd, payload.data(), payload.size());
    ::_exit(sent ? 0 : 3);
}

std::string describeDeath(int status) {
    if (WIFSIGNALED(status)) {
        const int signal = WTERMSIG(status);
        const char* name = ::strsignal(signal);
        return fmt::format("signal {} ({})", signal, name ? name : "unknown");
    }
    if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
    return fmt::format("wait status {}", status);
}

} // namespace

std::uint64_t defaultChildMemoryBudget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return std::uint64_t{8} << 30;
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize) / 2;
}

ChildOutcome runInChildProcess(const std::function<std::string()>& task, std::uint64_t memoryBudgetBytes) {
    // One child at a time: a fork on another thread between pipe2 and closing the write end would hand
    // that end to the other child (close-on-exec does not act without an exec), and this parent would
    // wait for EOF until that child ended too.
    static std::mutex forking;
    const std::lock_guard<std::mutex> lock(forking);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
        throw std::runtime_error(fmt::format("cannot create a pipe for a child process: {}", std::strerror(errno)));
    std::fflush(nullptr);   // nothing buffered in the parent is written twice by the child
    const pid_t parent = ::getpid();
    const pid_t child = ::fork();
    if (child < 0) {
        const int error = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        throw std::runtime_error(fmt::format("cannot start a child process: {}", std::strerror(error)));
    }
    if (child == 0) {
        ::close(fds[0]);
        runChild(fds[1], task, memoryBudgetBytes, parent);
    }
    ::close(fds[1]);
    int status = 0;
    auto reap = [&] {
        while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
        }
    };
    std::string answer;
    try {
        char buffer[1 << 16];
        for (;;) {
            const ssize_t got = ::read(fds[0], buffer, sizeof(buffer));
            if (got < 0 && errno == EINTR) continue;
            if (got <= 0) break;
            answer.append(buffer, static_cast<std::size_t>(got));
        }
    } catch (...) {   // no memory for the answer: the child is stopped and reaped, not left blocked in write
        ::close(fds[0]);
        ::kill(child, SIGKILL);
        reap();
        throw;
    }
    ::close(fds[0]);
    reap();

    ChildOutcome outcome;
    std::uint64_t length = 0;
    const bool exitedCleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (answer.size() >= 1 + sizeof(length)) std::memcpy(&length, answer.data() + 1, sizeof(length));
    if (!exitedCleanly || answer.size() < 1 + sizeof(length) || answer.size() - 1 - sizeof(length) != length) {
        outcome.kind = ChildOutcome::Kind::Died;
        outcome.death = exitedCleanly ? "an incomplete answer" : describeDeath(status);
        return outcome;
    }
    outcome.kind = answer[0] == valueTag        ? ChildOutcome::Kind::Value
                   : answer[0] == inputErrorTag ? ChildOutcome::Kind::InputError
                                                : ChildOutcome::Kind::Failure;
    outcome.payload = answer.substr(1 + sizeof(length));
    return outcome;
}

} // namespace cgdem::mesh
