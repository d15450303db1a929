#!/usr/bin/env python3
"""Writes the hostile performance files of this folder from ../perf_small.json.

Each case is one small change to a valid file (or a file of its own): syntax, encoding,
limits, types, names, references, times, the file's length bound and the checks of
meaning. MANIFEST lists every file with the exit code and the exact first line that
`meihua validate FILE` must print (run from this folder); tests/cli/hostile.cmake checks
them. Re-run this script after changing a case, then review and update MANIFEST.
"""
import json, os

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = open(os.path.join(HERE, "..", "perf_small.json"), encoding="utf-8").read()
cases = {}

def raw(name, text):
    cases[name] = text.encode("utf-8") if isinstance(text, str) else text

def sub(name, old, new, count=1):
    assert old in BASE, (name, old)
    raw(name, BASE.replace(old, new, count))

def doc():
    return json.loads(BASE)

def dump(name, d):
    raw(name, json.dumps(d, indent=1))

# ---- valid files (kinds that already pass) ------------------------------------------
raw("ok_small.json", BASE)
raw("ok_minimal.json", '{"format": "meihua-performance", "version": 1}')
raw("ok_crlf.json", BASE.replace("\n", "\r\n"))
raw("ok_unicode_name.json", BASE.replace('"three poles"', '"\u6885\u82b1\u6869 \\u00e9 \\ud83e\\udd81"'))
d = doc(); d["poles"] = []; d["start"] = {"yaw_deg": 0}; d["routine"] = []; d["tracks"] = {}; d["jumps"] = []
dump("ok_empty_lists.json", d)

