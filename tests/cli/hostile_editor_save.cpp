// Kill during the editor's save and autosave, TRIALS times (at least 200 in the test).
//
// The editor's file code (ui::save, ui::autosave_tick, ui/commands.h) runs here exactly as
// the window calls it, without the window: a child process holds the document (a large
// performance), and in a loop changes one key with the editor's own command, autosaves
// (FILE.autosave) and saves (FILE), so the file on disk alternates between two complete
// versions X and Y. The parent SIGKILLs the child at a random moment - half the trials a
// random delay into the loop, half a random few hundred microseconds after a random one
// of the first changes inotify sees in the folder (so kills land inside the writes, in
// place or not) - and after every kill checks that FILE is byte for byte X or Y and that
// FILE.autosave is absent, X or Y. The last kills come the instant a temporary of each
// file appears, then one more save (no autosave before it) must leave nothing but FILE in
// the folder: the stale temporaries of both the file and its autosave are gone.
//
// Usage: hostile_editor_save SOURCE.json SCRATCH_DIR [TRIALS]
#include "core/io/file_io.h"
#include "core/io/performance_io.h"
#include "ui/commands.h"

#include <dirent.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>

namespace {

using namespace meihua;
using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "hostile_editor_save: %s\n", what.c_str());
  std::exit(1);
}

std::optional<std::string> read_all(const std::string& path) {
  std::string text;
  if (read_regular_file(path, size_t{1} << 30, text)) return std::nullopt;
  return text;
}

