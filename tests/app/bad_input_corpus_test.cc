// The bad-input corpus: the vfgrasp binary on malformed inputs (their count: tests/README.md,
// "Reliability"). Each case writes its files into a fresh folder, runs the CLI there as a child
// process and checks that the input is refused as input: exit code 2, a message that starts with
// "error: " (never "internal error"), names the file as it was given and, for a key in a file,
// "FILE:LINE: key 'a.b.c'"; and nothing is written: no --out folder, no staging folder, every
// file of the case intact.
//
// The cases are mutations of the repository's own files (experiments/fig4.yaml, the default
// camera, vision and tag files, experiments/occlusion_sweep.yaml and experiments/dataset.yaml),
// read at run time, so the corpus follows the formats as they change. All cases run in one TEST
// that lists every failing case with its command and stderr; the folders of failing cases stay
// under $TMPDIR/vfgrasp_corpus/ to rerun them by hand (VFGRASP_CORPUS_KEEP=1 keeps them all).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// In file texts, arguments and expected messages: the case's folder (absolute).
const std::string kDir = "@DIR@";
// As the text of a file: a 17 MiB file (larger than the 16 MiB a vfgrasp file may have).
const std::string kBigFile = "@17MiB@";
// A case still running after kKillAfter hangs: it is killed, and fails by its exit code (no case
// is judged by its time; the slowest are only printed).
constexpr double kKillAfter = 30.0;

struct Case {
  std::string name;                          // also the name of its folder
  std::map<std::string, std::string> files;  // path relative to the case folder -> text
  std::vector<std::string> args;             // after the executable
  std::vector<std::string> expect;           // substrings of stderr
  bool line_and_key = false;                 // stderr has "FILE:LINE: key '...'"
  std::vector<std::string> reject = {};      // substrings stderr must not have
  std::string cwd = {};                      // where it runs, relative to the case folder
};

std::string ReadFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// `text` with its one occurrence of `from` replaced (the base files must still have it).
std::string Swap(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("base file lacks '" + from + "'");
  return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string BigFileText() {
  std::string text;
  text.reserve(17u << 20);
  while (text.size() < (17u << 20)) text += "# filler line of a 17 MiB file\n";
  return text;
}

// The valid files every case starts from, by their name in the case folder.
std::map<std::string, std::string> BaseFiles() {
  const fs::path root = VFGRASP_SOURCE_ROOT;
  std::string scenario = ReadFile(root / "experiments" / "fig4.yaml");
  scenario = Swap(scenario, "../assets/cameras/default.yaml", "camera.yaml");
  scenario = Swap(scenario, "../assets/prism_tags.yaml", "tags.yaml");
  scenario = Swap(scenario, "../assets/vision/default.yaml", "vision.yaml");
  scenario = ReplaceAll(scenario, "../assets/", (root / "assets").string() + "/");
  const std::string sweep = Swap(ReadFile(root / "experiments" / "occlusion_sweep.yaml"),
                                 "base: fig4.yaml", "base: scenario.yaml");
  const std::string dataset = Swap(ReadFile(root / "experiments" / "dataset.yaml"),
                                   "base_scenario: fig4.yaml", "base_scenario: scenario.yaml");
  return {{"scenario.yaml", scenario},
          {"camera.yaml", ReadFile(root / "assets" / "cameras" / "default.yaml")},
          {"vision.yaml", ReadFile(root / "assets" / "vision" / "default.yaml")},
          {"tags.yaml", ReadFile(root / "assets" / "prism_tags.yaml")},
          {"sweep.yaml", sweep},
          {"dataset.yaml", dataset},
          {"sentinel/keep.txt", "written by the test; must survive every case\n"},
          {"sentinel/sub/notes.txt", "nested sentinel\n"}};
}

// ---------------------------------------------------------------------------------------------
// Mutations of the base files.

enum class Check { kKey, kLine, kFile };  // "FILE:LINE: key 'K'", "FILE:LINE: ", "FILE"

// "@@" at the start of a line of Mutation::text marks the line of the key (default: the first).
const std::string kKeyLine = "@@";
// Mutation::reason for a key given twice: "given twice, on line A and on line B".
const std::string kTwice = "@TWICE@";

struct Mutation {
  std::string name;
  std::string file;    // the base file edited, e.g. "camera.yaml"
  bool insert;         // insert `text` after the anchor line, else replace the anchor line
  std::string anchor;  // the start of the line to edit (the first line that starts so)
  std::string text;    // one or more lines
  std::string key;     // the key path the message names
  std::string reason;  // a substring of the message ("" for any)
  Check check = Check::kKey;
  std::map<std::string, std::string> extra = {};  // more files the case writes
};

constexpr bool I = true;   // insert after the anchor
constexpr bool R = false;  // replace the anchor line

struct Edited {
  std::string text;
  int line;   // 1-based number of the key's line
  int first;  // for kTwice: the first line that starts like the key's line
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

Edited Edit(const std::string& text, const Mutation& m) {
  const std::vector<std::string> lines = Lines(text);
  std::vector<std::string> added = Lines(m.text);
  if (added.empty()) added.push_back("");
  int offset = 0;  // of the key's line in `added`
  for (std::size_t k = 0; k < added.size(); ++k)
    if (added[k].rfind(kKeyLine, 0) == 0) {
      added[k].erase(0, kKeyLine.size());
      offset = int(k);
    }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(m.anchor, 0) != 0) continue;
    std::vector<std::string> out(lines.begin(), lines.begin() + int(i) + (m.insert ? 1 : 0));
    out.insert(out.end(), added.begin(), added.end());
    out.insert(out.end(), lines.begin() + int(i) + 1, lines.end());
    Edited e{"", int(i) + (m.insert ? 2 : 1) + offset, 0};
    const std::string& key_line = out[std::size_t(e.line - 1)];
    const std::string start = key_line.substr(0, key_line.find(':') + 1);
    for (std::size_t j = 0; j < out.size() && e.first == 0; ++j)
      if (out[j].rfind(start, 0) == 0) e.first = int(j) + 1;
    for (const std::string& l : out) e.text += l + "\n";
    return e;
  }
  throw std::logic_error(m.name + ": no line of " + m.file + " starts with '" + m.anchor + "'");
}

// 1-based number of the first line of `text` that starts with `anchor`.
int LineOf(const std::string& text, const std::string& anchor) {
  return Edit(text, {"", "", R, anchor, "", "", ""}).line;
}

const std::string kOut = kDir + "/out dir";

std::vector<std::string> CommandFor(const std::string& file) {
  if (file == "sweep.yaml") return {"sweep", kDir + "/sweep.yaml", "--out", kOut};
  if (file == "dataset.yaml") return {"dataset", kDir + "/dataset.yaml", "--out", kOut};
  return {"run", kDir + "/scenario.yaml", "--out", kOut};
}

std::string At(const std::string& file, int line, const std::string& key) {
  return kDir + "/" + file + ":" + std::to_string(line) + ": key '" + key + "'";
}

Case FromMutation(const std::map<std::string, std::string>& base, const Mutation& m) {
  const Edited e = Edit(base.at(m.file), m);
  Case c{m.name, m.extra, CommandFor(m.file), {}, m.check == Check::kKey};
  c.files[m.file] = e.text;
  const std::string file = kDir + "/" + m.file;
  if (m.check == Check::kKey) c.expect.push_back(At(m.file, e.line, m.key));
  if (m.check == Check::kLine) c.expect.push_back(file + ":" + std::to_string(e.line) + ": ");
  if (m.check == Check::kFile) c.expect.push_back(file);
  if (m.reason == kTwice)
    c.expect.push_back("given twice, on line " + std::to_string(e.first) + " and on line " +
                       std::to_string(e.line));
  else if (!m.reason.empty())
    c.expect.push_back(m.reason);
  return c;
}

const std::map<std::string, std::string> kBig = {{"big.yaml", kBigFile}};
const std::string kUnknown = "unknown key";

