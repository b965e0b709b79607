// assimp_extensions_test.cpp — Gz's list of the extensions assimp reads (assimp_extensions.cpp,
// which lets Gz::io decide what goes to the importer without loading assimp) against assimp's
// own.
#include "io/assimp_import.h"

#include <gtest/gtest.h>

#include <assimp/Importer.hpp>

#include <string>
#include <vector>

namespace {

TEST(AssimpExtensions, TableIsAssimpsOwnList) {
    std::string ours;
    for (const char* e : gz::io::assimpExtensions())
        ours += std::string(ours.empty() ? "" : ";") + "*." + e;
    std::string theirs;
    Assimp::Importer().GetExtensionList(theirs);
    EXPECT_EQ(ours, theirs);
}

TEST(AssimpExtensions, AnswersAsAssimpDoes) {
    Assimp::Importer importer;
    std::vector<std::string> exts;
    for (const char* e : gz::io::assimpExtensions()) exts.push_back(std::string(".") + e);
    for (const char* e : {".tris", ".tri", ".txt", ".png", ".ob", ".objx", ".x3", ".3"})
        exts.push_back(e);
    for (const std::string& ext : exts)
        EXPECT_EQ(gz::io::assimpReadsExtension(ext), importer.IsExtensionSupported(ext)) << ext;
    EXPECT_FALSE(gz::io::assimpReadsExtension(""));
    EXPECT_FALSE(gz::io::assimpReadsExtension("."));
    EXPECT_FALSE(gz::io::assimpReadsExtension("obj")); // the dot is part of the extension
}

} // namespace
