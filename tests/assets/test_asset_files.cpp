// Asset files as the library reads them: only regular files (a FIFO in place
// of an asset, its material library or a glTF buffer is refused at once, not
// waited on), and every index a face gives must name an element of the file.
#include "assets/assets.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

class AssetFiles : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::fresh_temp_dir("assets", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name, std::ios::binary) << text;
        return (dir_ / name).string();
    }
    std::string fifo(const std::string& name) {
        const std::string p = (dir_ / name).string();
        EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
        return p;
    }
    // Calls `f` on a thread; one still blocked after 5 s fails the test and is
    // released by opening `release` (a FIFO) for writing.
    template <class F>
    auto within_5s(F f, const std::string& release) {
        auto result = std::async(std::launch::async, f);
        if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
            const int fd = ::open(release.c_str(), O_WRONLY | O_NONBLOCK);
            if (fd >= 0) ::close(fd);
            ADD_FAILURE() << "blocked on " << release;
        }
        return result.get();
    }
    fs::path dir_;
};

TEST_F(AssetFiles, FifoInPlaceOfAnAssetIsRefusedAtOnce) {
    const std::string pipe = fifo("window.obj");
    AssetLibrary library(dir_.string());
    Diagnostics diags;
    const auto asset = within_5s([&] { return library.get("window.obj", SourceLoc{}, diags); }, pipe);
    EXPECT_EQ(asset, nullptr);
    ASSERT_EQ(diags.all().size(), 1u);
    EXPECT_NE(diags.all()[0].message.find("is a named pipe (FIFO), not a regular file"), std::string::npos)
        << diags.all()[0].message;
}

TEST_F(AssetFiles, FifoInPlaceOfAMaterialLibraryIsRefusedAtOnce) {
    const std::string pipe = fifo("m.mtl");
    const std::string obj = write("a.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n");
    TriMesh mesh;
    std::vector<AssetPart> parts;
    AssetError error;
    // Not an error: a missing or unreadable library leaves the faces untextured.
    within_5s([&] { return load_obj(obj, mesh, parts, error, AssetReadOptions{}); }, pipe);
    EXPECT_EQ(mesh.triangle_count(), 1u);
}

TEST_F(AssetFiles, EveryFaceIndexMustNameAnElement) {
    const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"f 1 2 4", "face refers to a vertex that does not exist (line 6)"},
        {"f 1 2 -4", "face refers to a vertex that does not exist"},
        {"f 1/1 2/2 3/1", "face refers to a texture coordinate that does not exist (line 6)"},
        {"f 1//1 2//1 3//2", "face refers to a normal that does not exist (line 6)"},
    };
    for (const auto& [face, message] : cases) {
        SCOPED_TRACE(face);
        TriMesh mesh;
        std::vector<AssetPart> parts;
        AssetError error;
        EXPECT_FALSE(load_obj(write("a.obj", head + face + "\n"), mesh, parts, error, AssetReadOptions{}));
        EXPECT_EQ(error.message.rfind(message, 0), 0u) << error.message;
        EXPECT_EQ(mesh.triangle_count(), 0u);
    }
    TriMesh mesh;
    std::vector<AssetPart> parts;
    AssetError error;
    EXPECT_TRUE(load_obj(write("a.obj", head + "f 1/1/1 2/1/1 -1/-1/-1\n"), mesh, parts, error, AssetReadOptions{}))
        << error.message;
}

TEST_F(AssetFiles, HugeSparseAssetIsRefusedBeforeReading) {
    const std::string p = (dir_ / "big.obj").string();
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, off_t(30) << 30), 0);
    ::close(fd);
    AssetLibrary library(dir_.string());
    Diagnostics diags;
    EXPECT_EQ(library.get("big.obj", SourceLoc{}, diags), nullptr);
    ASSERT_EQ(diags.all().size(), 1u);
    EXPECT_NE(diags.all()[0].message.find("is 32212254720 bytes, more than the asset size limit"), std::string::npos)
        << diags.all()[0].message;
}

}  // namespace