# ---- syntax -------------------------------------------------------------------------
raw("syntax_empty.json", "")
raw("syntax_only_space.json", "   \n  ")
raw("syntax_bom.json", b"\xef\xbb\xbf" + BASE.encode())
sub("syntax_missing_comma.json", '"version": 1,', '"version": 1')
raw("syntax_trailing_comma_object.json", BASE.rstrip()[:-1].rstrip() + ",\n}\n")
sub("syntax_trailing_comma_array.json", '"radius": 0.14}\n  ]', '"radius": 0.14},\n  ]')
sub("syntax_missing_colon.json", '"fps": 30', '"fps" 30')
sub("syntax_duplicate_key.json", '"fps": 30,', '"fps": 30,\n  "fps": 31,')
sub("syntax_leading_zero.json", '"fps": 30', '"fps": 030')
sub("syntax_bad_fraction.json", '"fps": 30', '"fps": 30.')
sub("syntax_bad_exponent.json", '"fps": 30', '"fps": 3e+')
sub("syntax_lone_minus.json", '"fps": 30', '"fps": -')
sub("syntax_unterminated_string.json", '"name": "three poles"', '"name": "three poles')
sub("syntax_newline_in_string.json", '"name": "three poles"', '"name": "three\npoles"')
sub("syntax_control_in_string.json", '"name": "three poles"', '"name": "three\x01poles"')
sub("syntax_bad_escape.json", '"name": "three poles"', '"name": "three\\qpoles"')
sub("syntax_bad_unicode_escape.json", '"name": "three poles"', '"name": "three\\u12g4"')
sub("syntax_lone_high_surrogate.json", '"name": "three poles"', '"name": "\\ud800x"')
sub("syntax_lone_low_surrogate.json", '"name": "three poles"', '"name": "\\udc00"')
sub("syntax_invalid_literal.json", '"high_arc": false', '"high_arc": fals')
sub("syntax_nan_literal.json", '"fps": 30', '"fps": NaN')
sub("syntax_infinity_literal.json", '"fps": 30', '"fps": Infinity')
sub("syntax_number_garbage.json", '"fps": 30', '"fps": 30fps')
sub("syntax_single_quotes.json", '"name": "three poles"', "'name': 'three poles'")
sub("syntax_comment.json", '"fps": 30,', '"fps": 30, // thirty')
raw("syntax_trailing_text.json", BASE + "\n{}\n")
raw("syntax_truncated_half.json", BASE[: len(BASE) // 2])
raw("syntax_truncated_in_key.json", BASE[: BASE.index('"poser"') + 3])
raw("syntax_truncated_after_colon.json", BASE[: BASE.index('"fps":') + 6])
raw("syntax_unclosed_array.json", BASE.rstrip()[:-1].rstrip())
raw("syntax_deep_nesting.json", '{"format": "meihua-performance", "version": 1, "name": ' + "[" * 70 + "]" * 70 + "}")
raw("syntax_nesting_64_ok_shape.json", '{"format": "meihua-performance", "version": 1, "name": ' + "[" * 63 + "]" * 63 + "}")
raw("syntax_number_overflow.json", BASE.replace('"x": -0.2', '"x": 1e999'))
raw("syntax_negative_overflow.json", BASE.replace('"x": -0.2', '"x": -1e400'))

# ---- encoding -----------------------------------------------------------------------
raw("utf8_invalid_in_name.json", BASE.encode().replace(b'"three poles"', b'"three \xff poles"'))
raw("utf8_invalid_in_key.json", BASE.encode().replace(b'"fps"', b'"f\xc3ps"'))
raw("utf8_overlong.json", BASE.encode().replace(b'"three poles"', b'"\xc0\xafthree"'))
raw("utf8_truncated_sequence.json", BASE.encode().replace(b'"three poles"', b'"three\xe6\x88"'))
raw("utf16_file.json", BASE.encode("utf-16"))
raw("utf8_long_name.json", BASE.replace('"three poles"', '"' + "y" * 5000 + '"'))

# ---- top level ----------------------------------------------------------------------
raw("top_array.json", "[1, 2, 3]")
raw("top_number.json", "42")
raw("top_null.json", "null")
raw("top_string.json", '"meihua-performance"')
sub("format_missing.json", '"format": "meihua-performance",\n', "")
sub("format_wrong.json", '"meihua-performance"', '"maya-scene"')
sub("format_not_string.json", '"format": "meihua-performance"', '"format": 1')
sub("version_missing.json", '"version": 1,\n', "")
sub("version_3.json", '"version": 1', '"version": 3')
sub("version_fraction.json", '"version": 1', '"version": 1.5')
sub("version_huge.json", '"version": 1', '"version": 99999999999999999999999')
sub("version_negative_huge.json", '"version": 1', '"version": -9999999999999')
sub("version_string.json", '"version": 1', '"version": "1"')
sub("unknown_root_field.json", '"fps": 30,', '"fps": 30,\n  "frames_per_second": 30,')
sub("name_number.json", '"three poles"', '7')
sub("fps_zero.json", '"fps": 30', '"fps": 0')
sub("fps_negative.json", '"fps": 30', '"fps": -24')
sub("fps_huge.json", '"fps": 30', '"fps": 5000')
sub("fps_string.json", '"fps": 30', '"fps": "30"')
sub("fps_null.json", '"fps": 30', '"fps": null')
sub("g_zero.json", '"g": 9.81', '"g": 0')
sub("g_true.json", '"g": 9.81', '"g": true')

# ---- poles --------------------------------------------------------------------------
d = doc(); d["poles"] = {"0": d["poles"][0]}; dump("poles_not_array.json", d)
d = doc(); d["poles"][0] = 5; dump("pole_not_object.json", d)
d = doc(); d["poles"][1]["id"] = 0; dump("pole_duplicate_id.json", d)
d = doc(); d["poles"][1]["id"] = -1; dump("pole_negative_id.json", d)
d = doc(); d["poles"][1]["id"] = 99999999999999; dump("pole_id_too_large.json", d)
d = doc(); d["poles"][1]["id"] = 1.5; dump("pole_id_fraction.json", d)
d = doc(); del d["poles"][1]["radius"]; dump("pole_missing_radius.json", d)
d = doc(); d["poles"][1]["height"] = 0; dump("pole_zero_height.json", d)
d = doc(); d["poles"][1]["radius"] = -0.1; dump("pole_negative_radius.json", d)
d = doc(); d["poles"][1]["x"] = 1e39; dump("pole_x_beyond_float.json", d)
d = doc(); d["poles"][1]["colour"] = "red"; dump("pole_unknown_field.json", d)
d = doc(); d["start"]["right_pole"] = 3; dump("start_unknown_pole.json", d)
d = doc(); d["start"]["yaw_deg"] = 1e7; dump("start_yaw_huge.json", d)
d = doc(); d["start"] = [0, 1]; dump("start_not_object.json", d)

# ---- routine ------------------------------------------------------------------------
d = doc(); d["routine"][0]["kind"] = "dance"; dump("routine_unknown_kind.json", d)
d = doc(); d["routine"][0]["name"] = "AS99"; dump("routine_unknown_action.json", d)
d = doc(); d["routine"][0]["name"] = "AS7"; dump("routine_action_is_jump.json", d)
d = doc(); d["routine"][1]["name"] = "flying"; dump("routine_unknown_jump_kind.json", d)
d = doc(); d["routine"][2]["name"] = "HA99"; dump("routine_unknown_gesture.json", d)
d = doc(); d["routine"][0]["name"] = ""; dump("routine_empty_name.json", d)
d = doc(); del d["routine"][0]["kind"]; dump("routine_missing_kind.json", d)
d = doc(); d["routine"][1]["duration"] = -1; dump("routine_negative_duration.json", d)
d = doc(); d["routine"][1]["duration"] = 1e8; dump("routine_duration_too_long.json", d)
d = doc(); d["routine"][1]["v0"] = 0; dump("routine_zero_v0.json", d)
d = doc(); d["routine"][1]["high_arc"] = "yes"; dump("routine_high_arc_string.json", d)
d = doc(); d["routine"][1]["left_pole"] = 42; dump("routine_unknown_pole.json", d)
d = doc(); d["routine"][2]["params"] = [0.3]; dump("routine_params_array.json", d)
d = doc(); d["routine"][2]["params"] = {"": 0.3}; dump("routine_params_empty_name.json", d)
d = doc(); d["routine"][2]["params"] = {"lift": "high"}; dump("routine_params_string.json", d)

# ---- version 2: lengths in beats, exaggeration, timing -------------------------------
def doc2():
    d = doc(); d["version"] = 2
    for r in d["routine"]:
        if "duration" in r: r["beats"] = r.pop("duration") * 2
    return d
dump("ok_version_2.json", doc2())
d = doc2(); d["routine"][1]["duration"] = 1.5; dump("v2_routine_duration.json", d)
d = doc2(); d["routine"][1]["beats"] = -2; dump("v2_routine_negative_beats.json", d)
d = doc2(); d["routine"][1]["exaggerate"] = 2.5; dump("v2_routine_exaggerate_high.json", d)
d = doc2(); d["rhythm"] = {"exaggerate": -1}; dump("v2_rhythm_exaggerate_negative.json", d)
d = doc2(); d["rhythm"] = {"swing": 0.1}; dump("v2_rhythm_unknown_field.json", d)
d = doc2(); d["routine"][1]["timing"] = {"swing": 0.6}; dump("v2_timing_swing_too_far.json", d)
d = doc2(); d["routine"][1]["timing"] = {"accent": 9}; dump("v2_timing_accent_past_end.json", d)
d = doc2(); d["routine"][1]["timing"] = {"hold": "long"}; dump("v2_timing_hold_string.json", d)
d = doc(); d["routine"][1]["beats"] = 3; dump("v1_routine_beats.json", d)

# ---- tracks and keys ----------------------------------------------------------------
d = doc(); d["tracks"]["tail"] = []; dump("track_unknown.json", d)
d = doc(); d["tracks"]["pelvis"] = {}; dump("track_not_array.json", d)
d = doc(); d["tracks"]["pelvis"][0] = "key"; dump("key_not_object.json", d)
d = doc(); del d["tracks"]["pelvis"][1]["t"]; dump("key_missing_t.json", d)
d = doc(); d["tracks"]["left_hand"][0]["t"] = -0.5; dump("key_negative_t.json", d)
d = doc(); d["tracks"]["left_hand"][1]["t"] = 1e8; dump("key_t_1e8.json", d)
d = doc(); d["tracks"]["left_hand"][1]["t"] = 1e300; dump("key_t_1e300.json", d)
d = doc(); d["tracks"]["left_hand"][1]["t"] = 2147483647.5; dump("key_t_int_max.json", d)
d = doc(); d["tracks"]["pelvis"][2]["t"] = 0.25; dump("key_time_backwards.json", d)
d = doc(); d["tracks"]["pelvis"][2]["t"] = 0.5; dump("key_time_repeated.json", d)
d = doc(); d["tracks"]["pelvis"][0]["poser"] = "PX9"; dump("key_unknown_poser.json", d)
d = doc(); d["tracks"]["pelvis"][0]["interp"] = "cubic"; dump("key_unknown_interp.json", d)
d = doc(); d["tracks"]["pelvis"][0]["ease"] = [0.1, 0.2, 0.3]; dump("key_ease_three.json", d)
d = doc(); d["tracks"]["pelvis"][0]["ease"] = [1.5, 0, 0.5, 1]; dump("key_ease_x_outside.json", d)
d = doc(); d["tracks"]["pelvis"][0]["position"] = [0, 2.1]; dump("key_position_two.json", d)
d = doc(); d["tracks"]["pelvis"][0]["position"] = "0 2.1 0"; dump("key_position_string.json", d)
d = doc(); d["tracks"]["pelvis"][0]["position"] = [0, None, 0]; dump("key_position_null.json", d)
d = doc(); d["tracks"]["pelvis"][0]["yaw_deg"] = 2e6; dump("key_yaw_huge.json", d)
d = doc(); d["tracks"]["left_foot"][0]["pole"] = 42; dump("key_unknown_pole.json", d)
d = doc(); d["tracks"]["left_foot"][0]["group"] = -1; dump("key_negative_group.json", d)
d = doc(); d["tracks"]["left_foot"][0]["group"] = 1.5; dump("key_fraction_group.json", d)
d = doc(); d["tracks"]["left_foot"][0]["size"] = 9; dump("key_unknown_field.json", d)
d = doc(); d["tracks"]["left_arm_swivel"] = [{"t": 0, "poser": "manual", "position": [0, 0, 0]}]
dump("key_swivel_with_position.json", d)
d = doc(); d["tracks"]["left_arm_swivel"] = [{"t": 0, "poser": "manual", "swivel_deg": 5e6}]
dump("key_swivel_huge.json", d)
d = doc(); d["poles"][0]["x"] = 100; dump("meaning_pole_moved_away.json", d)
d = doc(); d["tracks"]["right_foot"][0]["position"] = [0.2, 0.2, 0]; dump("meaning_foot_below_pole_top.json", d)
d = doc(); d["tracks"]["pelvis"][3]["position"] = [100, 2.5, 1.1]; dump("meaning_ballistic_too_far.json", d)
d = doc(); d["tracks"]["pelvis"][3]["t"] = 1.01; d["tracks"]["pelvis"][3]["position"] = [0, 2.5, 2.1]
dump("meaning_ballistic_too_fast.json", d)

# ---- jumps --------------------------------------------------------------------------
d = doc(); d["jumps"] = {"0": 1}; dump("jumps_not_array.json", d)
d = doc(); d["jumps"][0]["landing"] = 0.1; dump("jump_landing_before_takeoff.json", d)
d = doc(); d["jumps"][0]["anticipate_start"] = -1; dump("jump_negative_time.json", d)
d = doc(); d["jumps"][0]["recover_end"] = 1e9; dump("jump_time_too_long.json", d)
d = doc(); d["jumps"][0]["routine_index"] = 9; dump("jump_routine_index_outside.json", d)
d = doc(); d["jumps"][0]["to_pole"] = 8; dump("jump_unknown_pole.json", d)
d = doc(); d["jumps"].append(dict(d["jumps"][0])); d["jumps"][1]["anticipate_start"] = 0.0
d["jumps"][1]["takeoff"] = 0.1; d["jumps"][1]["landing"] = 0.2; d["jumps"][1]["recover_end"] = 0.3
dump("jumps_out_of_order.json", d)

# ---- many errors --------------------------------------------------------------------
d = doc(); d["poles"] = [{"id": i, "x": 0, "z": 0, "height": -1, "radius": 0.1} for i in range(30)]
d["start"] = {"yaw_deg": 0}; d["routine"] = []; d["tracks"] = {}; d["jumps"] = []
dump("many_errors.json", d)

for name, data in cases.items():
    if data is None:
        continue
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
print(len([c for c in cases.values() if c is not None]), "files")
