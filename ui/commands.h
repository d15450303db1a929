// meihua editor: the commands, the only code that changes the document (no ImGui).
//
// Each command validates its input, then changes model.doc through model.history (so it
// can be undone) and refreshes the derived state; a refused command changes nothing and
// says why in Result::error (also copied to model.status). Panels call these and nothing
// else to edit; the tests call them the same way.
//
// Gestures that run over many frames (dragging keys, handles, jump sliders) take a
// merge id: every call with the same id between begin and end folds into one undo entry.
#pragma once

#include "ui/editor_model.h"
#include "ui/result.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace meihua::ui {

// A fresh id for one gesture (never 0).
uint64_t next_merge_id();

// A refused command: `message` goes to model.status and into the Result.
Result command_failed(EditorModel& model, std::string message);

// ---- undo / redo --------------------------------------------------------------------
Result undo(EditorModel& model);
Result redo(EditorModel& model);

// ---- retiming keys (drag in the timeline, or a numeric time) ------------------------
// A key drag: captured once when the drag starts, applied with the total offset so far.
struct KeyDrag {
  std::vector<KeyRef> moving;          // selected keys plus, with ripple, every later key
  std::vector<double> original_times;  // per moving key
  KeyRef anchor{};                     // the key under the mouse (snaps to frames)
  double min_delta = 0.0, max_delta = 0.0;  // offsets that keep every track in order (no gap)
  double floor_delta = 0.0;                 // offset that puts the earliest moving key at t = 0
  struct SpanTime {
    size_t jump = 0;
    int field = 0;          // 0 anticipate_start, 1 takeoff, 2 landing, 3 recover_end
    double original = 0.0;
  };
  std::vector<SpanTime> span_times;  // jump span times that move with the keys
  uint64_t merge = 0;
};
// Starts dragging the selection (which must be non-empty; anchor defaults to the active
// key). With `ripple`, every key (on any track) later than the latest selected key, and
// the jump spans after it, move too.
Result begin_key_drag(EditorModel& model, KeyDrag& drag, bool ripple);
// Moves the dragged keys by `delta` seconds from where they were at begin_key_drag.
// The offset is clamped so no key passes a key that does not move (they stay at least a
// frame apart, or 1 ms when `free`), then the anchor snaps to a whole frame unless
// `free` (the modifier is held). Ease handles are fractions, so curves keep their shape.
Result drag_keys(EditorModel& model, const KeyDrag& drag, double delta, bool free);
// Ends the gesture (the next drag is a new undo entry).
void end_drag(EditorModel& model);
// One-shot retime of one key to time t (numeric field), same rules as a drag.
Result set_key_time(EditorModel& model, const KeyRef& key, double t, bool free);

// ---- inserting, deleting, copying keys --------------------------------------------
// Inserts a key on `track` at time t (snapped to a frame unless free) holding the
// track's current value there, so the motion passes through the same point; it takes
// the interpolation of the segment it splits (a split ballistic flight is the same
// parabola). Refused when a key already sits within half a frame. Selects the new key.
Result insert_key(EditorModel& model, TrackId track, double t, bool free = false);
// Deletes the selected keys.
Result delete_selected(EditorModel& model);
// Copies the selected keys to model.clipboard (not a document change).
Result copy_selected(EditorModel& model);
// Pastes the clipboard with its earliest key at time t (snapped); a pasted key replaces
// any key within half a frame of it. Selects the pasted keys.
Result paste(EditorModel& model, double t, bool free = false);

// ---- easing ---------------------------------------------------------------------------
enum class EasePreset { hold, linear, ease_in, ease_out, ease_in_out };
// Sets the segment after each selected key (ballistic flights are left alone; refused
// when nothing else is selected).
Result apply_preset(EditorModel& model, EasePreset preset);
// Sets one key's ease exactly (numeric fields). x1, x2 in [0,1]; y free but finite.
Result set_ease(EditorModel& model, const KeyRef& key, const Ease& ease, uint64_t merge = 0);
// Dragging a Bezier handle (1: the one after the key, P1; 2: the one before the next
// key, P2) in the unit timing square of the segment.
struct HandleDrag {
  KeyRef key{};
  int handle = 1;
  glm::vec2 original{0.0f};  // (x, y) at the start of the drag
  uint64_t merge = 0;
};
Result begin_handle_drag(EditorModel& model, HandleDrag& drag, const KeyRef& key, int handle);
// Moves the handle by `delta` (unit-square coordinates) from its original place; with
// `lock_axis` (shift) only along the axis the motion is larger in. x is clamped to [0,1].
Result drag_handle(EditorModel& model, const HandleDrag& drag, glm::vec2 delta, bool lock_axis);

// ---- values ---------------------------------------------------------------------------
// Sets a key's value exactly (position; yaw radians; swivel tracks use position.x).
Result set_key_value(EditorModel& model, const KeyRef& key, const glm::vec3& position, float yaw, uint64_t merge = 0);

// ---- jumps ----------------------------------------------------------------------------
// Sets the launch speed and arc of jump `jump` (an index into timeline.jumps) in its
// routine item. When the landing pole is reachable the flight is retimed to the new
// flight time: keys inside the flight scale with it, the landing and everything after
// shift. When it is not, the new parameters are kept, the jump is flagged unreachable
// (model.jumps[jump].least_v0 says what would work) and the keys are left as they were.
Result set_jump(EditorModel& model, int jump, const JumpParams& params, uint64_t merge = 0);
// Sets the performance's gravity (> 0, m/s²) and retimes every reachable jump.
Result set_gravity(EditorModel& model, double g, uint64_t merge = 0);
// Regenerates every key and jump span from the routine (core/choreography/choreography.h), as one
// undoable edit; a routine that cannot be generated is refused and nothing changes.
Result regenerate(EditorModel& model);

// ---- files ----------------------------------------------------------------------------
// Loads `path` into a fresh model (history cleared, clean). Errors name file:line:col.
Result open_file(EditorModel& model, const std::string& path);
// Saves atomically to `path` ("" = model.path); success makes the document clean,
// sets model.path and removes the autosave file.
Result save(EditorModel& model, const std::string& path = "");
// Call every frame with a monotonic clock (seconds): writes the autosave file when
// there are edits not yet autosaved and the interval has passed since the last one.
// Returns true when it wrote.
bool autosave_tick(EditorModel& model, double now);
// An autosave file for model.path newer than the file itself (crash recovery), or "".
std::string pending_autosave(const EditorModel& model);
// Replaces the document by the autosave file's content as one undoable edit (so undo
// goes back to the file on disk); the document is then dirty.
Result recover_autosave(EditorModel& model);
// Removes the autosave file (the user declined to recover it).
void discard_autosave(EditorModel& model);
// The user closes and throws the unsaved edits away: the autosave file goes too (else the
// next launch would offer to recover exactly what was discarded), and no new one is written.
void close_without_saving(EditorModel& model);

}  // namespace meihua::ui