// Typos, wrong types, bad values, null values and duplicate keys in the scenario, and the files
// it references.
void ScenarioMutations(std::vector<Mutation>* m) {
  const std::string s = "scenario.yaml";
  const std::string tags = "  tags:";  // the last line of the camera section
  const std::string key0 = "      - {t: 0.0", key1 = "      - {t: 10.0";
  const std::string yaml = "not valid YAML";
  const std::vector<Mutation> list = {
      {"scenario.typo.top", s, I, "seed:", "sede: 2", "sede", kUnknown},
      {"scenario.typo.physics", s, I, "  dt_s:", "  dt: 0.001", "physics.dt", kUnknown},
      {"scenario.typo.damping", s, I, "    arm:", "    arms: [1]", "controller.damping.arms",
       kUnknown},
      {"scenario.typo.camera_timing", s, I, tags, "  timing: {latency: 0.1}",
       "camera.timing.latency", kUnknown},
      {"scenario.typo.occluder", s, I, "  - name: plate", "    colour: [1, 1, 1]",
       "occluders[0].colour", kUnknown},
      {"scenario.typo.output", s, I, "seed:", "output: {vidoe: false}", "output.vidoe", kUnknown},
      // Wrong types.
      {"scenario.type.duration_string", s, R, "duration_s:", "duration_s: fast", "duration_s",
       "expected a number, got 'fast'"},
      {"scenario.type.duration_list", s, R, "duration_s:", "duration_s: [1, 2]", "duration_s",
       "expected a number, got a list of 2"},
      {"scenario.type.hand_arm_list", s, R, "  hand_arm:", "  hand_arm: [a, b]", "model.hand_arm",
       "expected a string"},
      {"scenario.type.q_arm_scalar", s, R, "  q_arm:", "  q_arm: 5", "initial_state.q_arm",
       "expected a list of numbers"},
      {"scenario.type.bool_number", s, R,
       "  propagate_with_fingertips:", "  propagate_with_fingertips: 2",
       "estimation.propagate_with_fingertips", "expected true or false"},
      {"scenario.type.physics_scalar", s, R, "physics:", "physics: 3\nold_physics:", "physics",
       "expected a mapping"},
      {"scenario.type.occluders_map", s, R,
       "occluders:", "occluders: {plate: 1}\nold:", "occluders", "expected a list"},
      // Bad values.
      {"scenario.value.object_position_far", s, R, "  object_position:",
       "  object_position: [1e300, 0, 0]", "initial_state.object_position", "within 100 m"},
      {"scenario.value.object_position_short", s, R,
       "  object_position:", "  object_position: [0.158, 0.501]", "initial_state.object_position",
       "expected 3 numbers, got 2"},
      {"scenario.value.rotation_scaled", s, R,
       "  object_rotation:", "  object_rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]",
       "initial_state.object_rotation", "must be a rotation matrix"},
      {"scenario.value.rotation_mirror", s, R,
       "  object_rotation:", "  object_rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
       "initial_state.object_rotation", "must be a rotation matrix"},
      {"scenario.value.recovery_overflow", s, R, "  recovery_frames:",
       "  recovery_frames: 99999999999", "estimation.recovery_frames", "integer out of range"},
      {"scenario.value.keyframes_not_increasing", s, R, key1,
       "      - {t: 0.0, position: [1.55, 0.06, 0.41]}", "occluders[0].path[1].t", "must increase"},
      {"scenario.value.duration_zero", s, R, "duration_s:", "duration_s: 0", "duration_s",
       "(0, 1e5]"},
      {"scenario.value.dt_zero", s, R, "  dt_s:", "  dt_s: 0", "physics.dt_s", "[1e-6, 0.01]"},
      {"scenario.value.dt_fraction_of_us", s, R, "  dt_s:", "  dt_s: 0.0005005", "physics.dt_s",
       "whole number of microseconds"},
      {"scenario.value.fps_zero", s, I, tags, "  timing: {fps: 0}", "camera.timing.fps",
       "(0, 1000]"},
      {"scenario.value.exposure_long", s, I, tags, "  timing: {exposure_s: 0.5}",
       "camera.timing.exposure_s", "shorter than one frame period"},
      {"scenario.value.max_age_zero", s, R, "  max_measurement_age_s:",
       "  max_measurement_age_s: 0", "estimation.max_measurement_age_s", "must be > 0"},
      // Keys without a value.
      {"scenario.null.dt_tilde", s, R, "  dt_s:", "  dt_s: ~", "physics.dt_s", "has no value"},
      {"scenario.null.dt_empty", s, R, "  dt_s:", "  dt_s:", "physics.dt_s", "has no value"},
      {"scenario.null.duration_empty", s, R, "duration_s:", "duration_s:", "duration_s",
       "has no value"},
      {"scenario.null.keyframe_t", s, R, key0, "      - {t: , position: [-1.05, 0.06, 0.41]}",
       "occluders[0].path[0].t", "has no value"},
      {"scenario.null.vision", s, R, "  vision:", "  vision: ~", "estimation.vision",
       "has no value"},
      // The same key twice in one mapping.
      {"scenario.twice.top", s, I, "seed:", "seed: 2", "seed", kTwice},
      {"scenario.twice.nested", s, I, "  dt_s:", "  dt_s: 0.001", "physics.dt_s", kTwice},
      {"scenario.twice.flow", s, R, key0, "      - {t: 0.0, t: 1.0, position: [-1.05, 0.06, 0.41]}",
       "occluders[0].path[0].t", kTwice},
      // Referenced files that cannot be used.
      {"scenario.file.hand_arm_missing", s, R, "  hand_arm:", "  hand_arm: " + kDir + "/no.urdf",
       "model.hand_arm", "'" + kDir + "/no.urdf' file does not exist"},
      {"scenario.file.hand_arm_directory", s, R, "  hand_arm:", "  hand_arm: /tmp",
       "model.hand_arm", "'/tmp' is a directory"},
      {"scenario.file.object_device", s, R, "  object:", "  object: /dev/zero", "model.object",
       "'/dev/zero' is not a regular file"},
      {"scenario.file.camera_directory", s, R, "  model:", "  model: " + kDir + "/sentinel",
       "camera.model", "sentinel' is a directory"},
      {"scenario.file.camera_device", s, R, "  model:", "  model: /dev/zero", "camera.model",
       "not a regular file"},
      {"scenario.file.camera_big", s, R, "  model:", "  model: big.yaml", "camera.model",
       "larger than", Check::kKey, kBig},
      {"scenario.file.tags_missing", s, R, tags, "  tags: nothing.yaml", "camera.tags",
       "nothing.yaml' file does not exist"},
      {"scenario.value.tags_none_apriltag", s, R, tags, "  tags: none", "camera.tags",
       "finds it by its tags"},
      {"scenario.typo.tags_auto", s, R, tags, "  tags: {auto: {margin: 0.1}}",
       "camera.tags.auto.margin", kUnknown},
      {"scenario.value.tags_auto_sizes", s, R, tags,
       "  tags: {auto: {size_m: 0.05, max_size_m: 0.1}}", "camera.tags.auto.size_m", "not both"},
      {"scenario.value.tags_auto_no_fit", s, R, tags, "  tags: {auto: {size_m: 0.5}}",
       "camera.tags", "no flat region of the mesh holds a tag of 0.5 m"},
      {"scenario.file.vision_directory", s, R, "  vision:", "  vision: /tmp", "estimation.vision",
       "is a directory"},
      {"scenario.file.vision_big", s, R, "  vision:", "  vision: big.yaml", "estimation.vision",
       "larger than", Check::kKey, kBig},
      // Malformed YAML and structure.
      {"scenario.yaml.unclosed_list", s, I, "  dt_s:", "  gravity2: [1, 2", "", yaml, Check::kFile},
      {"scenario.yaml.map_in_value", s, I, "seed:", "bad: value: other", "", yaml, Check::kLine},
      {"scenario.yaml.tab", s, I, "  dt_s:", "\tsolver_iterations: 10", "", yaml, Check::kFile},
      {"scenario.yaml.unknown_alias", s, R, "seed:", "seed: *nothing", "", yaml, Check::kLine},
      {"scenario.yaml.list_key", s, I, "seed:", "? [1, 2]\n: 3", "", "a mapping key must be",
       Check::kLine},
      {"scenario.yaml.map_key_nested", s, I, "  dt_s:", "  ? {a: 1}\n  : 2", "",
       "a mapping key must be", Check::kLine},
      {"scenario.yaml.deep_100", s, I,
       "seed:", "deep: " + std::string(100, '[') + std::string(100, ']'), "", "nested deeper than",
       Check::kFile},
      {"scenario.yaml.deep_3000", s, I,
       "seed:", "deep: " + std::string(3000, '[') + std::string(3000, ']'), "", "nested too deeply",
       Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
  // Time fields: huge for every one, and negative, not a number or infinite for some. In `line`,
  // '#' stands for the value.
  const struct {
    std::string field, anchor, line, key;
    bool insert;
    std::string values;  // separated by spaces
  } times[] = {
      {"duration", "duration_s:", "duration_s: #", "duration_s", R, "1e300 -1 nan"},
      {"dt", "  dt_s:", "  dt_s: #", "physics.dt_s", R, "1e300 .nan"},
      {"capture_offset", tags, "  timing: {capture_offset_s: #}", "camera.timing.capture_offset_s",
       I, "1e300"},
      {"latency", tags, "  timing: {latency_s: #}", "camera.timing.latency_s", I, "1e300 -.inf"},
      {"exposure", tags, "  timing: {exposure_s: #}", "camera.timing.exposure_s", I, "1e300 .inf"},
      {"max_age", "  max_measurement_age_s:", "  max_measurement_age_s: #",
       "estimation.max_measurement_age_s", R, "1e300 .nan"},
      {"contact_loss", "  contact_loss_timeout_s:", "  contact_loss_timeout_s: #",
       "termination.contact_loss_timeout_s", R, "1e300 .inf"},
      {"keyframe_t", key0, "      - {t: #, position: [-1.05, 0.06, 0.41]}",
       "occluders[0].path[0].t", R, "1e300 -1"},
  };
  for (const auto& t : times) {
    std::istringstream values(t.values);
    for (std::string v; values >> v;) {
      const std::string word = v == "1e300"  ? "huge"
                               : v == "-1"   ? "negative"
                               : v == "nan"  ? "nan_word"
                               : v == ".nan" ? "nan"
                                             : (v[0] == '-' ? "minus_inf" : "inf");
      const std::string reason = v == "1e300" || v == "-1" ? "s is outside [0, 1e+06] s"
                                 : v == "nan"              ? "expected a number, got 'nan'"
                                                           : "expected a finite number";
      m->push_back({"scenario.time." + t.field + "_" + word, s, t.insert, t.anchor,
                    ReplaceAll(t.line, "#", v), t.key, reason});
    }
  }
}

void CameraMutations(std::vector<Mutation>* m) {
  const std::string c = "camera.yaml";
  const std::string in = "intrinsics:", timing = "timing:", realism = "realism:";
  const auto intrinsics = [](const std::string& fields) { return "intrinsics: {" + fields + "}"; };
  const std::string rest = "height: 480, fx: 700.0, fy: 700.0, cx: 319.5, cy: 239.5";
  const std::vector<Mutation> list = {
      {"camera.typo.top", c, I, "name:", "nmae: x", "nmae", kUnknown},
      {"camera.typo.intrinsics", c, R, in, intrinsics("width: 640, " + rest + ", skew: 0"),
       "intrinsics.skew", kUnknown},
      {"camera.type.width_word", c, R, in, intrinsics("width: wide, " + rest), "intrinsics.width",
       "expected an integer"},
      {"camera.type.distortion_list", c, R, "distortion:", "distortion: [0, 0]", "distortion",
       "expected a mapping"},
      {"camera.value.width_small", c, R, in, intrinsics("width: 8, " + rest), "intrinsics.width",
       "[16, 8192]"},
      {"camera.value.fx_nan", c, R, in, intrinsics("width: 640, height: 480, fx: .nan, fy: 700.0"),
       "intrinsics.fx", "finite number"},
      {"camera.value.cx_outside", c, R, in,
       intrinsics("width: 640, height: 480, fx: 700.0, fy: 700.0, cx: 1000"), "intrinsics.cx",
       "inside the image"},
      {"camera.value.up_parallel", c, R, "    up:", "    up: [-0.36, 0.88, 0.55]", "mount.pose.up",
       "parallel"},
      {"camera.value.rotation_scaled", c, R,
       "    look_at:", "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]", "mount.pose.rotation",
       "must be a rotation matrix"},
      {"camera.type.clip_list", c, R, "clip:", "clip: [0.05, 10.0]", "clip", "expected a mapping"},
      {"camera.value.clip_far_below_near", c, R, "clip:", "clip: {near: 1.0, far: 0.5}", "clip.far",
       "greater than 'near'"},
      {"camera.value.fps_zero", c, R, timing, "timing: {fps: 0}", "timing.fps", "(0, 1000]"},
      {"camera.value.latency_huge", c, R, timing, "timing: {fps: 30.0, latency_s: 1e300}",
       "timing.latency_s", "outside"},
      {"camera.value.exposure_huge", c, R, timing, "timing: {exposure_s: 1e300}",
       "timing.exposure_s", "outside"},
      {"camera.null.mount", c, R, "mount:", "mount:\nold_mount:", "mount", "has no value"},
      {"camera.twice.flow", c, R, in, intrinsics("width: 640, width: 320, " + rest),
       "intrinsics.width", kTwice},
      {"camera.yaml.unclosed_flow", c, R, in, "intrinsics: {width: 640, height: 480", "",
       "not valid YAML", Check::kFile},
      {"camera.yaml.deep_3000", c, I, "name:",
       "deep: " + ReplaceAll(std::string(3000, '{'), "{", "{a: ") + "1" + std::string(3000, '}'),
       "", "nested too deeply", Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
}

void VisionMutations(std::vector<Mutation>* m) {
  const std::string v = "vision.yaml";
  const std::string th = "  threads:", dec = "  decimate:", pose = "pose:\n@@  ";
  const std::vector<Mutation> list = {
      {"vision.typo.top", v, I, th, "poses: {max_hamming: 1}", "poses", kUnknown},
      {"vision.typo.detector", v, I, th, "  thread: 2", "detector.thread", kUnknown},
      {"vision.typo.consistency", v, I, th, "pose:\n  consistency:\n@@    windw_s: 1",
       "pose.consistency.windw_s", kUnknown},
      {"vision.type.threads_huge", v, R, th, "  threads: 1e300", "detector.threads",
       "expected an integer"},
      {"vision.type.verify_edges", v, I, th, pose + "verify_edges: 3", "pose.verify_edges",
       "expected true or false"},
      {"vision.value.decimate", v, R, dec, "  decimate: 3.3", "detector.decimate", "got 3.3"},
      {"vision.value.max_hamming", v, I, th, pose + "max_hamming: 9", "pose.max_hamming", "[0, 3]"},
      {"vision.value.window_huge", v, I, th, "pose:\n  consistency:\n@@    window_s: 1e300",
       "pose.consistency.window_s", "outside"},
      {"vision.twice.top", v, I, th, "detector: {}", "detector", kTwice},
      {"vision.yaml.unclosed", v, R, "detector:", "detector: [", "", "not valid YAML",
       Check::kFile},
      {"vision.yaml.deep_100", v, I, th, "deep: " + std::string(100, '[') + std::string(100, ']'),
       "", "nested deeper than", Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
}

void TagMutations(std::vector<Mutation>* m) {
  const std::string t = "tags.yaml";
  const std::string tag0 = "  - {id: 0,", tag1 = "  - {id: 1,", face1 = "  - name: face1";
  const std::string tag = "  - {id: 0, face: face2, size: 0.10, position: [-0.035, -0.19]";
  const std::string vertex0 = "      - {u: -0.07453988";  // the first vertex of faces[3]
  const std::vector<Mutation> list = {
      {"tags.typo.top", t, I, "family:", "famly: x", "famly", kUnknown},
      {"tags.typo.face", t, I, face1, "    colour: red", "faces[0].colour", kUnknown},
      {"tags.typo.tag", t, R, tag0, tag + ", rotation: 5}", "tags[0].rotation", kUnknown},
      {"tags.type.tags_map", t, R, "tags:", "tags: {a: 1}\nold_tags:", "tags", "expected a list"},
      {"tags.value.family", t, R, "family:", "family: tag25h9", "family", "tag36h11"},
      {"tags.value.normal_long", t, R, "    normal: [0.0, 0.0, -1.0]",
       "    normal: [0.0, 0.0, -2.0]", "faces[0].normal", "unit vector"},
      // The message names the line of the key `polygon:` (the vertex edited is on the next).
      {"tags.value.polygon_degenerate", t, R, vertex0, "      - {u: 0.0, v: 0.18545776}",
       "faces[3].polygon", "key 'faces[3].polygon': must be convex", Check::kFile},
      {"tags.value.id_twice", t, R, tag1, "  - {id: 0, face: face2, size: 0.10, position: [0, 0]}",
       "tags[1].id", "used twice"},
      {"tags.value.position_off_face", t, R, tag0,
       "  - {id: 0, face: face2, size: 0.1, position: [5, 5]}", "tags[0].position", "does not fit"},
      {"tags.yaml.unclosed", t, R, "family:", "family: [tag36h11", "", "not valid YAML",
       Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
}

void SweepMutations(std::vector<Mutation>* m) {
  const std::string w = "sweep.yaml";
  const std::string travel = "  travel_s:", smoke = "smoke:", outage = "  - name: outage";
  const std::string onset = "        outage.onset_s:", axis = "      outage.duration_s:";
  const std::vector<Mutation> list = {
      {"sweep.typo.top", w, I, "name:", "nmae: x", "nmae", kUnknown},
      {"sweep.typo.block", w, I, outage, "    gird: {}", "blocks[0].gird", kUnknown},
      {"sweep.value.travel_zero", w, R, travel, "  travel_s: 0", "outage.travel_s", "must be > 0"},
      {"sweep.value.travel_huge", w, R, travel, "  travel_s: 1e300", "outage.travel_s", "outside"},
      {"sweep.value.smoke_negative", w, R, smoke, "smoke: {duration_s: -1}", "smoke.duration_s",
       "outside"},
      {"sweep.value.uniform_reversed", w, R, onset, onset + " {uniform: [5.0, 2.5]}",
       "blocks[0].random.parameters.outage.onset_s.uniform", "low <= high"},
      {"sweep.value.uniform_and_choice", w, R, onset, onset + " {uniform: [2.5, 5.0], choice: [1]}",
       "blocks[0].random.parameters.outage.onset_s", "exactly one"},
      {"sweep.value.axis_empty", w, R, axis, axis + " []", "blocks[0].grid.outage.duration_s",
       "non-empty list"},
      {"sweep.value.fixed_derived", w, I, "  duration_s: 30", "  outage.duration_s: 1",
       "fixed.outage.duration_s", "derived parameters belong"},
      {"sweep.value.blocks_empty", w, R, "blocks:", "blocks: []\nold_blocks:", "blocks",
       "at least one block"},
      {"sweep.null.base", w, R, "base:", "base:", "base", "has no value"},
      {"sweep.twice.nested", w, I, travel, "  travel_s: 0.3", "outage.travel_s", kTwice},
      {"sweep.file.base_missing", w, R, "base:", "base: nope.yaml", "base", "file does not exist"},
      {"sweep.file.base_directory", w, R, "base:", "base: /tmp", "base", "is a directory"},
      {"sweep.file.base_device", w, R, "base:", "base: /dev/zero", "base", "not a regular file"},
      {"sweep.yaml.unclosed", w, R, travel, "  travel_s: [0.3", "", "not valid YAML", Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
}

void DatasetMutations(std::vector<Mutation>* m) {
  const std::string d = "dataset.yaml";
  const std::string ep = "episodes:", dur = "duration_s:", skip = "skip_first_s:";
  const std::string exposure = "    exposure_s:", set = "set:";
  const std::vector<Mutation> list = {
      {"dataset.typo.top", d, I, ep, "episode: 3", "episode", kUnknown},
      {"dataset.typo.randomize", d, I, "randomize:", "  lights: {direction_deg: 1}",
       "randomize.lights", kUnknown},
      {"dataset.type.episodes_huge", d, R, ep, "episodes: 1e300", "episodes",
       "expected an integer"},
      {"dataset.type.set_scalar", d, R, set, "set: output.video=false", "set",
       "expected a list of strings"},
      {"dataset.value.episodes_zero", d, R, ep, "episodes: 0", "episodes", "[1, 1e5]"},
      {"dataset.value.duration_huge", d, R, dur, "duration_s: 1e300", "duration_s", "outside"},
      {"dataset.value.skip_too_long", d, R, skip, "skip_first_s: 100", "skip_first_s",
       "shorter than an episode"},
      {"dataset.value.split", d, R, "split:", "split: Train!", "split", "lower-case"},
      {"dataset.value.exposure_huge", d, R, exposure, "    exposure_s: [0.004, 1e300]",
       "randomize.blur.exposure_s", "(0, 1] s"},
      {"dataset.value.exposure_long", d, R, exposure, "    exposure_s: [0.02, 0.05]",
       "randomize.blur.exposure_s", "frame period"},
      {"dataset.value.count_reversed", d, R, "    count:", "    count: [2, 1]",
       "randomize.occluders.count", "lo <= hi"},
      {"dataset.value.set_no_equals", d, R, set, "set: [\"novalue\"]", "set",
       "is not key.path=value"},
      {"dataset.file.base_missing", d, R, "base_scenario:", "base_scenario: nope.yaml",
       "base_scenario", "file does not exist"},
      {"dataset.file.base_directory", d, R, "base_scenario:", "base_scenario: /tmp",
       "base_scenario", "is a directory"},
      {"dataset.yaml.unclosed", d, R, set, "set: [\"output.video=false\"", "", "not valid YAML",
       Check::kFile},
  };
  m->insert(m->end(), list.begin(), list.end());
}

// ---------------------------------------------------------------------------------------------
// Cases that are not one edit of one file.

void WholeFileCases(std::vector<Case>* cases) {
  const std::string top = "expected a YAML mapping at the top level";
  // An empty file is not a mapping either (or the message may say the file is empty).
  const std::string empty = top + "||is empty";
  const struct {
    std::string name, file, text, reason;
  } texts[] = {{"scenario.whole.top_list", "scenario.yaml", "- a\n- b\n", top},
               {"scenario.whole.top_scalar", "scenario.yaml", "just a scalar\n", top},
               {"scenario.whole.empty", "scenario.yaml", "", empty},
               {"scenario.whole.comment_only", "scenario.yaml", "# nothing here\n", top},
               {"camera.whole.empty", "camera.yaml", "", empty},
               {"vision.whole.top_list", "vision.yaml", "[1, 2]\n", top},

               {"sweep.whole.top_list", "sweep.yaml", "- name: x\n", top}};
  for (const auto& t : texts)
    cases->push_back(
        {t.name, {{t.file, t.text}}, CommandFor(t.file), {kDir + "/" + t.file, t.reason}});
  cases->push_back({"scenario.whole.big",
                    kBig,
                    {"run", kDir + "/big.yaml", "--out", kOut},
                    {kDir + "/big.yaml", "larger than"}});
  cases->push_back({"scenario.whole.device",
                    {},
                    {"run", "/dev/zero", "--out", kOut},
                    {"/dev/zero", "not a regular file"}});
  cases->push_back({"scenario.whole.binary",
                    {{"scenario.yaml", std::string("\x00\x01\xff\xfe name: x\n", 13)}},
                    CommandFor("scenario.yaml"),
                    {kDir + "/scenario.yaml"}});
}

// A file referenced by a valid scenario is itself malformed: the message names that file.
void ReferencedFileCases(const std::map<std::string, std::string>& base, std::vector<Case>* cases) {
  const auto scenario_with = [&](const std::string& anchor, const std::string& line) {
    return Edit(base.at("scenario.yaml"), {"", "scenario.yaml", R, anchor, line, "", ""}).text;
  };
  cases->push_back({"scenario.file.hand_arm_not_urdf",
                    {{"broken.urdf", "<robot name='x'><link name="},
                     {"scenario.yaml", scenario_with("  hand_arm:", "  hand_arm: broken.urdf")}},
                    CommandFor("scenario.yaml"),
                    {kDir + "/broken.urdf", "not a valid URDF"}});
  cases->push_back(
      {"scenario.file.object_empty_urdf",
       {{"empty.urdf", ""}, {"scenario.yaml", scenario_with("  object:", "  object: empty.urdf")}},
       CommandFor("scenario.yaml"),
       {kDir + "/empty.urdf"}});
  // A scenario named with spaces, referencing a camera file named with spaces.
  const int timing = LineOf(base.at("camera.yaml"), "timing:");
  cases->push_back(
      {"scenario.file.spaces_in_names",
       {{"my scenario.yaml",
         Swap(base.at("scenario.yaml"), "model: camera.yaml", "model: my camera.yaml")},
        {"my camera.yaml",
         Swap(base.at("camera.yaml"), "timing: {fps: 30.0", "timing: {fps: 30.0, latency: 1")}},
       {"run", kDir + "/my scenario.yaml", "--out", kOut},
       {kDir + "/my camera.yaml:" + std::to_string(timing) + ": key 'timing.latency'", kUnknown},
       true});
}

// Sweep and dataset files whose base scenario, or the overrides they give it, are bad.
void OverrideCases(const std::map<std::string, std::string>& base, std::vector<Case>* cases) {
  const Edited bad =
      Edit(base.at("scenario.yaml"), {"", "scenario.yaml", I, "seed:", "sede: 2", "", ""});
  cases->push_back({"sweep.file.base_malformed",
                    {{"scenario.yaml", bad.text}},
                    CommandFor("sweep.yaml"),
                    {kDir + "/sweep.yaml", At("scenario.yaml", bad.line, "sede"), kUnknown},
                    true});
  cases->push_back({"dataset.file.base_malformed",
                    {{"scenario.yaml", bad.text}},
                    CommandFor("dataset.yaml"),
                    {At("scenario.yaml", bad.line, "sede"), kUnknown},
                    true});
  // Overrides written in the sweep or dataset file: their origin is that file, not --set.
  const std::vector<std::string> not_set = {"from --set"};
  const auto sweep_with = [&](const std::string& anchor, const std::string& line) {
    return Edit(base.at("sweep.yaml"), {"", "sweep.yaml", R, anchor, line, "", ""}).text;
  };
  cases->push_back({"sweep.override.fixed_typo",
                    {{"sweep.yaml", sweep_with("  duration_s: 30", "  duraton_s: 30")}},
                    CommandFor("sweep.yaml"),
                    {kDir + "/sweep.yaml", "'duraton_s'", kUnknown},
                    false,
                    not_set});
  cases->push_back({"sweep.override.grid_latency_negative",
                    {{"sweep.yaml", sweep_with("      camera.timing.latency_s:",
                                               "      camera.timing.latency_s: [0, -1]")}},
                    CommandFor("sweep.yaml"),
                    {kDir + "/sweep.yaml", "'camera.timing.latency_s'", "outside"},
                    false,
                    not_set});
  const auto dataset_set = [&](const std::string& overrides, const std::string& name,
                               std::vector<std::string> expect) {
    const Edited e = Edit(base.at("dataset.yaml"),
                          {"", "dataset.yaml", R, "set:", "set: [" + overrides + "]", "", ""});
    expect.insert(expect.begin(), "from " + kDir + "/dataset.yaml:" + std::to_string(e.line));
    cases->push_back({"dataset.override." + name,
                      {{"dataset.yaml", e.text}},
                      CommandFor("dataset.yaml"),
                      expect});
  };
  dataset_set("\"output.vidoe=false\"", "set_typo", {"key 'output.vidoe'", kUnknown});
  dataset_set("\"controller.K_p=\"", "set_empty_value", {"key 'controller.K_p'", "has no value"});
  dataset_set("\"duration_s=-1\"", "set_bad_value", {"key 'duration_s'", "outside"});
}

void CommandLineCases(std::vector<Case>* cases) {
  const std::string scenario = kDir + "/scenario.yaml";
  const std::string by = "set by override '";
  const auto set = [&](const std::string& name, const std::string& assignment,
                       std::vector<std::string> expect) {
    expect.insert(expect.begin(), scenario);
    cases->push_back(
        {"cli.set." + name, {}, {"run", scenario, "--out", kOut, "--set", assignment}, expect});
  };
  set("typo", "output.vidoe=false",
      {"key 'output.vidoe'", by + "output.vidoe=false' from --set", kUnknown});
  set("empty_value", "controller.K_p=", {"key 'controller.K_p'", "has no value"});
  set("no_equals", "controller.K_p", {"'controller.K_p'", "is not KEY=VALUE"});
  set("bad_yaml", "controller.K_p=[1,", {"key 'controller.K_p'", "the value is not YAML"});
  set("list_key", "controller.K_p={[1, 2]: 3}", {"key 'controller.K_p'", "a mapping key must be"});
  set("deep", "controller.K_p=" + std::string(3000, '[') + std::string(3000, ']'),
      {"key 'controller.K_p'", "nested too deeply"});
  set("empty_key_part", "controller..K_p=1", {"'controller..K_p'", "has an empty key"});
  set("into_scalar", "duration_s.x=1", {"'duration_s' is not a mapping"});
  set("fill_light_zero", "scene.fill_light_direction=[0, 0, 0]",
      {"key 'scene.fill_light_direction'", "must not be zero"});
  set("fill_light_negative", "scene.fill_light_intensity=-0.5",
      {"key 'scene.fill_light_intensity'", "must be in [0, 4]"});
  set("ambient_too_high", "scene.ambient=9", {"key 'scene.ambient'", "must be in [0, 4]"});
  set("shadows_not_bool", "scene.shadows=maybe", {"key 'scene.shadows'"});
  set("huge_latency", "camera.timing.latency_s=1e300",
      {"key 'camera.timing.latency_s'", by + "camera.timing.latency_s=1e300'", "outside"});
  set("vision_directory", "estimation.vision=/tmp", {"key 'estimation.vision'", "is a directory"});
  set("auto_exposure_speed", "camera.realism.auto_exposure.speed=2",
      {"key 'camera.realism.auto_exposure.speed'", "must be in (0, 1]"});
  set("rig_missing", "cameras=/nonexistent/rig.yaml", {"key 'cameras'", "/nonexistent/rig.yaml"});
  set("rig_bad_role", "cameras=[{name: a, role: watch, model: camera.yaml, tags: tags.yaml}]",
      {"key 'cameras[0].role'", "watch"});
  set("rig_unnamed", "cameras=[{model: x, tags: y}]", {"each camera of a rig needs a name"});

  // --out that cannot be written: empty, an existing file, a folder vfgrasp did not write.
  const std::string existing = kDir + "/existing.txt", foreign = kDir + "/foreign";
  const std::map<std::string, std::string> existing_file = {{"existing.txt", "precious\n"}};
  const std::map<std::string, std::string> foreign_folder = {
      {"foreign/keep.txt", "keep me\n"}, {"foreign/sub/notes.txt", "my notes\n"}};
  const struct {
    std::string command;
    std::vector<std::string> args;
  } commands[] = {{"run", {"run", scenario}},
                  {"render", {"render", scenario}},
                  {"sweep", {"sweep", kDir + "/sweep.yaml"}},
                  {"dataset", {"dataset", kDir + "/dataset.yaml"}}};
  for (const auto& c : commands) {
    const auto with = [&](const std::string& out) {
      std::vector<std::string> args = c.args;
      args.insert(args.end(), {"--out", out});
      return args;
    };
    cases->push_back({"cli." + c.command + ".out_empty", {}, with(""), {"--out is empty"}});
    cases->push_back({"cli." + c.command + ".out_existing_file",
                      existing_file,
                      with(existing),
                      {existing, "is an existing file"}});
    cases->push_back({"cli." + c.command + ".out_foreign_folder",
                      foreign_folder,
                      with(foreign),
                      {foreign, "vfgrasp did not write"}});
  }
  cases->push_back({"cli.run.out_root",
                    {},
                    {"run", scenario, "--out", "/"},
                    {"--out '/'", "does not name a folder"}});

  // render --at outside the scenario's time.
  for (const auto& [name, at] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "nan"}, {"negative", "-1"}, {"huge", "1e300"}})
    cases->push_back(
        {"cli.render.at_" + name, {}, {"render", scenario, "--at", at, "--out", kOut}, {"--at"}});

  // Scenario, sweep and dataset arguments that are not files, and other bad arguments.
  const auto arg = [&](const std::string& name, std::vector<std::string> args,
                       std::vector<std::string> expect) {
    args.insert(args.end(), {"--out", kOut});
    cases->push_back({"cli." + name, {}, args, expect});
  };
  arg("run.no_scenario", {"run"}, {"scenario"});
  arg("run.missing_scenario", {"run", kDir + "/nope.yaml"}, {kDir + "/nope.yaml"});
  arg("run.empty_scenario_argument", {"run", ""}, {"scenario"});
  arg("run.scenario_directory", {"run", kDir + "/sentinel"}, {kDir + "/sentinel"});
  arg("sweep.workers_zero", {"sweep", kDir + "/sweep.yaml", "--workers", "0"}, {"--workers"});
  arg("sweep.shard", {"sweep", kDir + "/sweep.yaml", "--shard", "3/2"}, {"--shard '3/2'"});
  arg("run.unknown_option", {"run", scenario, "--bogus"}, {"--bogus"});

  // Issue 24, degenerate benchmark durations: refused with the option named (0 printed a
  // 309-digit range), nan and absurd ones too, and one shorter than a physics step.
  for (const char* bench : {"sim", "loop"})
    for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
             {"zero", "0"}, {"negative", "-1"}, {"nan", "nan"}, {"huge", "1e300"}})
      arg(std::string("bench.") + bench + ".duration_" + name,
          {"bench", bench, "--duration", value},
          {"--duration: '" + value + "' is not a duration", "> 0 and <= 86400"});
  arg("bench.sim.duration_below_one_step", {"bench", "sim", "--duration", "1e-9"},
      {"--duration 1e-09 s is shorter than one physics step"});
}

// Issue 24, sweep ids and counts: grids too large to run, refused by their count before any
// episode is built (the message names the blocks key and the count).
void HugeSweepCases(std::vector<Case>* cases) {
  const auto list = [](int n) {
    std::string v;
    for (int i = 0; i < n; ++i) v += (i ? ", " : "") + std::to_string(i);
    return "[" + v + "]";
  };
  const std::string head = "name: huge\nbase: scenario.yaml\nblocks:\n";
  const auto huge = [&](const std::string& name, const std::string& blocks,
                        const std::string& count) {
    cases->push_back({"sweep.count." + name,
                      {{"sweep.yaml", head + blocks}},
                      CommandFor("sweep.yaml"),
                      {At("sweep.yaml", 3, "blocks"), "the sweep has " + count + " episodes",
                       "more than the 100000"},
                      true});
  };
  huge("grid_1e9",
       "  - name: grid\n    grid:\n      seed: " + list(1000) +
           "\n      camera.realism.noise_sigma: " + list(1000) +
           "\n      camera.timing.latency_s: " + list(1000) + "\n",
       "1000000000");
  huge("cells_times_samples",
       "  - name: cells\n    grid: {seed: " + list(40) +
           "}\n    random: {samples: 100000, parameters: {outage.onset_s: {uniform: [1, 2]}}}\n",
       "4000000");
  huge("grid_1e6",
       "  - name: grid\n    grid: {seed: " + list(1000) +
           ", camera.realism.noise_sigma: " + list(1000) + "}\n",
       "1000000");
  huge("grid_overflow",
       "  - name: grid\n    grid: {seed: " + list(1000) + ", a.b: " + list(1000) +
           ", a.c: " + list(1000) + ", a.d: " + list(1000) + ", a.e: " + list(1000) +
           ", a.f: " + list(1000) + "}\n",
       "1e+18");
  huge("over_two_blocks",
       "  - {name: a, random: {samples: 100000, parameters: {seed: {choice: [1, 2]}}}}\n"
       "  - {name: b, grid: {seed: [3]}}\n",
       "100001");
}

// ---------------------------------------------------------------------------------------------
// Issue 24, names, job scripts and shards: names that would leave the output folder (run with
// --force and no --out from a sandbox folder, so the snapshot of the case folder covers the
// current folder, its results/ and their parent), values that would add a line to a Slurm job
// script, --shard texts that are not i/N, and shard folders whose files do not read whole.
void NameScriptAndShardCases(const std::map<std::string, std::string>& base,
                             std::vector<Case>* cases) {
  const std::map<std::string, std::string> sandbox = {
      {"sandbox/mine.txt", "the user's file in the current folder\n"},
      {"sandbox/results/earlier/.vfgrasp-result", "run\n"},
      {"sandbox/results/earlier/trace.csv", "an earlier result\n"},
      {"keep/precious.png", "the user's figure\n"}};
  const std::string scenario = kDir + "/scenario.yaml";
  // --set name=... with --force and no --out, from the sandbox.
  const std::pair<std::string, std::string> set_names[] = {
      {"dotdot", ".."},        {"dot", "."},
      {"parent_path", "../x"}, {"absolute", "/tmp/x"},
      {"backslash", "'a\\b'"}, {"newline", "\"x\\nexec touch PWNED_name #\""},
      {"cr", "\"a\\rb\""},     {"tab", "\"a\\tb\""},
      {"empty", "\"\""},       {"hidden", ".results"},
      {"dash", "-rf"},         {"long", std::string(201, 'n')}};
  for (const auto& [word, value] : set_names) {
    Case c{"names.run_set_" + word + "_force",
           sandbox,
           {"run", scenario, "--set", "name=" + value, "--force"},
           {kDir + "/scenario.yaml", "key 'name'", "set by override 'name="},
           false};
    c.cwd = "sandbox";
    cases->push_back(c);
  }
  // --out naming the current folder or one above it, with --force.
  for (const auto& [word, command, out] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"run_dot", "run", "."},
           {"run_dotdot", "run", ".."},
           {"run_dotdot_slash", "run", "../"},
           {"run_absolute_parent", "run", kDir},
           {"render_dot", "render", "."},
           {"dataset_dotdot", "dataset", ".."}}) {
    const std::string file = command == "dataset" ? kDir + "/dataset.yaml" : scenario;
    Case c{"names.out_" + word + "_force",
           sandbox,
           {command, file, "--out", out, "--force"},
           {"is the current folder or one above it"}};
    c.cwd = "sandbox";
    cases->push_back(c);
  }
  // The same names in the files themselves (FILE:LINE: key 'name').
  const auto named = [&](const std::string& file, const std::string& name_line,
                         const std::string& reason) {
    const Edited e = Edit(base.at(file), {"", file, R, "name:", name_line, "", ""});
    return std::pair{e.text, std::vector<std::string>{At(file, e.line, "name"), reason}};
  };
  {
    auto [text, expect] = named("scenario.yaml", "name: ..", "'..' is the parent folder");
    std::map<std::string, std::string> files = sandbox;
    files["scenario.yaml"] = text;
    Case c{"names.scenario_dotdot_force", files, {"run", scenario, "--force"}, expect, true};
    c.cwd = "sandbox";
    cases->push_back(c);
  }
  for (const auto& [word, line, reason] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"dotdot", "name: \"..\"", "'..' is the parent folder"},
           {"dot", "name: .", "'.' is the current folder"},
           {"slash", "name: a/b", "holds '/'"}}) {
    auto [text, expect] = named("dataset.yaml", line, reason);
    std::map<std::string, std::string> files = sandbox;
    files["dataset.yaml"] = text;
    Case c{"names.dataset_" + word + "_force",
           files,
           {"dataset", kDir + "/dataset.yaml", "--force"},
           expect,
           true};
    c.cwd = "sandbox";
    cases->push_back(c);
  }
  {
    auto [text, expect] =
        named("sweep.yaml", "name: \"x\\nexec touch PWNED_name #\"", "holds a control character");
    cases->push_back(
        {"names.sweep_newline_slurm",
         {{"sweep.yaml", text}},
         {"sweep", kDir + "/sweep.yaml", "--out", kDir + "/slurm_out", "--slurm", "--dry-run"},
         expect,
         true});
  }
  // A sweep block's name becomes NAME.png in the report.
  for (const auto& [word, name, reason] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"escape", "../keep/precious", "holds '/'"},
           {"dotdot", "..", "'..' is the parent folder"},
           {"newline", "\"a\\nb\"", "control character"},
           {"hidden", ".x", "starts with '.'"}}) {
    const Edited e = Edit(base.at("sweep.yaml"),
                          {"", "sweep.yaml", R, "  - name: outage", "  - name: " + name, "", ""});
    std::map<std::string, std::string> files = sandbox;
    files["sweep.yaml"] = e.text;
    cases->push_back({"names.sweep_block_" + word,
                      files,
                      CommandFor("sweep.yaml"),
                      {At("sweep.yaml", e.line, "blocks[0].name"), reason},
                      true});
  }

  // Values that would add a line or a word to a Slurm job script (--dry-run writes the scripts
  // and submits nothing: refused before either).
  const auto slurm = [&](const std::string& name, const std::string& command,
                         std::vector<std::string> more, std::vector<std::string> expect,
                         std::map<std::string, std::string> files = {}) {
    std::vector<std::string> args = {command,   kDir + "/" + command + ".yaml",
                                     "--out",   kDir + "/slurm_out",
                                     "--slurm", "--dry-run"};
    args.insert(args.end(), more.begin(), more.end());
    cases->push_back({"slurm." + name, files, args, expect});
  };
  for (const char* command : {"sweep", "dataset"}) {
    const std::string c = command;
    slurm(c + ".sbatch_arg_cr", c, {"--sbatch-arg=--mem=4G\r"},
          {"--sbatch-arg '--mem=4G\\r'", "control character"});
    slurm(c + ".sbatch_arg_newline", c, {"--sbatch-arg=--mem=4G\nhostname"},
          {"--sbatch-arg", "control character"});
    slurm(c + ".sbatch_arg_two_words", c, {"--sbatch-arg=--mem=4G --wrap=evil"},
          {"--sbatch-arg '--mem=4G --wrap=evil'", "one word"});
    slurm(c + ".sbatch_arg_quoted", c, {"--sbatch-arg=--comment=\"a b\""},
          {"--sbatch-arg", "one word"});
    slurm(c + ".sbatch_arg_wrap", c, {"--sbatch-arg=--wrap=evil"},
          {"--sbatch-arg '--wrap=evil'", "vfgrasp writes"});
    slurm(c + ".partition_newline", c, {"--partition=short\n#SBATCH --wrap=x"},
          {"--partition 'short\\n#SBATCH --wrap=x'"});
    slurm(c + ".time_semicolon", c, {"--time=10;hostname"}, {"--time '10;hostname'"});
  }
  slurm("sweep.out_quote", "sweep", {}, {"--out", "quotes"});
  cases->back().args[3] = kDir + "/o'ut";
  // A sweep file whose path holds a newline: quoted in the command line, still a new line.
  slurm("sweep.file_newline", "sweep", {}, {"control character"},
        {{"sw\neep/sweep.yaml",
          Swap(base.at("sweep.yaml"), "base: scenario.yaml", "base: ../scenario.yaml")}});
  cases->back().args[1] = kDir + "/sw\neep/sweep.yaml";

  // --shard is two whole numbers i/N with i < N, and nothing else.
  for (const auto& [word, text] :
       std::vector<std::pair<std::string, std::string>>{{"empty", ""},
                                                        {"space_after_slash", "0/ 2"},
                                                        {"plus", "+1/2"},
                                                        {"space_before_slash", "1 /4"},

                                                        {"zero_count", "0/0"},
                                                        {"hex", "0x1/2"},
                                                        {"huge", "99999999999/1"},
                                                        {"newline", "0/2\n"}}) {
    cases->push_back({"shards.sweep_" + word,
                      {},
                      {"sweep", kDir + "/sweep.yaml", "--out", kOut, "--shard", text},
                      {"--shard '"}});
    cases->push_back({"shards.dataset_" + word,
                      {},
                      {"dataset", kDir + "/dataset.yaml", "--out", kOut, "--shard", text},
                      {"--shard '"}});
  }

  // Shard folders whose files do not read whole are refused by merge, the file named.
  const std::string plan =
      R"({"episodes": 1, "first_scene_id": 0, "manifest_head": {"name": "d"}, "split": "train"})";
  const std::string episode =
      R"({"schema_version": 2, "episode": 0, "scene_id": 0, "seed": 1, "base_scenario": "s.yaml",
          "overrides": [], "status": "ok", "status_detail": "", "grasp_kept": true,
          "sim_time_s": 1.0, "camera_frames": 1, "valid_frames": 1,
          "unavailable_reasons": {"no_tag": 1}, "switch_count": 0, "images": 1,
          "truncated_images": 0, "save_every_k_frames": 1, "cameras": ["front"]})";
  std::map<std::string, std::string> dataset_shard = {
      {"d0/.vfgrasp-result", "dataset\n"},
      {"d0/.vfgrasp-dataset-plan.json", plan},
      {"d0/train/000000/scene_episode.json", episode}};
  for (const char* map : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json",
                          "scene_tags.json", "scene_pose.json", "scene_robot.json"})
    dataset_shard[std::string("d0/train/000000/") + map] = "{\"0\": {}}";
  {
    std::map<std::string, std::string> files = dataset_shard;
    files["d0/train/000000/scene_gt.json"] = "{";
    cases->push_back({"merge.dataset_scene_gt_truncated",
                      files,
                      {"merge", kDir + "/d0", "--out", kDir + "/merged"},
                      {kDir + "/d0/train/000000/scene_gt.json", "not valid JSON"}});
    files["d0/train/000000/scene_gt.json"] = "{}";
    cases->push_back({"merge.dataset_scene_gt_missing_image",
                      files,
                      {"merge", kDir + "/d0", "--out", kDir + "/merged"},
                      {kDir + "/d0/train/000000/scene_gt.json", "one entry per image"}});
    // scene_episode.json as vfgrasp wrote it before schema_version 2: no version, the reasons
    // as [[value, count]] pairs.
    files = dataset_shard;
    files["d0/train/000000/scene_episode.json"] =
        Swap(Swap(episode, R"("schema_version": 2, )", ""), R"({"no_tag": 1})", "[[1, 1]]");
    cases->push_back({"merge.dataset_scene_episode_before_schema_version_2",
                      files,
                      {"merge", kDir + "/d0", "--out", kDir + "/merged"},
                      {kDir + "/d0/train/000000/scene_episode.json",
                       "no schema_version (this vfgrasp reads 2): written by an older vfgrasp"}});
    files = dataset_shard;
    files.erase("d0/train/000000/scene_tags.json");
    cases->push_back({"merge.dataset_scene_tags_missing",
                      files,
                      {"merge", kDir + "/d0", "--out", kDir + "/merged"},
                      {kDir + "/d0/train/000000/scene_tags.json", "missing"}});
    files = dataset_shard;
    for (const auto& [name, text] : dataset_shard) files["d1" + name.substr(2)] = text;
    files["d1/.vfgrasp-dataset-plan.json"] = Swap(plan, "\"episodes\": 1", "\"episodes\": 2");
    cases->push_back({"merge.dataset_other_episode_count",
                      files,
                      {"merge", kDir + "/d0", kDir + "/d1", "--out", kDir + "/merged"},
                      {"episodes: 2 in " + kDir + "/d1, 1 in " + kDir + "/d0"}});
  }
  const std::map<std::string, std::string> sweep_shard = {
      {"s0/sweep.json", R"({"name": "s", "episodes": ["a"], "sweep_file": "x.yaml"})"},
      {"s0/episodes/000000/params.json", R"({"id": "a", "index": 0})"},
      {"s0/episodes/000000/summary.json", R"({"status": "ok"})"}};
  for (const auto& [word, file, text, reason] :
       std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
           {"params_truncated", "params.json", R"({"id": "a", "ind)", "not valid JSON"},
           {"params_without_id", "params.json", R"({"index": 0})", "no id"},
           {"summary_truncated", "summary.json", R"({"stat)", "not valid JSON"}}) {
    std::map<std::string, std::string> files = sweep_shard;
    files["s0/episodes/000000/" + file] = text;
    cases->push_back({"merge.sweep_" + word,
                      files,
                      {"merge", kDir + "/s0", "--out", kDir + "/merged"},
                      {kDir + "/s0/episodes/000000/" + file, reason}});
  }
}

