// isolate.h — running a mesh importer where its crashes cannot take the caller with it (Gz::io).
//
// assimp is a large C++ library that trusts its input; Gz checks what it can before calling it
// (mesh_import.cpp), but the fuzzer keeps finding inputs where assimp aborts, crashes or
// allocates without bound. So the import runs in a child process: whatever happens there, the
// caller gets a mesh or a gz::Error.
#pragma once

#include <gz/mesh.h>

#include <functional>
#include <string>

namespace gz::io {

struct IsolationLimits {
    double seconds = 60;          // wall-clock time the child may take
    unsigned long long bytes = 0; // more address space the child may map (0: no limit)
};

// Runs `import` in a forked child and returns its mesh. A gz::Error it throws is rethrown here
// with the same message; any other exception, a signal (abort, SIGSEGV, ...), running out of
// the memory limit or of time becomes a gz::Error "`what`: cannot import (...)". Where fork()
// is refused, `import` runs in this process.
Mesh runIsolated(const std::function<Mesh()>& import, const std::string& what,
                 const IsolationLimits& limits);

} // namespace gz::io
