// read_input_file, the one way an input file is read: regular files only,
// checked on the opened descriptor (no wait on a FIFO or a device), the size
// checked before anything is read (a sparse file of many GB costs nothing),
// and the read bounded by the limit.
#include "core/files.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::fresh_temp_dir("core", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& bytes) {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p.string();
    }
    // Runs `read` on a thread; a read still blocked after 5 s fails the test
    // (and is released by opening the FIFO `fifo` for writing).
    InputStatus read_with_timeout(const std::string& path, std::string& text, std::string& why,
                                  const InputReadOptions& options, const std::string& fifo = {}) {
        auto result = std::async(std::launch::async, [&] { return read_input_file(path, text, why, options); });
        if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
            if (!fifo.empty()) {
                const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
                if (fd >= 0) ::close(fd);
            }
            ADD_FAILURE() << "read_input_file blocked on " << path;
        }
        return result.get();
    }
    fs::path dir_;
};

TEST_F(InputFile, ReadsARegularFileWithinTheLimit) {
    const std::string p = write("a.txt", "hello\nworld\n");
    std::string text, why;
    InputReadOptions options;
    options.max_bytes = 12;  // exactly its size
    EXPECT_EQ(read_input_file(p, text, why, options), InputStatus::Ok) << why;
    EXPECT_EQ(text, "hello\nworld\n");
    std::vector<unsigned char> bytes;
    EXPECT_EQ(read_input_file(p, bytes, why, options), InputStatus::Ok);
    EXPECT_EQ(bytes.size(), 12u);
    const std::string empty = write("empty.txt", "");
    EXPECT_EQ(read_input_file(empty, text, why, options), InputStatus::Ok);
    EXPECT_TRUE(text.empty());
}

TEST_F(InputFile, OneByteOverTheLimitIsRefusedWithTheLimitNamed) {
    const std::string p = write("a.txt", std::string(101, 'x'));
    std::string text, why;
    EXPECT_FALSE(read_input_file(p, text, why, 100));
    EXPECT_EQ(why, "is 101 bytes, more than the input size limit of 100 bytes (raise it with --max-input-bytes)");
    EXPECT_TRUE(text.empty());
}

TEST_F(InputFile, MissingFileAndFolderAreSaidSo) {
    std::string text, why;
    EXPECT_EQ(read_input_file((dir_ / "nope").string(), text, why, InputReadOptions{}), InputStatus::Missing);
    EXPECT_EQ(why, "does not exist");
    EXPECT_EQ(read_input_file(dir_.string(), text, why, InputReadOptions{}), InputStatus::NotRegular);
    EXPECT_EQ(why, "is a directory, not a regular file");
}

TEST_F(InputFile, FifoWithoutAWriterIsRefusedAtOnce) {
    const std::string fifo = (dir_ / "pipe").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string text, why;
    EXPECT_EQ(read_with_timeout(fifo, text, why, InputReadOptions{}, fifo), InputStatus::NotRegular);
    EXPECT_EQ(why, "is a named pipe (FIFO), not a regular file");
}

TEST_F(InputFile, EndlessDeviceIsRefused) {
    std::string text, why;
    EXPECT_EQ(read_with_timeout("/dev/zero", text, why, InputReadOptions{}), InputStatus::NotRegular);
    EXPECT_EQ(why, "is a device, not a regular file");
    EXPECT_TRUE(text.empty());
}

TEST_F(InputFile, HugeSparseFileIsRefusedBeforeReading) {
    const std::string p = (dir_ / "sparse.bin").string();
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, off_t(30) << 30), 0);  // 30 GiB of holes
    ::close(fd);
    std::string text, why;
    EXPECT_EQ(read_input_file(p, text, why, InputReadOptions{}), InputStatus::TooLarge);
    EXPECT_NE(why.find("is 32212254720 bytes, more than the input size limit"), std::string::npos) << why;
}

TEST_F(InputFile, SymbolicLinksAreFollowedUnlessRefused) {
    const std::string target = write("target.txt", "abc");
    const std::string link = (dir_ / "link.txt").string();
    fs::create_symlink(target, link);
    std::string text, why;
    EXPECT_EQ(read_input_file(link, text, why, InputReadOptions{}), InputStatus::Ok);
    EXPECT_EQ(text, "abc");
    InputReadOptions no_follow;
    no_follow.no_follow = true;
    EXPECT_EQ(read_input_file(link, text, why, no_follow), InputStatus::NotRegular);
    EXPECT_NE(why.find("symbolic link"), std::string::npos) << why;
    // A link to a FIFO is judged by what it opens.
    const std::string fifo = (dir_ / "pipe").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    fs::create_symlink(fifo, dir_ / "to_pipe");
    EXPECT_EQ(read_with_timeout((dir_ / "to_pipe").string(), text, why, InputReadOptions{}, fifo),
              InputStatus::NotRegular);
}

TEST_F(InputFile, LimitNameAndRemedyAreTheCallers) {
    const std::string p = write("a.obj", std::string(10, 'x'));
    std::string text, why;
    InputReadOptions options;
    options.max_bytes = 5;
    options.limit_name = "asset size limit";
    options.raise_with = "--max-asset-bytes";
    EXPECT_EQ(read_input_file(p, text, why, options), InputStatus::TooLarge);
    EXPECT_EQ(why, "is 10 bytes, more than the asset size limit of 5 bytes (raise it with --max-asset-bytes)");
    options.raise_with = nullptr;
    EXPECT_EQ(read_input_file(p, text, why, options), InputStatus::TooLarge);
    EXPECT_EQ(why, "is 10 bytes, more than the asset size limit of 5 bytes");
}

TEST_F(InputFile, ProbeTellsKindsWithoutOpening) {
    const std::string fifo = (dir_ / "pipe").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::uint64_t size = 0;
    std::string why;
    EXPECT_EQ(probe_input_file(fifo, size, why), InputStatus::NotRegular);
    EXPECT_EQ(probe_input_file(write("a", "1234"), size, why), InputStatus::Ok);
    EXPECT_EQ(size, 4u);
    EXPECT_EQ(probe_input_file((dir_ / "none").string(), size, why), InputStatus::Missing);
}

}  // namespace