// Part "Paths and messages" of issue 24: unknown subcommands, overrides of list items, camera
// mount links named where the scenario gives them, --out paths the system refuses.
void PathsAndMessagesCases(const std::map<std::string, std::string>& base,
                           std::vector<Case>* cases) {
  const std::string scenario = kDir + "/scenario.yaml";
  const auto add = [&](const std::string& name, std::map<std::string, std::string> files,
                       std::vector<std::string> args, std::vector<std::string> expect,
                       std::vector<std::string> reject = {}) {
    cases->push_back({"paths." + name, std::move(files), std::move(args), std::move(expect), false,
                      std::move(reject)});
  };
  add("unknown_subcommand", {}, {"runn", scenario, "--out", kOut},
      {"unknown subcommand 'runn' (did you mean 'run'?)", "render, sweep"});
  add("unknown_bench_subcommand", {}, {"bench", "simm"},
      {"unknown subcommand 'bench simm' (did you mean 'bench sim'?)"});
  add("unknown_subcommand_far", {}, {"frobnicate", scenario}, {"unknown subcommand 'frobnicate'"},
      {"did you mean"});

  // A scenario with a rig of two cameras; the second one's file, or its entry, mounts it on a
  // link the hand-arm does not have.
  const std::string one_camera = "camera:\n  model: camera.yaml\n  tags: tags.yaml\n";
  const std::string rig = Swap(base.at("scenario.yaml"), one_camera,
                               "cameras:\n  - name: front\n    model: camera.yaml\n    tags: "
                               "tags.yaml\n  - name: side\n    model: camera2.yaml\n    tags: "
                               "tags.yaml\n");
  const std::string pose =
      "pose: {position: [0.49, -0.38, 0.14], look_at: [0.13, 0.50, 0.69], up: [0, 0, 1]}";
  const std::string linked =
      Swap(base.at("camera.yaml"), "mount:\n  pose:", "mount:\n  link: no_such_link\n  pose:");
  const std::string link_reason = "camera mount link 'no_such_link'";
  add("mount_link_in_camera_file", {{"scenario.yaml", rig}, {"camera2.yaml", linked}},
      {"run", scenario, "--out", kOut},
      {At("scenario.yaml", LineOf(rig, "    model: camera2.yaml"), "cameras[1].model"), link_reason,
       "camera2.yaml", "is not a moving link"});
  add("mount_link_in_one_camera_file", {{"camera.yaml", linked}}, {"run", scenario, "--out", kOut},
      {At("scenario.yaml", LineOf(base.at("scenario.yaml"), "  model: camera.yaml"),
          "camera.model"),
       link_reason});
  const std::string rig_mount =
      Swap(rig, "    model: camera2.yaml\n",
           "    model: camera2.yaml\n    mount: {link: no_such_link, " + pose + "}\n");
  add("mount_link_in_scenario",
      {{"scenario.yaml", rig_mount}, {"camera2.yaml", base.at("camera.yaml")}},
      {"run", scenario, "--out", kOut},
      {At("scenario.yaml", LineOf(rig_mount, "    mount: {link"), "cameras[1].mount.link"),
       link_reason});
  add("mount_link_by_override", {{"scenario.yaml", rig}, {"camera2.yaml", base.at("camera.yaml")}},
      {"run", scenario, "--out", kOut, "--set",
       "cameras[1].mount={link: no_such_link, " + pose + "}"},
      {"key 'cameras[1].mount.link' (set by override 'cameras[1].mount=", link_reason});

  // --set of list items: the item must exist; a bad value names the item's key.
  const std::map<std::string, std::string> rig_files = {{"scenario.yaml", rig},
                                                        {"camera2.yaml", base.at("camera.yaml")}};
  add("set_item_bad_value", rig_files,
      {"run", scenario, "--out", kOut, "--set", "cameras[1].role=watch"},
      {"key 'cameras[1].role' (set by override 'cameras[1].role=watch' from --set)", "watch"});
  add("set_item_missing", rig_files,
      {"run", scenario, "--out", kOut, "--set", "cameras[2].role=record"},
      {"'cameras' has 2 items (from 0): 'cameras[2]' does not exist",
       "override the whole list 'cameras'"});
  add("set_item_of_no_list", {}, {"run", scenario, "--out", kOut, "--set", "camera[0].role=record"},
      {"key 'camera[0].role'", "'camera' is not a list here"});
  add("set_item_bad_index", rig_files,
      {"run", scenario, "--out", kOut, "--set", "cameras[-1].role=record"},
      {"'cameras[-1]' is not NAME or NAME[INDEX]"});

  // --out the system refuses: a name longer than 255 bytes, a path through a file.
  add("out_name_too_long", {}, {"run", scenario, "--out", kDir + "/" + std::string(256, 'n')},
      {"cannot be used: File name too long"});
  add("out_through_a_file", {}, {"run", scenario, "--out", kDir + "/sentinel/keep.txt/out"},
      {"sentinel/keep.txt/out' cannot be used: Not a directory"});
}

