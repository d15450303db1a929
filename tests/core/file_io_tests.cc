// Reading only regular files, and saving safely: exclusive unique temporaries, the old
// mode kept, symlinks written through, stale temporaries removed.
#include "core/io/file_io.h"
#include "core/io/performance_io.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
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
  // A chain of two links ends at the same file.
  fs::create_symlink("perf.json", dir + "/again.json");
  ASSERT_EQ(write_file_atomically(dir + "/again.json", "newer\n"), std::nullopt);
  EXPECT_EQ(read_text(real), "newer\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/again.json"));
}

// The link rule: through a link only to an existing regular file; a dangling link, a
// loop and a link to a FIFO are refused with one line, and nothing is created or changed.
TEST(SaveFile, RefusesDanglingLinksLoopsAndLinksToNonFiles) {
  const std::string dir = scratch_dir("badlinks");
  const std::string dangling = dir + "/later.json";
  fs::create_symlink("real/later.json", dangling);
  auto e = write_file_atomically(dangling, "x\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save " + dangling + ": it is a symlink to a file that does not exist");
  EXPECT_FALSE(fs::exists(dir + "/real"));
  EXPECT_TRUE(fs::is_symlink(dangling));

  const std::string loop = dir + "/loop.json";
  fs::create_symlink("loop2.json", loop);
  fs::create_symlink("loop.json", dir + "/loop2.json");
  e = write_file_atomically(loop, "x\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save " + loop + ": it is a loop of symlinks (or a chain of more than 40)");
  EXPECT_TRUE(fs::is_symlink(loop));
  EXPECT_EQ(fs::read_symlink(loop), "loop2.json");

  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string to_fifo = dir + "/to_fifo.json";
  fs::create_symlink("pipe", to_fifo);
  e = within_seconds([&] { return write_file_atomically(to_fifo, "x\n"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save over " + to_fifo + ": it is a symlink to something that is a FIFO (named pipe), not a regular file");
  EXPECT_TRUE(fs::is_symlink(to_fifo));

  const std::string to_dir = dir + "/to_dir.json";
  fs::create_symlink(".", to_dir);
  e = write_file_atomically(to_dir, "x\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save over " + to_dir + ": it is a symlink to something that is a directory, not a regular file");
  e = write_file_atomically(dir, "x\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "cannot save over " + dir + ": is a directory, not a regular file");
  EXPECT_TRUE(temporaries(dir).empty());
  EXPECT_EQ(e->message.find('\n'), std::string::npos);
}

// Names up to the longest a folder takes (255 bytes) are saved: the temporary's name is
// shortened (a prefix and a hash) where ".NAME.XXXXXX.meihua-tmp" would be too long.
TEST(SaveFile, SavesNamesOfEveryLegalLength) {
  const std::string dir = scratch_dir("longnames");
  for (size_t length : {200u, 236u, 237u, 240u, 250u, 255u}) {
    const std::string name = std::string(length - 5, 'n') + ".json";
    const std::string path = dir + "/" + name;
    ASSERT_EQ(write_file_atomically(path, "one\n"), std::nullopt) << length;
    ASSERT_EQ(write_file_atomically(path, "two\n"), std::nullopt) << length;
    EXPECT_EQ(read_text(path), "two\n") << length;
  }
  EXPECT_TRUE(temporaries(dir).empty());
  // The shortened temporaries are still recognised (as stale ones must be) and not
  // confused with those of another long name that shares the prefix.
  const std::string a(250, 'a'), b = std::string(249, 'a') + "b";
  bool seen = false;
  AtomicFile f;
  ASSERT_EQ(f.open(dir + "/" + a), std::nullopt);
  const std::string tmp = fs::path(f.temporary_path()).filename().string();
  EXPECT_LE(tmp.size(), 255u);
  EXPECT_TRUE(is_save_temporary_name(tmp, a));
  EXPECT_FALSE(is_save_temporary_name(tmp, b));
  seen = fs::exists(f.temporary_path());
  EXPECT_TRUE(seen);
  f.abandon();
  EXPECT_FALSE(fs::exists(dir + "/" + a));
  EXPECT_TRUE(temporaries(dir).empty());
}

// Four writers saving one file at once: every save succeeds (no save removes another's
// temporary as stale: a temporary is locked before it has a name), the file is always
// one complete version, and nothing is left.
TEST(SaveFile, ConcurrentSavesOfOneFileAllSucceed) {
  const std::string dir = scratch_dir("concurrent");
  const std::string path = dir + "/perf.json";
  write_text(path, "start\n");
  std::atomic<int> failures{0};
  std::string first_failure;
  std::mutex m;
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w) {
    writers.emplace_back([&, w] {
      const std::string text = "writer " + std::to_string(w) + std::string(2000, 'x') + "\n";
      for (int i = 0; i < 400; ++i) {
        if (auto e = write_file_atomically(path, text, false)) {
          ++failures;
          std::lock_guard lock(m);
          if (first_failure.empty()) first_failure = e->message;
        }
      }
    });
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(failures.load(), 0) << first_failure;
  const std::string end = read_text(path);
  EXPECT_EQ(end.size(), 2009u);
  EXPECT_TRUE(temporaries(dir).empty());
}

// Unsynced saves (rendered frames) do not sweep the folder each time; one sweep of the
// folder removes the stale temporaries of every target, and not a live one.
TEST(SaveFile, OneSweepRemovesTheStaleTemporariesOfAFolder) {
  const std::string dir = scratch_dir("sweep");
  write_text(dir + "/.frame_00001.png.Ab12Cd.meihua-tmp", "half a fr");
  write_text(dir + "/.frame_00002.png.Ef34Gh.meihua-tmp", "half a fr");
  write_text(dir + "/.frame_00003.png.notours", "x");
  const std::string live = dir + "/.frame_00004.png.LiVe00.meihua-tmp";
  write_text(live, "being written");
  const int fd = ::open(live.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  ASSERT_EQ(write_file_atomically(dir + "/frame_00001.png", "png", false), std::nullopt);
  EXPECT_TRUE(fs::exists(dir + "/.frame_00001.png.Ab12Cd.meihua-tmp"));  // an unsynced save does not sweep
  remove_stale_temporaries_in_folder(dir);
  EXPECT_FALSE(fs::exists(dir + "/.frame_00001.png.Ab12Cd.meihua-tmp"));
  EXPECT_FALSE(fs::exists(dir + "/.frame_00002.png.Ef34Gh.meihua-tmp"));
  EXPECT_TRUE(fs::exists(dir + "/.frame_00003.png.notours"));
  EXPECT_TRUE(fs::exists(live));
  ::close(fd);
}

// An AtomicFile never committed leaves the target as it was and no temporary.
TEST(SaveFile, AnAbandonedSaveChangesNothing) {
  const std::string dir = scratch_dir("abandon");
  const std::string path = dir + "/perf.json";
  write_text(path, "old\n");
  {
    AtomicFile f;
    ASSERT_EQ(f.open(path), std::nullopt);
    ASSERT_EQ(f.write("half a n"), std::nullopt);
    EXPECT_EQ(temporaries(dir).size(), 1u);
  }
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_TRUE(temporaries(dir).empty());
}

// Opening for reading looks first: a FIFO (or a device) is refused without being opened
// at all (inotify sees no open), and the descriptor of a regular file is returned.
TEST(ReadRegularFile, ChecksTheTypeBeforeOpening) {
  const std::string dir = scratch_dir("nopen");
  const std::string fifo = dir + "/drum.wav";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  ASSERT_GE(in, 0);
  ASSERT_GE(::inotify_add_watch(in, fifo.c_str(), IN_OPEN), 0);
  int fd = -1;
  const auto why = within_seconds([&] { return open_regular_file(fifo, fd); });
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(why->message, "is a FIFO (named pipe), not a regular file");
  EXPECT_EQ(fd, -1);
  char buf[4096];
  EXPECT_LT(::read(in, buf, sizeof buf), 0) << "the FIFO was opened";
  ::close(in);
  const std::string file = dir + "/ok.txt";
  write_text(file, "abc");
  ASSERT_EQ(open_regular_file(file, fd), std::nullopt);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(::read(fd, buf, sizeof buf), 3);
  EXPECT_EQ(::fcntl(fd, F_GETFL) & O_NONBLOCK, 0);
  ::close(fd);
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
