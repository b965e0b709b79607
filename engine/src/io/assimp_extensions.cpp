// assimp_extensions.cpp — which files go to assimp, without linking it (part of Gz::io).
//
// gz::io::isSeedFormat asks this for every `draw`; asking assimp itself (an Assimp::Importer
// constructs all its importers) would make every program that links Gz::io load libassimp and
// its dependencies at start-up, though the import itself runs in the gz_import process.
#include "io/assimp_import.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string_view>

namespace gz::io {

namespace {

// Assimp::Importer::GetExtensionList() of assimp 5.2 (Debian 12), in its order, without the
// "*." of each entry. gz_io_test checks it against the assimp it links.
constexpr const char* kAssimpExtensions[] = {
    "3d",  "3ds",   "3mf", "ac",      "ac3d",      "acc",     "amf",  "ase",     "ask",  "assbin",
    "b3d", "blend", "bsp", "bvh",     "cob",       "csm",     "dae",  "dxf",     "enff", "fbx",
    "glb", "gltf",  "hmp", "ifc",     "ifczip",    "iqm",     "irr",  "irrmesh", "lwo",  "lws",
    "lxo", "md2",   "md3", "md5anim", "md5camera", "md5mesh", "mdc",  "mdl",     "mesh", "mesh.xml",
    "mot", "ms3d",  "ndo", "nff",     "obj",       "off",     "ogex", "pk3",     "ply",  "pmx",
    "prj", "q3o",   "q3s", "raw",     "scn",       "sib",     "smd",  "step",    "stl",  "stp",
    "ter", "uc",    "vta", "x",       "x3d",       "x3db",    "xgl",  "xml",     "zae",  "zgl"};

} // namespace

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::span<const char* const> assimpExtensions() { return kAssimpExtensions; }

bool assimpReadsExtension(const std::string& ext) {
    if (ext.size() < 2 || ext[0] != '.') return false;
    const std::string_view name = std::string_view(ext).substr(1);
    return std::any_of(std::begin(kAssimpExtensions), std::end(kAssimpExtensions),
                       [&](const char* e) { return name == e; });
}

} // namespace gz::io