// Objects: `vfgrasp tags` and a scenario's object URDF on meshes that cannot be solids.
void ObjectCases(const std::map<std::string, std::string>& base, std::vector<Case>* cases) {
  const std::string cube_v =
      "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n";
  const std::string cube_f =
      "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\n"
      "f 3 5 7\nf 2 4 6\n";  // the last triangle, f 4 8 6, left out: open
  const std::string inward_f =
      "f 1 2 3\nf 2 4 3\nf 5 7 6\nf 6 7 8\nf 1 5 2\nf 2 5 6\nf 3 4 7\nf 4 8 7\nf 1 3 5\n"
      "f 3 7 5\nf 2 6 4\nf 4 6 8\n";
  const auto tags = [](const std::string& file) {
    return std::vector<std::string>{"tags", kDir + "/" + file};
  };
  cases->push_back(
      {"tags.missing_file", {}, tags("gone.stl"), {kDir + "/gone.stl", "does not exist"}});
  cases->push_back({"tags.unreadable_format",
                    {{"noise.stl", "this is not a mesh\n"}},
                    tags("noise.stl"),
                    {kDir + "/noise.stl", "cannot read this mesh"}});
  cases->push_back({"tags.open_mesh",
                    {{"open.obj", cube_v + cube_f}},
                    tags("open.obj"),
                    {kDir + "/open.obj", "the mesh is open"}});
  cases->push_back({"tags.negative_volume",
                    {{"inward.obj", cube_v + inward_f}},
                    tags("inward.obj"),
                    {kDir + "/inward.obj", "normals point inward", "reverse every face"}});
  cases->push_back({"tags.missing_texture",
                    {{"tex.mtl", "newmtl wood\nmap_Kd wood.png\n"},
                     {"tex.obj", "mtllib tex.mtl\nusemtl wood\n" + cube_v + inward_f}},
                    tags("tex.obj"),
                    {kDir + "/tex.mtl:2: map_Kd texture 'wood.png' does not exist (looked for " +
                     kDir + "/wood.png)"}});
  cases->push_back({"tags.mass_and_density",
                    {{"cube.obj", cube_v + cube_f}},
                    {"tags", kDir + "/cube.obj", "--mass", "1", "--density", "2"},
                    {"--mass", "--density"}});
  // An <inertial> no body can have (its largest principal moment above the sum of the others).
  cases->push_back(
      {"tags.urdf_inertia_no_body",
       {{"cube.obj", cube_v + cube_f + "f 4 8 6\n"},
        {"o.urdf",
         "<robot name='o'><link name='o'><inertial><mass value='1'/><inertia ixx='1' ixy='0' "
         "ixz='0' iyy='1' iyz='0' izz='3'/></inertial><collision><geometry><mesh "
         "filename='cube.obj'/></geometry></collision></link></robot>"}},
       tags("o.urdf"),
       {kDir + "/o.urdf", "link 'o': the inertia is no body's"}});
  // --auto and --out of the tag layout; a 2 mm cube that no tag fits on.
  const std::map<std::string, std::string> cube = {{"cube.obj", cube_v + cube_f + "f 4 8 6\n"}};
  const auto out = [&](const std::string& file) {
    return std::vector<std::string>{"tags", kDir + "/cube.obj", "--out", file};
  };
  std::map<std::string, std::string> cube_and_mine = cube;
  cube_and_mine["mine.yaml"] = "precious\n";
  cases->push_back({"tags.out_existing_file",
                    cube_and_mine,
                    out(kDir + "/mine.yaml"),
                    {kDir + "/mine.yaml", "is an existing file"}});
  cases->push_back({"tags.out_folder", cube, out(kDir), {kDir, "is a folder"}});
  cases->push_back({"tags.out_missing_folder",
                    cube,
                    out(kDir + "/gone/tags.yaml"),
                    {kDir + "/gone", "does not exist"}});
  std::vector<std::string> tiny = out(kOut);
  tiny.insert(tiny.end(), {"--units", "mm"});
  cases->push_back({"tags.out_no_flat_region_fits",
                    cube,
                    tiny,
                    {kDir + "/cube.obj", "no flat region of the mesh holds a tag"}});
  std::vector<std::string> bad_auto = out(kOut);
  bad_auto.insert(bad_auto.end(), {"--auto", "{margin: 0.001}"});
  cases->push_back({"tags.auto_unknown_key", cube, bad_auto, {"--auto", "margin", kUnknown}});
  // A scenario whose object (no <inertial>) is an open mesh.
  const std::string urdf =
      "<robot name='o'><link name='o'><collision><geometry><mesh filename='open.obj'/>"
      "</geometry></collision></link></robot>";
  cases->push_back(
      {"scenario.file.object_mesh_open",
       {{"open.obj", cube_v + cube_f},
        {"o.urdf", urdf},
        {"scenario.yaml", Edit(base.at("scenario.yaml"),
                               {"", "scenario.yaml", R, "  object:", "  object: o.urdf", "", ""})
                              .text}},
       CommandFor("scenario.yaml"),
       {kDir + "/open.obj", "the mesh is open"}});
  // A scenario whose object's material library names a texture that is not there.
  const std::string textured_urdf =
      "<robot name='o'><link name='o'><collision><geometry><mesh filename='tex.obj'/>"
      "</geometry></collision></link></robot>";
  cases->push_back(
      {"scenario.file.object_texture_missing",
       {{"tex.mtl", "newmtl wood\nKd 1 1 1\nmap_Kd textures/wood.png\n"},
        {"tex.obj", "mtllib tex.mtl\nusemtl wood\nvt 0 0\n" + cube_v + cube_f + "f 4 8 6\n"},
        {"o.urdf", textured_urdf},
        {"scenario.yaml", Edit(base.at("scenario.yaml"),
                               {"", "scenario.yaml", R, "  object:", "  object: o.urdf", "", ""})
                              .text}},
       CommandFor("scenario.yaml"),
       {kDir + "/tex.mtl:3: map_Kd texture 'textures/wood.png' does not exist (looked for " + kDir +
        "/textures/wood.png)"}});
}

