// meihua editor: everything the editor knows, without any drawing (no ImGui, no Vulkan).
//
// The document is a Performance; it changes only through the commands in ui/commands.h,
// which go through `history`, so every change can be undone back to the file as loaded.
// Selection, the timeline view, the clipboard and the autosave clock are editor state:
// not saved, not undone.
#pragma once

#include "core/performance.h"
#include "ui/history.h"
#include "ui/timeline_view.h"

#include <compare>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace meihua::ui {

// One key of the document: its track and its index in that track's key list.
struct KeyRef {
  TrackId track = TrackId::pelvis;
  int index = 0;
  auto operator<=>(const KeyRef&) const = default;
};

struct Selection {
  std::set<KeyRef> keys;            // selected keys
  std::optional<KeyRef> active;     // the key last clicked (the curve editor's focus)
  TrackId track = TrackId::pelvis;  // the track new keys go on and the curve editor shows
  int jump = -1;                    // index into timeline.jumps shown in the jump panel, -1 none

  bool contains(const KeyRef& k) const { return keys.count(k) != 0; }
  // Click: only k. Shift-click: toggle k, keeping the rest.
  void click(const KeyRef& k, bool shift);
  // Box select: every key of tracks [first, last] with time in [t0, t1]; `additive`
  // (shift) adds to the selection, otherwise replaces it.
  void box(const Performance& doc, double t0, double t1, TrackId first, TrackId last, bool additive);
  void select_all(const Performance& doc);
  void clear();
  // Drops refs that no longer name a key (after undo, delete) and a jump index past the end.
  void prune(const Performance& doc);
};

// Where and how a jump of the document flies (docs/design.md §6), recomputed after every edit.
struct JumpStatus {
  bool reachable = false;
  double distance = 0.0;     // R, horizontal takeoff -> landing pole, metres
  double rise = 0.0;         // Δh, landing minus takeoff pole height, metres
  double v0 = 0.0;           // m/s, from the routine item
  bool high_arc = false;
  double theta = 0.0;        // takeoff angle, radians (reachable only)
  double apex = 0.0;         // H above takeoff, metres (reachable only)
  double flight_time = 0.0;  // seconds (reachable only)
  double least_v0 = 0.0;     // the least launch speed that reaches the landing pole
  // R and Δh are between the pelvis keys at takeoff and landing (the centre of mass,
  // core/choreography/jump.h) when the timeline has them, else between the two pole tops.
  std::string problem;       // one line when unreachable or malformed, else empty
};

// Copied keys, times relative to the earliest copied key.
struct Clipboard {
  std::vector<std::pair<TrackId, Key>> keys;
  bool empty() const { return keys.empty(); }
};

struct ModelCaches;  // ui/model_caches.h

// Owns the model's caches (made on first use). A copy starts empty: the caches describe
// the model they were made for.
class ModelCachesHolder {
 public:
  ModelCachesHolder();
  ~ModelCachesHolder();
  ModelCachesHolder(const ModelCachesHolder&);
  ModelCachesHolder& operator=(const ModelCachesHolder&);
  ModelCaches& get() const { return *caches_; }

 private:
  std::unique_ptr<ModelCaches> caches_;
};

struct EditorModel {
  Performance doc;
  std::string path;              // file the document came from and saves to; "" = demo
  History history;
  uint64_t saved_revision = 0;   // history revision that matches the file on disk
  Selection selection;
  TimelineView view;
  Clipboard clipboard;
  bool ripple = false;           // retiming moves every later key along
  std::vector<JumpStatus> jumps; // one per timeline.jumps entry
  std::string status;            // last message for the status bar (errors of commands)
  uint64_t epoch = 0;            // new at each reset(), unique across models: a revision names a state within one epoch

  // Autosave: every `autosave_interval` seconds while there are unsaved edits the
  // document is written to autosave_path() (removed again on save).
  double autosave_interval = 30.0;
  double autosave_pending_since = -1.0;  // clock time of the first edit not yet autosaved
  uint64_t autosaved_revision = 0;

  // What the commands derive from the document and keep between calls (generation, item
  // rhythm), keyed by the document's state.
  ModelCachesHolder caches;

  bool dirty() const { return history.revision() != saved_revision; }
  double duration() const { return doc.timeline.duration(); }
  // path + ".autosave", or "" for a document with no file.
  std::string autosave_path() const;

  // Replace the document (history cleared, clean) and refresh derived state.
  void reset(Performance performance, std::string file_path);
  // Call after any change of `doc` (commands do): prunes the selection, refreshes `jumps`.
  void refresh();
};

// Status of every jump of `doc` from its routine item and poles.
std::vector<JumpStatus> compute_jump_status(const Performance& doc);
JumpStatus compute_jump_status(const Performance& doc, const JumpSpan& span);

}  // namespace meihua::ui
