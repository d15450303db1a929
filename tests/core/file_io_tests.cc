// Reading only regular files, and saving safely: exclusive unique temporaries, the old
// mode kept, symlinks written through, stale temporaries removed.
#include "core/io/file_io.h"
#include "core/io/performance_io.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

namespace meihua {
namespace {

namespace fs = std::filesystem;

std::string scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(MEIHUA_BINARY_DIR) / "test-scratch" / ("file_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find("meihua-tmp") != std::string::npos) out.push_back(e.path().string());
  }
  return out;
}

// Runs `fn` on another thread and fails (instead of hanging the test binary) when it
// does not return within a few seconds: the FIFO checks must never block.
template <typename Fn>
auto within_seconds(Fn fn) {
  auto task = std::make_shared<std::packaged_task<decltype(fn())()>>(fn);
  auto result = task->get_future();
  std::thread([task] { (*task)(); }).detach();
  if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
    ADD_FAILURE() << "blocked for 5 s (a FIFO was opened for reading?)";
    std::_Exit(1);  // the blocked thread cannot be joined; leave before it hangs ctest
  }
  return result.get();
}

TEST(ReadRegularFile, RefusesAFifoWithoutBlocking) {
  const std::string dir = scratch_dir("fifo");
  const std::string fifo = dir + "/perf.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto why = within_seconds([&] {
    std::string text;
    return read_regular_file(fifo, 1 << 20, text);
  });
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(why->message, "is a FIFO (named pipe), not a regular file");
  const PerformanceLoadResult r = within_seconds([&] { return load_performance(fifo); });
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(), fifo + ": is a FIFO (named pipe), not a regular file");
}

TEST(ReadRegularFile, RefusesDevicesAndDirectories) {
  std::string text;
  EXPECT_EQ(read_regular_file("/dev/null", 100, text).value_or(Error()).message, "is a character device, not a regular file");
  EXPECT_EQ(read_regular_file("/", 100, text).value_or(Error()).message, "is a directory, not a regular file");
  EXPECT_EQ(read_regular_file("", 100, text).value_or(Error()).message, "cannot open: the file name is empty");
  EXPECT_EQ(read_regular_file("/nonexistent/x", 100, text).value_or(Error()).message, "cannot open: No such file or directory");
}

TEST(ReadRegularFile, SizeLimitIsExactAndSaidInBytes) {
  const std::string dir = scratch_dir("size");
  write_text(dir + "/a", std::string(1024, 'x'));
  std::string text;
  EXPECT_EQ(read_regular_file(dir + "/a", 1024, text), std::nullopt);
  EXPECT_EQ(text.size(), 1024u);
  write_text(dir + "/b", std::string((1u << 20) + 1, 'x'));
  EXPECT_EQ(read_regular_file(dir + "/b", 1u << 20, text).value_or(Error()).message,
            "the file is 1048577 bytes, more than the 1048576 bytes (1 MiB) it may hold");
}

TEST(SaveFile, KeepsTheModeOfTheFileItReplaces) {
  const std::string dir = scratch_dir("mode");
  const std::string path = dir + "/perf.json";
  write_text(path, "old\n");
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  ASSERT_EQ(write_file_atomically(path, "new\n"), std::nullopt);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(read_text(path), "new\n");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  ASSERT_EQ(write_file_atomically(path, "newer\n"), std::nullopt);
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST(SaveFile, NeverFollowsALinkInTheTemporarysPlace) {
  const std::string dir = scratch_dir("tmplink");
  const std::string path = dir + "/perf.json";
  const std::string victim = dir + "/victim";
  write_text(victim, "precious\n");
  write_text(path, "old\n");
  // The old fixed temporary name, and every name of our pattern we could guess, as links.
  fs::create_symlink(victim, path + ".tmp");
  ASSERT_EQ(write_file_atomically(path, "new\n"), std::nullopt);
  EXPECT_EQ(read_text(victim), "precious\n");
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(read_text(path), "new\n");
  // A link named like one of our temporaries is not removed as stale, nor followed.
  const std::string fake = dir + "/.perf.json.abcdef.meihua-tmp";
  fs::create_symlink(victim, fake);
  ASSERT_EQ(write_file_atomically(path, "newer\n"), std::nullopt);
  EXPECT_TRUE(fs::is_symlink(fake));
  EXPECT_EQ(read_text(victim), "precious\n");
}

TEST(SaveFile, WritesThroughASymlinkToItsTarget) {
  const std::string dir = scratch_dir("through");
  fs::create_directories(dir + "/real");
  const std::string real = dir + "/real/perf.json";
  write_text(real, "old\n");
  ::chmod(real.c_str(), 0600);
  const std::string link = dir + "/perf.json";
  fs::create_symlink("real/perf.json", link);
  ASSERT_EQ(write_file_atomically(link, "new\n"), std::nullopt);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), "real/perf.json");
  EXPECT_EQ(read_text(real), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_TRUE(temporaries(dir).empty());
  EXPECT_TRUE(temporaries(dir + "/real").empty());
  // A dangling link: the save creates its target.
  fs::create_symlink("real/later.json", dir + "/later.json");
  ASSERT_EQ(write_file_atomically(dir + "/later.json", "x\n"), std::nullopt);
  EXPECT_EQ(read_text(dir + "/real/later.json"), "x\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/later.json"));
}

