// isolate.cpp — runIsolated: the import in a forked child, its result back through a pipe.
#include "isolate.h"

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define GZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GZ_ASAN 1
#endif
#endif

namespace gz::io {
namespace {

// What the child sends: a status byte, then a message (kError, kFailure) or the mesh (kMesh):
// vertex and index counts, the ten attribute arrays, the indices.
enum Status : uint8_t { kMesh = 0, kError = 1, kFailure = 2 };

template <class T> void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::array<std::vector<float>*, 10> arraysOf(Mesh& m) {
    return {&m.x, &m.y, &m.z, &m.nx, &m.ny, &m.nz, &m.r, &m.g, &m.b, &m.a};
}

std::string encode(Mesh& m) {
    std::string out;
    put(out, kMesh);
    put(out, uint64_t(m.vertexCount()));
    put(out, uint64_t(m.indices.size()));
    for (const std::vector<float>* v : arraysOf(m))
        out.append(reinterpret_cast<const char*>(v->data()), v->size() * 4);
    out.append(reinterpret_cast<const char*>(m.indices.data()), m.indices.size() * 4);
    return out;
}

std::string message(Status status, const std::string& text) {
    std::string out;
    put(out, status);
    put(out, uint64_t(text.size()));
    return out + text;
}

void writeAll(int fd, const std::string& data) {
    for (size_t at = 0; at < data.size();) {
        const ssize_t n = ::write(fd, data.data() + at, data.size() - at);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;
        at += size_t(n);
    }
}

// The child: no other thread of the parent exists here; it must leave by _exit.
[[noreturn]] void child(int fd, const std::function<Mesh()>& import, const std::string& what,
                        const IsolationLimits& limits) {
#ifndef GZ_ASAN // (AddressSanitizer reserves terabytes of address space up front)
    if (limits.bytes > 0) {
        rlimit now{};
        long pages = 0, pageSize = ::sysconf(_SC_PAGESIZE);
        if (FILE* f = std::fopen("/proc/self/statm", "r")) {
            if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
            std::fclose(f);
        }
        if (pages > 0 && ::getrlimit(RLIMIT_AS, &now) == 0) {
            const rlim_t want = rlim_t(pages) * rlim_t(pageSize) + rlim_t(limits.bytes);
            if (now.rlim_cur == RLIM_INFINITY || want < now.rlim_cur) {
                now.rlim_cur = want;
                ::setrlimit(RLIMIT_AS, &now);
            }
        }
    }
#else
    (void)limits;
#endif
    std::string out;
    try {
        Mesh mesh = import();
        out = encode(mesh);
    } catch (const Error& e) {
        out = message(kError, e.what());
    } catch (const std::bad_alloc&) {
        out = message(kFailure, what + ": cannot import (out of memory)");
    } catch (const std::exception& e) {
        out = message(kFailure, what + ": cannot import (" + e.what() + ")");
    } catch (...) {
        out = message(kFailure, what + ": cannot import (an unknown exception)");
    }
    writeAll(fd, out);
    ::_exit(0);
}

// Everything the child writes until it closes the pipe, or until the deadline (false).
bool readAll(int fd, std::chrono::steady_clock::time_point deadline, std::string& data) {
    char buffer[1 << 16];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) return false;
        pollfd p{fd, POLLIN, 0};
        const int ready = ::poll(&p, 1, int(std::min<long long>(left.count(), 1 << 30)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready <= 0) return ready == 0 ? false : true;
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return true; // closed: the child is done (or dead)
        data.append(buffer, size_t(n));
    }
}

template <class T> bool get(const std::string& data, size_t& at, T& v) {
    if (data.size() - at < sizeof v) return false;
    std::memcpy(&v, data.data() + at, sizeof v);
    at += sizeof v;
    return true;
}

Mesh decode(const std::string& data, const std::string& what) {
    const auto broken = [&] {
        return Error(what + ": cannot import (the importer's result is cut short)");
    };
    size_t at = 0;
    uint8_t status = 0;
    if (!get(data, at, status)) throw broken();
    if (status != kMesh) {
        uint64_t size = 0;
        if (!get(data, at, size) || data.size() - at < size) throw broken();
        throw Error(data.substr(at, size_t(size)));
    }
    uint64_t vertices = 0, indices = 0;
    if (!get(data, at, vertices) || !get(data, at, indices) ||
        (data.size() - at) / 4 < 10 * vertices + indices)
        throw broken();
    Mesh mesh;
    for (std::vector<float>* v : arraysOf(mesh)) {
        v->resize(size_t(vertices));
        std::memcpy(v->data(), data.data() + at, size_t(vertices) * 4);
        at += size_t(vertices) * 4;
    }
    mesh.indices.resize(size_t(indices));
    std::memcpy(mesh.indices.data(), data.data() + at, size_t(indices) * 4);
    return mesh;
}

} // namespace

Mesh runIsolated(const std::function<Mesh()>& import, const std::string& what,
                 const IsolationLimits& limits) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return import();
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        return import();
    }
    if (pid == 0) {
        ::close(fds[0]);
        child(fds[1], import, what, limits);
    }
    ::close(fds[1]);
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(limits.seconds));
    std::string data;
    const bool inTime = readAll(fds[0], deadline, data);
    ::close(fds[0]);
    if (!inTime) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!inTime) {
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%g", limits.seconds);
        throw Error(what + ": cannot import (the importer took longer than " + seconds + " s)");
    }
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        throw Error(what + ": cannot import (the importer died of signal " + std::to_string(sig) +
                    (sig == SIGABRT   ? ", abort"
                     : sig == SIGSEGV ? ", segmentation fault"
                                      : "") +
                    ")");
    }
    return decode(data, what);
}

} // namespace gz::io