std::set<std::string> folder_entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// The child: the editor's edit -> autosave -> save loop, `cycles` times (< 0: until killed).
// One cycle writes FILE.autosave, then FILE (and removes the autosave, as a save does).
[[noreturn]] void edit_save_loop(ui::EditorModel& model, const ui::KeyRef& key, glm::vec3 x_value, glm::vec3 y_value,
                                 float yaw, long cycles, int ready_fd) {
  model.autosave_interval = 0.0;  // every tick with unsaved edits writes the autosave
  if (ready_fd >= 0) {
    (void)!::write(ready_fd, "r", 1);
    ::close(ready_fd);
  }
  double now = 0.0;
  for (long i = 0; cycles < 0 || i < cycles; ++i) {
    if (!ui::set_key_value(model, key, i % 2 == 0 ? y_value : x_value, yaw)) _exit(3);
    now += 1.0;
    if (!ui::autosave_tick(model, now)) _exit(4);
    if (!ui::save(model)) _exit(5);
  }
  _exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: hostile_editor_save SOURCE.json SCRATCH_DIR [TRIALS]\n");
    return 2;
  }
  const std::string source = argv[1], dir = argv[2];
  const int trials = argc > 3 ? std::atoi(argv[3]) : 200;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/perf.json", autosave = file + ".autosave";

  // The document as the editor has it after File > Open SOURCE and Save as FILE.
  ui::EditorModel model;
  if (auto r = ui::open_file(model, source); !r) fail("cannot open " + source + ": " + r.error);
  if (auto r = ui::save(model, file); !r) fail("cannot save " + file + ": " + r.error);
  const std::optional<std::string> x_text = read_all(file);
  if (!x_text || *x_text != performance_to_json(model.doc)) fail("the saved file is not the document's text");

  // The edit: one left-hand key in the middle raised by 2 cm (Y), and put back (X).
  const auto& hand = model.doc.timeline.track(TrackId::left_hand).keys;
  if (hand.empty()) fail(source + " has no left-hand keys");
  const ui::KeyRef key{TrackId::left_hand, static_cast<int>(hand.size() / 2)};
  const Key original = hand[hand.size() / 2];
  const glm::vec3 x_value = original.position, y_value = original.position + glm::vec3(0.0f, 0.02f, 0.0f);
  Performance y_doc = model.doc;
  y_doc.timeline.track(TrackId::left_hand).keys[hand.size() / 2].position = y_value;
  const std::string y_text = performance_to_json(y_doc);
  if (y_text == *x_text) fail("the two versions are the same");

  auto is_x_or_y = [&](const std::string& path, bool may_be_absent) -> std::string {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return may_be_absent ? "" : "missing";
    const std::optional<std::string> now = read_all(path);
    if (!now) return "unreadable";
    if (*now == *x_text || *now == y_text) return "";
    return "neither version (" + std::to_string(now->size()) + " bytes; the versions are " +
           std::to_string(x_text->size()) + " and " + std::to_string(y_text.size()) + ")";
  };

  // One clean run of 4 cycles: the loop works, ends at X with no autosave and nothing
  // else in the folder; its time gives the span of a cycle.
  const auto t0 = Clock::now();
  const pid_t probe = ::fork();
  if (probe < 0) fail("fork failed");
  if (probe == 0) edit_save_loop(model, key, x_value, y_value, original.yaw, 4, -1);
  int status = 0;
  ::waitpid(probe, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) fail("a save loop that was not killed failed (status " + std::to_string(status) + ")");
  const double cycle_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 4.0;
  if (read_all(file) != *x_text) fail("4 cycles did not end at the first version");
  if (folder_entries(dir) != std::set<std::string>{"perf.json"}) fail("a completed save left something beside " + file);

  const int watch = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (watch < 0 || ::inotify_add_watch(watch, dir.c_str(), IN_CREATE | IN_MODIFY | IN_MOVED_TO | IN_DELETE) < 0) {
    fail("inotify failed");
  }
  alignas(inotify_event) char events[8192];
  auto drain = [&] {
    while (::read(watch, events, sizeof events) > 0) {
    }
  };
  // Waits for inotify events; returns once `count` have come, or one whose name `want`
  // accepts (when given), or after `timeout_ms`.
  auto wait_events = [&](int count, const std::function<bool(std::string_view)>& want, int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    int seen = 0;
    while (Clock::now() < end) {
      pollfd p{watch, POLLIN, 0};
      const int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count());
      if (::poll(&p, 1, std::max(left, 1)) <= 0) continue;
      const ssize_t n = ::read(watch, events, sizeof events);
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(events + at);
        at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
        const std::string_view name = e->len ? std::string_view(e->name) : std::string_view();
        if (want ? want(name) : ++seen >= count) return true;
      }
    }
    return false;
  };

  std::random_device rd;
  const unsigned seed = rd();
  std::mt19937 rng(seed);
  int killed = 0, mid_save = 0, mid_autosave = 0;
  auto trial = [&](int i, const std::function<void()>& when) {
    std::set<std::string> before = folder_entries(dir);
    drain();
    int ready[2];
    if (::pipe(ready) != 0) fail("pipe failed");
    const pid_t child = ::fork();
    if (child < 0) fail("fork failed");
    if (child == 0) {
      ::close(ready[0]);
      edit_save_loop(model, key, x_value, y_value, original.yaw, -1, ready[1]);
    }
    ::close(ready[1]);
    char c = 0;
    (void)!::read(ready[0], &c, 1);
    ::close(ready[0]);
    when();
    ::kill(child, SIGKILL);
    int st = 0;
    ::waitpid(child, &st, 0);
    if (WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) {
      ++killed;
    } else {  // the loop stopped on its own: an editor command failed
      fail("trial " + std::to_string(i) + ": the save loop stopped with status " + std::to_string(st));
    }
    if (std::string why = is_x_or_y(file, false); !why.empty()) fail("trial " + std::to_string(i) + ": " + file + " is " + why);
    if (std::string why = is_x_or_y(autosave, true); !why.empty()) fail("trial " + std::to_string(i) + ": " + autosave + " is " + why);
    for (const std::string& name : folder_entries(dir)) {
      if (before.count(name)) continue;
      if (is_save_temporary_name(name, "perf.json")) ++mid_save;
      if (is_save_temporary_name(name, "perf.json.autosave")) ++mid_autosave;
    }
  };

  for (int i = 0; i < trials; ++i) {
    trial(i, [&] {
      if (i % 2 == 0) {  // anywhere in the first two cycles
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<long>(0, static_cast<long>(2 * cycle_us))(rng)));
      } else {  // a little after one of the first changes in the folder
        wait_events(std::uniform_int_distribution<int>(1, 12)(rng), nullptr, static_cast<int>(4 * cycle_us / 1000) + 1000);
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<long>(0, 1500)(rng)));
      }
    });
  }
  // The instant a temporary of the file, then of the autosave, has been created. (In this
  // order: the second child autosaves before it saves, and leaves the first one's
  // temporary of the file where it is.)
  auto has_temporary_of = [&](const char* base) {
    const std::set<std::string> now = folder_entries(dir);
    return std::any_of(now.begin(), now.end(), [&](const std::string& name) { return is_save_temporary_name(name, base); });
  };
  // (On a busy machine the kill can come late, after the rename: then again, a few times.)
  for (const char* base : {"perf.json", "perf.json.autosave"}) {
    for (int attempt = 0; attempt < 20 && !has_temporary_of(base); ++attempt) {
      trial(trials, [&] {
        if (!wait_events(0, [&](std::string_view name) { return is_save_temporary_name(name, base); },
                         static_cast<int>(4 * cycle_us / 1000) + 1000)) {
          fail(std::string("no temporary of ") + base + " appeared in the save loop");
        }
      });
    }
  }
  const std::set<std::string> left = folder_entries(dir);
  for (const char* base : {"perf.json", "perf.json.autosave"}) {
    if (!has_temporary_of(base)) fail(std::string("the last kills left no temporary of ") + base);
  }
  // The next save - an edit and Ctrl+S, before any autosave - removes what was left.
  if (auto r = ui::set_key_value(model, key, y_value, original.yaw); !r) fail("edit: " + r.error);
  if (auto r = ui::save(model); !r) fail("the final save failed: " + r.error);
  if (read_all(file) != y_text) fail("the final save wrote something else");
  for (const std::string& name : folder_entries(dir)) {
    if (name != "perf.json") fail("after the final save " + dir + " still holds " + name);
  }
  if (killed < trials) fail("only " + std::to_string(killed) + " of the trials were killed");
  if (mid_save < 1 || mid_autosave < 1) {
    fail("too few kills landed while writing (" + std::to_string(mid_save) + " in a save, " + std::to_string(mid_autosave) +
         " in an autosave)");
  }
  std::printf("hostile_editor_save: %d kills (seed %u, cycle %.1f ms: edit, autosave, save of %zu bytes); %d left a temporary"
              " of the file, %d of its autosave; FILE always one of the two complete versions, FILE.autosave absent or"
              " one of them; %zu entries before the next save, only the file after it\n",
              killed, seed, cycle_us / 1000.0, x_text->size(), mid_save, mid_autosave, left.size());
  return 0;
}