std::vector<Case> AllCases() {
  const std::map<std::string, std::string> base = BaseFiles();
  std::vector<Mutation> mutations;
  ScenarioMutations(&mutations);
  CameraMutations(&mutations);
  VisionMutations(&mutations);
  TagMutations(&mutations);
  SweepMutations(&mutations);
  DatasetMutations(&mutations);
  std::vector<Case> cases;
  for (const Mutation& m : mutations) cases.push_back(FromMutation(base, m));
  WholeFileCases(&cases);
  ReferencedFileCases(base, &cases);
  OverrideCases(base, &cases);
  CommandLineCases(&cases);
  HugeSweepCases(&cases);
  NameScriptAndShardCases(base, &cases);
  PathsAndMessagesCases(base, &cases);
  ObjectCases(base, &cases);
  return cases;
}

// ---------------------------------------------------------------------------------------------
// Running a case.

struct Outcome {
  int exit_code = -1;  // or -signal
  std::string stderr_text;
  double seconds = 0.0;
  std::string setup_error;  // the test could not prepare or run the case
  std::set<std::string> entries_before, entries_after;  // every path in the case folder
};

std::string Expand(const std::string& text, const fs::path& dir) {
  return ReplaceAll(text, kDir, dir.string());
}

std::string FileText(const std::string& text, const fs::path& dir) {
  static const std::string big = BigFileText();
  return text == kBigFile ? big : Expand(text, dir);
}