TEST(SaveFile, RemovesStaleTemporariesButNotLiveOnes) {
  const std::string dir = scratch_dir("stale");
  const std::string path = dir + "/perf.json";
  write_text(path, "old\n");
  const std::string stale = dir + "/.perf.json.Xy12Zq.meihua-tmp";
  write_text(stale, "half a fi");
  const std::string other = dir + "/.other.json.Xy12Zq.meihua-tmp";  // another target's
  write_text(other, "x");
  const std::string live = dir + "/.perf.json.LiVe00.meihua-tmp";
  write_text(live, "being written");
  const int fd = ::open(live.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  // flock() locks belong to the open file description, so this one conflicts with the
  // saver's own open() of the same file even within one process.
  ASSERT_EQ(write_file_atomically(path, "new\n"), std::nullopt);
  ::close(fd);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_EQ(read_text(path), "new\n");
  ASSERT_EQ(write_file_atomically(path, "newer\n"), std::nullopt);
  EXPECT_FALSE(fs::exists(live));
}

// For a file that is removed instead of saved again (the editor's autosave once the
// document is saved): its stale temporaries go, a live one and other files' stay.
TEST(SaveFile, RemovesStaleTemporariesOfAFileThatIsNotSaved) {
  const std::string dir = scratch_dir("stale_only");
  const std::string path = dir + "/perf.json.autosave";
  const std::string stale = dir + "/.perf.json.autosave.Ab12Cd.meihua-tmp";
  write_text(stale, "half an autosa");
  const std::string of_file = dir + "/.perf.json.Ab12Cd.meihua-tmp";
  write_text(of_file, "x");
  const std::string live = dir + "/.perf.json.autosave.LiVe00.meihua-tmp";
  write_text(live, "being written");
  const int fd = ::open(live.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  remove_stale_save_temporaries(path);
  ::close(fd);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(of_file));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_FALSE(fs::exists(path));  // nothing is created
  remove_stale_save_temporaries(path);
  EXPECT_FALSE(fs::exists(live));
  remove_stale_save_temporaries("");  // no name: nothing to do
}

TEST(SaveFile, NamesOfTemporaries) {
  EXPECT_TRUE(is_save_temporary_name(".perf.json.abcDEF.meihua-tmp", "perf.json"));
  EXPECT_FALSE(is_save_temporary_name(".perf.json.abcDEFG.meihua-tmp", "perf.json"));
  EXPECT_FALSE(is_save_temporary_name(".perf.json.abcDEF.meihua-tmp", "perf.jso"));
  EXPECT_FALSE(is_save_temporary_name("perf.json.tmp", "perf.json"));
}

TEST(SaveFile, RefusesToReplaceAFifoOrDevice) {
  const std::string dir = scratch_dir("fifosave");
  const std::string fifo = dir + "/perf.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto e = within_seconds([&] { return write_file_atomically(fifo, "x\n"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save over " + fifo + ": is a FIFO (named pipe), not a regular file");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(temporaries(dir).empty());
}

}  // namespace
}  // namespace meihua
