// The malformed-input corpus: each BVH text, byte for byte, with the exact error the
// reader must give for it (parsed with source name NAME). Generated once from the former
// tests/data/malformed/*.bvh files; edit it by hand now. Bytes outside printable ASCII are
// \x escapes (a BOM, CRLF line ends, binary garbage).
#pragma once

#include <string_view>

namespace malformed {

struct Case {
    const char* name;
    std::string_view text;
    const char* expected;   // Error::str()
};

using namespace std::string_view_literals;

// The hierarchy most cases share: a root with three position channels and an end site
// (10 lines). A macro so that it joins the case's own string literals at compile time.
#define FS_MINIMAL_HIERARCHY                                                               \
    "HIERARCHY\n"                                                                          \
    "ROOT Hips\n"                                                                          \
    "{\n"                                                                                  \
    "\tOFFSET 0 0 0\n"                                                                     \
    "\tCHANNELS 3 Xposition Yposition Zposition\n"                                         \
    "\tEnd Site\n"                                                                         \
    "\t{\n"                                                                                \
    "\t\tOFFSET 0 1 0\n"                                                                   \
    "\t}\n"                                                                                \
    "}\n"


inline constexpr Case kCases[] = {
    {"binary_garbage.bvh",
         "HIERARCHY\n"
         "ROOT \x01\x02\n"
         "MOTION\x00\xff\xfe\n"""sv,
     "binary_garbage.bvh:2:6: expected a printable joint name after ROOT, found '\\x01\\x02'"},
    {"bom_error_column.bvh",
         "\xef\xbb\xbfHIERACHY\n"""sv,
     "bom_error_column.bvh:1:1: expected HIERARCHY at the start of a BVH file, found 'HIERACHY'"},
    {"channel_duplicate.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Xposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channel_duplicate.bvh:5:33: duplicate channel 'Xposition' in joint 'Hips'"},
    {"channel_unknown.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Wrotation Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channel_unknown.bvh:5:23: expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation; 3 declared), found 'Wrotation'"},
    {"channels_7.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 7 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channels_7.bvh:5:11: expected a channel count (0 to 6) after CHANNELS, found '7'"},
    {"channels_negative.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS -1 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channels_negative.bvh:5:11: expected a channel count (0 to 6) after CHANNELS, found '-1'"},
    {"channels_not_int.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS three Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channels_not_int.bvh:5:11: expected a channel count (0 to 6) after CHANNELS, found 'three'"},
    {"channels_too_few_names.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 6 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "channels_too_few_names.bvh:6:2: expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation; 6 declared), found 'End'"},
    {"crlf_error_column.bvh",
         "HIERARCHY\r\n"
         "ROOT Hips\r\n"
         "{\r\n"
         "\tOFFSET 0 0 0\r\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\r\n"
         "\tEnd Site\r\n"
         "\t{\r\n"
         "\t\tOFFSET 0 1 0\r\n"
         "\t}\r\n"
         "}\r\n"
         "MOTION\r\n"
         "Frames: 2\r\n"
         "Frame Time: 0.0333333\r\n"
         "0 0 0\r\n"
         "1 x 1\r\n"""sv,
     "crlf_error_column.bvh:15:3: expected a number (frame 2, channel 2), found 'x'"},
    {"empty.bvh",
         """"sv,
     "empty.bvh:1:1: expected HIERARCHY at the start of a BVH file, found end of file"},
    {"end_site_channels.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"""sv,
     "end_site_channels.bvh:9:12: expected CHANNELS 0 in an End Site, found '3'"},
    {"end_site_child.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t\tJOINT Toe\n"
         "\t}\n"
         "}\n"""sv,
     "end_site_child.bvh:9:3: expected '}' to close the End Site of 'Hips', found 'JOINT'"},
    {"end_without_site.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Sight\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"""sv,
     "end_without_site.bvh:6:6: expected 'Site' after 'End', found 'Sight'"},
    {"extra_close_brace.bvh",
         FS_MINIMAL_HIERARCHY
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "extra_close_brace.bvh:11:1: expected ROOT or MOTION, found '}'"},
    {"frame_time_missing.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frame_time_missing.bvh:13:1: expected 'Frame Time:' after the frame count, found '0'"},
    {"frame_time_nan.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: nan\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frame_time_nan.bvh:13:13: expected a finite number after Frame Time:, found 'nan'"},
    {"frame_time_negative.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: -0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frame_time_negative.bvh:13:13: expected a positive frame time after Frame Time:, found '-0.0333333'"},
    {"frame_time_zero.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frame_time_zero.bvh:13:13: expected a positive frame time after Frame Time:, found '0'"},
    {"frames_billion.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 1000000000\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frames_billion.bvh:12:9: Frames: 1000000000 exceeds the limit of 10000000 frames"},
    {"frames_negative.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: -2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frames_negative.bvh:12:9: expected a frame count after Frames:, found '-2'"},
    {"frames_no_colon.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frames_no_colon.bvh:12:1: expected 'Frames:' after MOTION, found 'Frames'"},
    {"frames_not_int.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2.5\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "frames_not_int.bvh:12:9: expected a frame count after Frames:, found '2.5'"},
    {"frames_overflow.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 99999999999999999999999\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"""sv,
     "frames_overflow.bvh:12:9: expected a frame count after Frames:, found '99999999999999999999999'"},
    {"garbage_after_hierarchy.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTON\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"""sv,
     "garbage_after_hierarchy.bvh:11:1: expected ROOT or MOTION, found 'MOTON'"},
    {"joint_outside_root.bvh",
         "HIERARCHY\n"
         "JOINT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "}\n"""sv,
     "joint_outside_root.bvh:2:1: expected ROOT, found 'JOINT'"},
    {"last_line_too_long.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1 1\n"""sv,
     "last_line_too_long.bvh:15:7: expected a line break after the 3 values of frame 2 (one frame per line), found '1'"},
    {"line_too_long.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0 0\n"
         "1 1 1\n"""sv,
     "line_too_long.bvh:14:7: expected a line break after the 3 values of frame 1 (one frame per line), found '0'"},
    {"line_too_short.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0\n"
         "1 1 1\n"""sv,
     "line_too_short.bvh:14:4: expected 3 values in frame 1, found 2 on its line"},
    {"missing_open_brace.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"""sv,
     "missing_open_brace.bvh:3:2: expected '{' after joint 'Hips', found 'OFFSET'"},
    {"more_frames_than_declared.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"
         "2 2 2\n"""sv,
     "more_frames_than_declared.bvh:16:1: expected end of file after the 2 frames declared by Frames:, found '2'"},
    {"motion_inside_joint.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "motion_inside_joint.bvh:10:1: expected '}' to close joint 'Hips' before MOTION, found 'MOTION'"},
    {"no_data.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 3\n"
         "Frame Time: 0.0333333\n"""sv,
     "no_data.bvh:14:1: expected 3 frames of 3 values after Frame Time:, found end of file"},
    {"no_full_frame.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 3\n"
         "Frame Time: 0.0333333\n"
         "0 0"""sv,
     "no_full_frame.bvh:14:4: expected 3 values in frame 1, found end of file after 2"},
    {"no_motion.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"""sv,
     "no_motion.bvh:11:1: expected ROOT or MOTION, found end of file"},
    {"no_root.bvh",
         "HIERARCHY\n"
         "MOTION\n"
         "Frames: 0\n"
         "Frame Time: 0.1\n"""sv,
     "no_root.bvh:2:1: expected ROOT, found 'MOTION'"},
    {"not_bvh.bvh",
         "hello world\n"""sv,
     "not_bvh.bvh:1:1: expected HIERARCHY at the start of a BVH file, found 'hello'"},
    {"offset_abc.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 abc 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "offset_abc.bvh:4:11: expected a number after OFFSET, found 'abc'"},
    {"offset_missing.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "offset_missing.bvh:4:2: expected OFFSET in joint 'Hips', found 'CHANNELS'"},
    {"offset_short.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "offset_short.bvh:5:2: expected a number after OFFSET, found 'CHANNELS'"},
    {"root_inside_root.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tROOT Other\n"
         "\t{\n"
         "\t\tOFFSET 0 0 0\n"
         "\t}\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"""sv,
     "root_inside_root.bvh:6:2: expected JOINT, End Site or '}' in joint 'Hips', found 'ROOT'"},
    {"root_no_name.bvh",
         "HIERARCHY\n"
         "ROOT\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 1\n"""sv,
     "root_no_name.bvh:2:5: expected a joint name after ROOT, found end of line"},
    {"unclosed_joint.bvh",
         "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 3 Xposition Yposition Zposition\n"
         "\tEnd Site\n"
         "\t{\n"
         "\t\tOFFSET 0 1 0\n"
         "\t}\n"""sv,
     "unclosed_joint.bvh:10:1: expected JOINT, End Site or '}' in joint 'Hips', found end of file"},
    {"value_comma.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0,0 0 0\n"
         "1 1 1\n"""sv,
     "value_comma.bvh:14:1: expected a number (frame 1, channel 1), found '0,0'"},
    {"value_inf.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1 -inf\n"""sv,
     "value_inf.bvh:15:5: expected a finite number (frame 2, channel 3), found '-inf'"},
    {"value_junk.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1.0abc 1\n"""sv,
     "value_junk.bvh:15:3: expected a number (frame 2, channel 2), found '1.0abc'"},
    {"value_nan.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 NaN 1\n"""sv,
     "value_nan.bvh:15:3: expected a finite number (frame 2, channel 2), found 'NaN'"},
    {"value_overflow.bvh",
         FS_MINIMAL_HIERARCHY
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.0333333\n"
         "0 0 0\n"
         "1 1e400 1\n"""sv,
     "value_overflow.bvh:15:3: expected a finite number (frame 2, channel 2), found '1e400'"},
};

}  // namespace malformed

#undef FS_MINIMAL_HIERARCHY