std::set<std::string> Entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string() + (e.is_directory() ? "/" : ""));
  return out;
}

// The files a case writes: the base files with the case's own on top.
std::map<std::string, std::string> CaseFiles(const std::map<std::string, std::string>& base,
                                             const Case& c) {
  std::map<std::string, std::string> files = base;
  for (const auto& [name, text] : c.files) files[name] = text;
  return files;
}

void WriteCase(const std::map<std::string, std::string>& files, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, text] : files) {
    const fs::path file = dir / name;
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << FileText(text, dir);
    if (!out) throw std::runtime_error("cannot write " + file.string());
  }
}

Outcome RunCase(const std::map<std::string, std::string>& base, const Case& c,
                const fs::path& dir) {
  Outcome o;
  try {
    const std::map<std::string, std::string> files = CaseFiles(base, c);
    WriteCase(files, dir);
    o.entries_before = Entries(dir);
    std::vector<std::string> args = {VFGRASP_EXECUTABLE};
    for (const std::string& a : c.args) args.push_back(Expand(a, dir));
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string err_file = dir.string() + ".stderr", cwd = (dir / c.cwd).string();
    const auto start = Clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {  // only async-signal-safe calls until exec
      const int null = ::open("/dev/null", O_RDWR);
      const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (null < 0 || err < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(126);
      ::dup2(null, 0);
      ::dup2(null, 1);
      ::dup2(err, 2);
      ::execv(argv[0], argv.data());
      const char message[] = "bad_input_corpus_test: cannot execute " VFGRASP_EXECUTABLE "\n";
      if (::write(2, message, sizeof(message) - 1) < 0) ::_exit(127);
      ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::duration<double>(Clock::now() - start).count() > kKillAfter) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    o.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    o.stderr_text = ReadFile(err_file);
    o.entries_after = Entries(dir);
    // Every file the case wrote must be byte-for-byte what it wrote.
    for (const auto& [name, text] : files)
      if (ReadFile(dir / name) != FileText(text, dir)) o.setup_error += "changed: " + name + "; ";
  } catch (const std::exception& e) {
    o.setup_error += std::string("test could not run the case: ") + e.what();
  }
  return o;
}

std::string ShellQuote(const std::string& s) {
  std::string quoted = "'";
  quoted += ReplaceAll(s, "'", "'\\''");
  quoted += "'";
  return quoted;
}

// Everything wrong with the outcome of `c`, or "" if it was refused as it should be.
std::string Problems(const Case& c, const Outcome& o, const fs::path& dir) {
  std::vector<std::string> p;
  if (!o.setup_error.empty()) p.push_back(o.setup_error);
  if (o.exit_code != 2) p.push_back("exit code " + std::to_string(o.exit_code) + ", expected 2");
  if (o.stderr_text.rfind("error: ", 0) != 0) p.push_back("stderr does not start with 'error: '");
  if (o.stderr_text.find("internal error") != std::string::npos)
    p.push_back("stderr says 'internal error'");
  for (const std::string& e : c.expect) {
    // "a||b": either substring.
    const std::string expected = Expand(e, dir);
    bool found = false;
    for (std::size_t from = 0, bar = 0; bar != std::string::npos; from = bar + 2) {
      bar = expected.find("||", from);
      found = found || o.stderr_text.find(expected.substr(from, bar - from)) != std::string::npos;
    }
    if (!found) p.push_back("stderr lacks \"" + expected + "\"");
  }
  for (const std::string& r : c.reject)
    if (o.stderr_text.find(r) != std::string::npos) p.push_back("stderr has \"" + r + "\"");
  static const std::regex line_and_key(":[0-9]+: key '[^']+'");
  if (c.line_and_key && !std::regex_search(o.stderr_text, line_and_key))
    p.push_back("stderr has no \"FILE:LINE: key '...'\"");
  for (const std::string& e : o.entries_after)
    if (o.entries_before.count(e) == 0) p.push_back("written: " + e);
  for (const std::string& e : o.entries_before)
    if (o.entries_after.count(e) == 0) p.push_back("removed: " + e);
  std::string out;
  for (const std::string& s : p) out += (out.empty() ? "" : "; ") + s;
  return out;
}

TEST(BadInputCorpus, EveryCaseIsRefusedAsInputAndNothingIsWritten) {
  const auto start = Clock::now();
  const std::map<std::string, std::string> base = BaseFiles();
  const std::vector<Case> cases = AllCases();
  std::set<std::string> names;
  for (const Case& c : cases) ASSERT_TRUE(names.insert(c.name).second) << "two cases " << c.name;
  ASSERT_GE(cases.size(), 170u);

  const fs::path root = fs::temp_directory_path() / "vfgrasp_corpus";
  fs::remove_all(root);
  fs::create_directories(root);
  std::vector<Outcome> outcomes(cases.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next++) < cases.size();)
      outcomes[i] = RunCase(base, cases[i], root / cases[i].name);
  };
  std::vector<std::thread> workers;
  for (unsigned k = 0; k < std::max(2u, std::thread::hardware_concurrency()); ++k)
    workers.emplace_back(work);
  for (std::thread& t : workers) t.join();

  // VFGRASP_CORPUS_KEEP=1 keeps the folders and stderr of passing cases too.
  const char* keep = std::getenv("VFGRASP_CORPUS_KEEP");
  int failed = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const fs::path dir = root / c.name;
    const Outcome& o = outcomes[i];
    const std::string problems = Problems(c, o, dir);
    if (problems.empty() && keep == nullptr) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      fs::remove(dir.string() + ".stderr", ec);
      continue;
    }
    if (problems.empty()) continue;
    ++failed;
    std::string command = "cd ";
    command += ShellQuote(dir.string());
    command += " && " VFGRASP_EXECUTABLE;
    for (const std::string& a : c.args) {
      command += ' ';
      command += ShellQuote(Expand(a, dir));
    }
    ADD_FAILURE() << "case " << c.name << ": " << problems << "\n  command: " << command
                  << "\n  exit code: " << o.exit_code << "\n  stderr: " << o.stderr_text;
  }
  if (failed == 0 && keep == nullptr) {
    std::error_code ec;
    fs::remove_all(root, ec);  // every case's folder went with it passing
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  double child_seconds = 0.0;
  for (const Outcome& o : outcomes) child_seconds += o.seconds;
  std::printf("[  CORPUS  ] %zu cases in %.1f s (%.2f s per vfgrasp run), %d failed%s\n",
              cases.size(), seconds, child_seconds / double(cases.size()), failed,
              failed > 0 ? "; their folders are kept under $TMPDIR/vfgrasp_corpus/" : "");
  std::vector<std::size_t> order(cases.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return outcomes[a].seconds > outcomes[b].seconds;
  });
  std::printf("[  CORPUS  ] slowest:");
  for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k)
    std::printf(" %s %.2f s%s", cases[order[k]].name.c_str(), outcomes[order[k]].seconds,
                k + 1 < 5 ? "," : "\n");
  RecordProperty("cases", static_cast<int>(cases.size()));
  RecordProperty("failed", failed);
}

}  // namespace
