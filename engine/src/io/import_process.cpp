// import_process.cpp — the protocol between loadMesh and the gz_import program (both sides).
#include "io/import_process.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <string_view>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#if defined(__SANITIZE_ADDRESS__)
#define GZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GZ_ASAN 1
#endif
#endif

namespace gz::io {

std::string oneLine(std::string s) {
    std::replace_if(
        s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

} // namespace gz::io

namespace gz::io::importer {
namespace {

constexpr std::array<char, 8> kMagic = {'G', 'Z', 'I', 'M', 'P', 'O', 'R', '2'};
enum class Status : uint32_t { Mesh = 1, Error = 2 };

struct ReplyHeader {
    std::array<char, 8> magic = kMagic;
    Status status = Status::Error;
    uint32_t messageBytes = 0;
    uint64_t vertices = 0;
    uint64_t indices = 0;
    uint32_t primitive = 0; // gz::Primitive
    uint32_t warnings = 0;  // WarningRecords after the header
};
static_assert(sizeof(ReplyHeader) == kReplyHeaderBytes && offsetof(ReplyHeader, vertices) == 16 &&
              offsetof(ReplyHeader, indices) == 24);

struct WarningRecord {
    uint32_t kind = 0; // ImportWarning::Kind
    uint32_t zero = 0;
    uint64_t count = 0;
};
static_assert(sizeof(WarningRecord) == 16);
// One per kind.
constexpr uint32_t kWarningKinds = uint32_t(ImportWarning::Kind::NormalsGenerated) + 1;

// Error messages longer than this are cut (they are one line for a person to read).
constexpr uint32_t kMaxMessage = 4096;
constexpr size_t kBytesPerVertex = 10 * sizeof(float);

bool writeAll(int fd, const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= size_t(n);
    }
    return true;
}

template <class T> bool writeArray(int fd, const std::vector<T>& v) {
    return writeAll(fd, v.data(), v.size() * sizeof(T));
}

// --- The parent's reading -------------------------------------------------------------------

using Clock = std::chrono::steady_clock;

enum class Read { Done, End, Timeout };

// Reads exactly `size` bytes unless the pipe ends first or the deadline passes.
Read readAll(int fd, void* data, size_t size, Clock::time_point deadline) {
    char* p = static_cast<char*>(data);
    while (size > 0) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0) return Read::Timeout;
        pollfd pfd{fd, POLLIN, 0};
        const int ready = ::poll(&pfd, 1, int(std::min<int64_t>(left.count(), 1 << 30)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready < 0) return Read::End;
        if (ready == 0) return Read::Timeout;
        const ssize_t n = ::read(fd, p, size);
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (n <= 0) return Read::End;
        p += n;
        size -= size_t(n);
    }
    return Read::Done;
}

// A started gz_import: killed (if still running) and reaped however the parent leaves. Held
// by a pidfd where the kernel has them (Linux 5.3), so that neither a signal nor the wait can
// reach another process should someone else reap the child, and so that its exit can be
// awaited under the deadline.
class Child {
  public:
    Child(pid_t pid, int fd) : pid_(pid), pidfd_(openPidfd(pid)), fd_(fd) {}
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child() {
        if (fd_ >= 0) ::close(fd_);
        if (pid_ > 0) {
            kill();
            siginfo_t info;
            reap(info);
        }
        if (pidfd_ >= 0) ::close(pidfd_);
    }
    int fd() const { return fd_; }
    void kill() {
#ifdef SYS_pidfd_send_signal
        if (pidfd_ >= 0) {
            ::syscall(SYS_pidfd_send_signal, pidfd_, SIGKILL, nullptr, 0);
            return;
        }
#endif
        ::kill(pid_, SIGKILL);
    }
    // How the child ended. `known` is false when that cannot be told (the caller's process
    // reaps children itself, as with SIGCHLD ignored).
    struct Ended {
        bool known = false, late = false;
        int exitCode = -1, signal = 0;
    };
    // Closes the pipe and waits for the child to end, killing it at the deadline (`late`).
    Ended wait(Clock::time_point deadline) {
        ::close(fd_);
        fd_ = -1;
        Ended ended;
        ended.late = !exitsBy(deadline);
        if (ended.late) kill();
        siginfo_t info{};
        if (reap(info)) {
            ended.known = true;
            if (info.si_code == CLD_EXITED)
                ended.exitCode = info.si_status;
            else
                ended.signal = info.si_status;
        }
        pid_ = 0;
        return ended;
    }
    // Kills the child and waits for it (a deadline already passed).
    void end() { wait(Clock::now()); }

  private:
    static int openPidfd(pid_t pid) {
#ifdef SYS_pidfd_open
        return int(::syscall(SYS_pidfd_open, pid, 0));
#else
        return -1;
#endif
    }
    // Whether the child has ended (or cannot be waited for) by the deadline.
    bool exitsBy(Clock::time_point deadline) {
        for (;;) {
            const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
            if (left.count() <= 0) return false;
            if (pidfd_ >= 0) {
                pollfd pfd{pidfd_, POLLIN, 0};
                const int ready = ::poll(&pfd, 1, int(std::min<int64_t>(left.count(), 1 << 30)));
                if (ready < 0 && errno == EINTR) continue;
                return ready != 0;
            }
            siginfo_t info{};
            if (::waitid(P_PID, id_t(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0)
                return errno != EINTR;
            if (info.si_pid == pid_) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }
    bool reap(siginfo_t& info) {
        int r;
        do
            r = pidfd_ >= 0 ? ::waitid(P_PIDFD, id_t(pidfd_), &info, WEXITED)
                            : ::waitid(P_PID, id_t(pid_), &info, WEXITED);
        while (r < 0 && errno == EINTR);
        return r == 0 && info.si_pid != 0;
    }
    pid_t pid_;
    int pidfd_;
    int fd_;
};

std::string signalName(int sig) {
    switch (sig) {
    case SIGSEGV:
        return "SIGSEGV";
    case SIGABRT:
        return "SIGABRT";
    case SIGBUS:
        return "SIGBUS";
    case SIGFPE:
        return "SIGFPE";
    case SIGILL:
        return "SIGILL";
    case SIGKILL:
        return "SIGKILL";
    case SIGTERM:
        return "SIGTERM";
    case SIGXCPU:
        return "SIGXCPU";
    default:
        return "signal " + std::to_string(sig);
    }
}

std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", s);
    return text;
}

std::string megabytes(uint64_t bytes) { return std::to_string((bytes + (1 << 20) - 1) >> 20); }

bool allFinite(const std::vector<float>& v) {
    return std::all_of(v.begin(), v.end(), [](float f) { return std::isfinite(f); });
}

} // namespace

// --- The child's side -----------------------------------------------------------------------

bool parseRequest(int argc, char** argv, Request& request) {
    if (argc != 9 || std::strcmp(argv[1], kProtocol) != 0) return false;
    ++argv; // the rest as before the protocol word
    char* end = nullptr;
    errno = 0;
    const unsigned long long memory = std::strtoull(argv[1], &end, 10);
    if (errno != 0 || *end != '\0' || argv[1][0] == '-' || argv[1][0] == '\0') return false;
    request.memoryBytes = memory;
    request.seconds = std::strtod(argv[2], &end);
    if (*end != '\0' || !(request.seconds >= 0)) return false;
    for (int k = 0; k < 4; ++k) {
        request.color[k] = std::strtof(argv[3 + k], &end);
        if (*end != '\0' || argv[3 + k][0] == '\0') return false;
    }
    request.path = argv[7];
    return !request.path.empty();
}

void limitThisProcess(const Request& request) {
    // Lowered only: a hard limit the process inherited stays in force.
    const auto lower = [](int resource, rlim_t value) {
        rlimit limit{};
        if (::getrlimit(resource, &limit) != 0) return;
        value = std::min(value, limit.rlim_max);
        limit.rlim_cur = value;
        limit.rlim_max = std::min(limit.rlim_max, value + (resource == RLIMIT_CPU ? 1 : 0));
        ::setrlimit(resource, &limit);
    };
    lower(RLIMIT_CORE, 0); // a crash inside assimp is expected here, and no one's to debug
#ifdef __linux__
    // Gone with the thread that started it (which waits for it): no orphan keeps parsing.
    const pid_t parent = ::getppid();
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) std::_Exit(kExitUsage);
#endif
    if (request.seconds > 0)
        lower(RLIMIT_CPU, rlim_t(std::ceil(std::min(request.seconds, 1e9))) + 1);
    if (request.memoryBytes == 0) return;
#ifdef GZ_ASAN
    // Resident memory, checked every 10 ms: an allocation loop may overshoot by what it
    // touches in that time. (A single huge allocation fails in the sanitizer's allocator
    // first: its report ends the process, exit status 1 or SIGABRT.)
    const uint64_t limit = request.memoryBytes;
    std::thread([limit] {
        const long page = ::sysconf(_SC_PAGESIZE);
        for (;;) {
            std::ifstream statm("/proc/self/statm");
            uint64_t size = 0, resident = 0;
            if (statm >> size >> resident && resident * uint64_t(page) > limit)
                std::_Exit(kExitOutOfMemory);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }).detach();
#else
    lower(RLIMIT_AS, rlim_t(request.memoryBytes));
#endif
}

int takeReplyChannel() {
    const int fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    return fd;
}

bool writeMesh(int fd, const Mesh& mesh, const std::vector<ImportWarning>& warnings) {
    ReplyHeader header;
    header.status = Status::Mesh;
    header.vertices = mesh.vertexCount();
    header.indices = mesh.indices.size();
    header.primitive = uint32_t(mesh.primitive);
    header.warnings = uint32_t(warnings.size());
    if (!writeAll(fd, &header, sizeof header)) return false;
    for (const ImportWarning& w : warnings) {
        WarningRecord record;
        record.kind = uint32_t(w.kind);
        record.count = w.count;
        if (!writeAll(fd, &record, sizeof record)) return false;
    }
    for (const std::vector<float>* a : mesh.attributes())
        if (!writeArray(fd, *a)) return false;
    return writeArray(fd, mesh.indices);
}

bool writeError(int fd, const std::string& message) {
    ReplyHeader header;
    header.status = Status::Error;
    header.messageBytes = uint32_t(std::min<size_t>(message.size(), kMaxMessage));
    return writeAll(fd, &header, sizeof header) &&
           writeAll(fd, message.data(), header.messageBytes);
}

// --- The parent's side ----------------------------------------------------------------------

Imported run(const std::string& program, const Request& request) {
    const std::string& path = request.path;
    const auto fail = [&](const std::string& why) -> Error {
        return Error(path + ": cannot import: " + why);
    };

    char secondsText[32];
    std::snprintf(secondsText, sizeof secondsText, "%.17g", request.seconds);
    std::vector<std::string> args = {program, kProtocol, std::to_string(request.memoryBytes),
                                     secondsText};
    for (int k = 0; k < 4; ++k) {
        char text[64];
        std::snprintf(text, sizeof text, "%a", double(request.color[k]));
        args.emplace_back(text);
    }
    args.push_back(path);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw fail(std::string("pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 34))
    // None of the caller's other descriptors reach a process that parses hostile files.
    posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
#endif
    // What the importer prints (a sanitizer's report of a crash inside assimp) would break the
    // caller's one-line errors; GZ_IMPORTER_STDERR=1 lets it through, for debugging.
    if (const char* keep = std::getenv("GZ_IMPORTER_STDERR"); !keep || std::strcmp(keep, "1") != 0)
        posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    // The child starts with no signal blocked and default dispositions for the signals a
    // caller may have changed (an ignored SIGPIPE would hide that the parent gave up).
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigfillset(&defaults);
    sigdelset(&defaults, SIGKILL);
    sigdelset(&defaults, SIGSTOP);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    pid_t pid = 0;
    const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(fds[1]);
    if (spawned != 0) {
        ::close(fds[0]);
        throw fail("cannot run " + program + ": " + std::strerror(spawned));
    }
    Child child(pid, fds[0]);

    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(std::min(request.seconds, 1e9)));
    const auto tooLong = [&] {
        return fail("the importer took longer than " + seconds(request.seconds) +
                    " s (gz::io::ImportOptions::seconds)");
    };
    // Why the reply stopped short: a deadline, a crash, a limit.
    const auto cutShort = [&](Read read) -> Error {
        if (read == Read::Timeout) {
            child.end();
            return tooLong();
        }
        const Child::Ended ended = child.wait(deadline);
        if (ended.late) return tooLong();
        if (ended.known && ended.signal == SIGXCPU)
            return fail("the importer used more than its CPU time (" + seconds(request.seconds) +
                        " s, gz::io::ImportOptions::seconds)");
        if (ended.known && ended.signal != 0)
            return fail("the importer crashed on this file (" + signalName(ended.signal) + ")");
        if (ended.known && ended.exitCode == kExitOutOfMemory)
            return fail("the importer ran out of memory (limit " + megabytes(request.memoryBytes) +
                        " MB, gz::io::ImportOptions::memoryBytes)");
        if (ended.known && ended.exitCode == kExitUsage)
            return fail("the importer " + program +
                        " does not take this request (a gz_import of another Gz version?)");
        if (ended.known && ended.exitCode != 0)
            return fail("the importer failed on this file (exit status " +
                        std::to_string(ended.exitCode) + ")");
        return fail("the importer's reply is cut short");
    };
    const auto malformed = [&](const std::string& what) -> Error {
        child.end();
        return fail("the importer's reply is malformed (" + what + ")");
    };

    // After a whole reply the child's end of the pipe must close (it exits) in time.
    const auto finish = [&](const char* what) {
        char extra;
        const Read r = readAll(child.fd(), &extra, 1, deadline);
        if (r == Read::Timeout) throw cutShort(r);
        if (r == Read::Done) throw malformed(std::string("bytes after ") + what);
        if (child.wait(deadline).late) throw tooLong();
    };

    ReplyHeader header;
    if (Read r = readAll(child.fd(), &header, sizeof header, deadline); r != Read::Done)
        throw cutShort(r);
    if (header.magic != kMagic) throw malformed("no reply header");

    if (header.status == Status::Error) {
        if (header.messageBytes > kMaxMessage) throw malformed("an error message too long");
        std::string message(header.messageBytes, '\0');
        if (Read r = readAll(child.fd(), message.data(), message.size(), deadline); r != Read::Done)
            throw cutShort(r);
        message = oneLine(message);
        if (message.empty()) throw malformed("an empty error message");
        finish("the error");
        // The importer's errors name the path it was given, which is this one.
        if (message.rfind(path + ":", 0) == 0) throw Error(message);
        throw fail(message);
    }
    if (header.status != Status::Mesh) throw malformed("an unknown status");
    if (header.primitive != uint32_t(Primitive::Triangles) &&
        header.primitive != uint32_t(Primitive::Points))
        throw malformed("an unknown primitive");
    if (header.warnings > kWarningKinds) throw malformed("too many warnings");
    Imported imported;
    for (uint32_t w = 0; w < header.warnings; ++w) {
        WarningRecord record;
        if (Read r = readAll(child.fd(), &record, sizeof record, deadline); r != Read::Done)
            throw cutShort(r);
        // One per kind, in the order of the kinds, each for something that happened.
        if (record.kind >= kWarningKinds || record.zero != 0 || record.count == 0 ||
            (!imported.warnings.empty() && record.kind <= uint32_t(imported.warnings.back().kind)))
            throw malformed("a warning of kind " + std::to_string(record.kind) + ", count " +
                            std::to_string(record.count));
        imported.warnings.push_back({ImportWarning::Kind(record.kind), record.count});
    }
    Mesh& mesh = imported.mesh;
    mesh.primitive = Primitive(header.primitive);
    // The child could not have held more than its memory limit.
    const uint64_t memory = request.memoryBytes ? request.memoryBytes : UINT64_MAX;
    if (header.vertices > UINT32_MAX || header.indices > memory / sizeof(uint32_t) ||
        header.vertices > (memory - header.indices * sizeof(uint32_t)) / kBytesPerVertex)
        throw malformed("counts beyond the importer's memory");
    try {
        mesh.reserve(header.vertices);
        for (std::vector<float>* a : mesh.attributes()) a->resize(header.vertices);
        mesh.indices.resize(header.indices);
    } catch (const std::bad_alloc&) {
        child.end();
        throw fail("out of memory for " + std::to_string(header.vertices) + " vertices");
    }
    for (std::vector<float>* a : mesh.attributes())
        if (Read r = readAll(child.fd(), a->data(), a->size() * sizeof(float), deadline);
            r != Read::Done)
            throw cutShort(r);
    if (Read r = readAll(child.fd(), mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t),
                         deadline);
        r != Read::Done)
        throw cutShort(r);
    finish("the mesh");

    // What the engine relies on, checked again on this side of the pipe.
    if (mesh.primitive == Primitive::Triangles &&
        (mesh.indices.empty() || mesh.indices.size() % 3 != 0))
        throw malformed("no whole triangles");
    if (mesh.primitive == Primitive::Points && mesh.indices.empty()) throw malformed("no points");
    try {
        mesh.validate();
    } catch (const Error& e) {
        throw fail(std::string("the importer's reply is malformed (") + e.what() + ")");
    }
    for (const std::vector<float>* a :
         {&mesh.x, &mesh.y, &mesh.z, &mesh.r, &mesh.g, &mesh.b, &mesh.a})
        if (!allFinite(*a)) throw fail("the importer's reply is malformed (non-finite values)");
    // A non-finite normal is no direction: zero (ambient only), as for a file's own.
    for (size_t v = 0; v < mesh.vertexCount(); ++v)
        if (!std::isfinite(mesh.nx[v]) || !std::isfinite(mesh.ny[v]) || !std::isfinite(mesh.nz[v]))
            mesh.nx[v] = mesh.ny[v] = mesh.nz[v] = 0.f;
    return imported;
}

} // namespace gz::io::importer
