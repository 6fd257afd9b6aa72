// The bodies of the fuzz targets of targets.h: compiled into the fuzzers by targets.cc and into
// tests/host/io/fuzz_corpus_test.cc. Include it in one translation unit of a program only (the
// targets are ordinary external functions; the helpers are inline).
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/utils/logger.hpp>

#include "engine/analytics/task_timeline.h"
#include "host/io/csv.h"
#include "host/io/grey_image.h"
#include "host/io/json.h"
#include "host/io/events_csv.h"
#include "host/io/poses_csv.h"
#include "host/io/rig_yaml.h"
#include "host/io/session_reader.h"
#include "host/io/truth_csv.h"
#include "host/io/zones_yaml.h"
#include "perf/fuzz/targets.h"

namespace gazeflow::fuzz {
namespace detail {

namespace fs = std::filesystem;

inline std::string as_string(const uint8_t* data, size_t size) {
  return size ? std::string(reinterpret_cast<const char*>(data), size) : std::string();
}

// A directory of this process, <base>/gazeflow-fuzz-<pid>, in /dev/shm (tmpfs) where there is
// one, since creating and removing files on a busy disk costs milliseconds, else in $TMPDIR or
// /tmp. libFuzzer does not always leave through exit(), so the directories of processes that
// are gone are removed when the next one starts.
inline const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    fs::path base = "/tmp";
    if (const char* t = std::getenv("TMPDIR"); t && *t) base = t;
    if (::access("/dev/shm", W_OK) == 0) base = "/dev/shm";
    const std::string prefix = "gazeflow-fuzz-";
    std::error_code ec;
    for (fs::directory_iterator it(base, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
        std::error_code rm_ec;
        fs::remove_all(it->path(), rm_ec);
      }
    }
    const fs::path d = base / (prefix + std::to_string(::getpid()));
    fs::remove_all(d, ec);
    if (!fs::create_directories(d, ec)) {
      std::fprintf(stderr, "gazeflow fuzz: cannot create %s: %s\n", d.c_str(), ec.message().c_str());
      std::abort();
    }
    std::atexit([] {
      std::error_code rm_ec;
      fs::remove_all(scratch_dir(), rm_ec);
    });
    return d;
  }();
  return dir;
}

// For parsers that only take a path: the input bytes in one file per process, a memfd (no
// disk) reached through /proc/self/fd, or a file in scratch_dir() where memfds are missing.
inline const std::string& input_file(const uint8_t* data, size_t size) {
  static int fd = -1;
  static std::string path;
  if (fd < 0) {
    fd = ::memfd_create("gazeflow-fuzz-input", MFD_CLOEXEC);
    if (fd >= 0) {
      path = "/proc/self/fd/" + std::to_string(fd);
    } else {
      path = (scratch_dir() / "input").string();
      fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    }
    if (fd < 0) {
      std::perror("gazeflow fuzz: input file");
      std::abort();
    }
  }
  if (::ftruncate(fd, 0) != 0) std::abort();
  for (size_t off = 0; off < size;) {
    const ssize_t n = ::pwrite(fd, data + off, size - off, static_cast<off_t>(off));
    if (n <= 0) std::abort();
    off += static_cast<size_t>(n);
  }
  return path;
}

// "Errors name the file": the message starts with the name the parser was given.
inline std::string check_error_names(const Status& s, const std::string& name) {
  if (s.ok() || s.message().rfind(name, 0) == 0) return "";
  return "the error does not start with the file name '" + name + "': " + s.message();
}

// Runs `body`; an exception escaping the parser is a violation (the CLI would terminate).
template <typename Body>
Outcome guarded(Body body) {
  try {
    return body();
  } catch (const std::exception& e) {
    return {Status::Error("exception"), std::string("an exception escaped: ") + e.what()};
  } catch (...) {
    return {Status::Error("exception"), "an exception of unknown type escaped"};
  }
}

template <typename M>
bool same_matx(const M& a, const M& b) {
  for (int i = 0; i < M::rows * M::cols; ++i)
    if (!(a.val[i] == b.val[i])) return false;
  return true;
}

inline bool same_rig(const StereoRig& a, const StereoRig& b) {
  return a.image_width == b.image_width && a.image_height == b.image_height && a.fps == b.fps &&
         same_matx(a.right.K, b.right.K) && same_matx(a.right.D, b.right.D) &&
         same_matx(a.left.K, b.left.K) && same_matx(a.left.D, b.left.D) && same_matx(a.R, b.R) &&
         a.T == b.T;
}

inline void write_json(const json::Value& v, json::JsonWriter* w) {
  switch (v.type) {
    case json::Value::Type::kNull: w->null(); break;
    case json::Value::Type::kBool: w->value(v.boolean); break;
    case json::Value::Type::kNumber: w->value(v.number); break;
    case json::Value::Type::kString: w->value(std::string_view(v.string)); break;
    case json::Value::Type::kArray:
      w->begin_array();
      for (const auto& e : v.array) write_json(e, w);
      w->end_array();
      break;
    case json::Value::Type::kObject:
      w->begin_object();
      for (const auto& [k, e] : v.object) {
        w->key(k);
        write_json(e, w);
      }
      w->end_object();
      break;
  }
}

inline std::string json_text(const json::Value& v) {
  json::JsonWriter w;
  write_json(v, &w);
  return w.str();
}

inline bool json_numbers_finite(const json::Value& v) {
  if (v.type == json::Value::Type::kNumber) return std::isfinite(v.number);
  for (const auto& e : v.array)
    if (!json_numbers_finite(e)) return false;
  for (const auto& [k, e] : v.object)
    if (!json_numbers_finite(e)) return false;
  return true;
}

inline std::string trimmed(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace detail

void quiet_opencv() {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

void die_on_violation(const char* target, const Outcome& o) {
  if (o.violation.empty()) return;
  std::fprintf(stderr, "\n==gazeflow-fuzz== %s: %s\n  (the parser returned: %s)\n", target,
               o.violation.c_str(), o.status.ok() ? "ok" : o.status.message().c_str());
  std::fflush(stderr);
  std::abort();
}

// ---------------------------------------------------------------------------------------------
// rig.yml

Outcome rig_yaml(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    const std::string& path = detail::input_file(data, size);
    StereoRig rig;
    Outcome o{load_rig(path, &rig), ""};
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, path);
      return o;
    }
    if (rig.image_width <= 0 || rig.image_height <= 0)
      o.violation = "accepted a non-positive image size";
    else if (!(std::isfinite(rig.fps) && rig.fps > 0))
      o.violation = "accepted fps " + std::to_string(rig.fps);
    else if (Status c = check_rig(rig, path); !c.ok())
      o.violation = "load_rig accepted a rig that check_rig rejects: " + c.message();
    if (!o.violation.empty()) return o;
    // What save_rig writes must read back as the same rig.
    const std::string copy = (detail::scratch_dir() / "rig.yml").string();
    StereoRig back;
    if (Status w = save_rig(copy, rig); !w.ok())
      o.violation = "save_rig failed: " + w.message();
    else if (Status r = load_rig(copy, &back); !r.ok())
      o.violation = "load_rig rejects what save_rig wrote: " + r.message();
    else if (!detail::same_rig(rig, back))
      o.violation = "the rig changed through save_rig and load_rig";
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// zones.yml

Outcome zones_yaml(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    const std::string& path = detail::input_file(data, size);
    std::vector<Zone> zones;
    Outcome o{load_zones(path, &zones), ""};
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, path);
      return o;
    }
    for (size_t i = 0; i < zones.size() && o.violation.empty(); ++i) {
      const Zone& z = zones[i];
      const std::string where = "zones[" + std::to_string(i) + "]: ";
      if (z.name.empty()) o.violation = where + "accepted an empty name";
      else if (!(std::isfinite(z.center[0]) && std::isfinite(z.center[1]) &&
                 std::isfinite(z.center[2])))
        o.violation = where + "accepted a non-finite centre";
      else if (!(z.radius_deg > 0 && z.radius_deg < 180))
        o.violation = where + "accepted radius_deg " + std::to_string(z.radius_deg);
    }
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// truth.csv and poses.csv: what is accepted reads back unchanged from its own formatting.

template <typename Row, typename Read, typename Format>
Outcome csv_table(const uint8_t* data, size_t size, const std::string& name,
                  const std::string& header, Read read, Format format) {
  return detail::guarded([&]() -> Outcome {
    std::istringstream in(detail::as_string(data, size));
    std::vector<Row> rows;
    Outcome o{read(in, name, &rows), ""};
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, name);
      return o;
    }
    auto text_of = [&](const std::vector<Row>& rs) {
      std::string t = header + "\n";
      for (const Row& r : rs) t += format(r) + "\n";
      return t;
    };
    const std::string once = text_of(rows);
    std::istringstream again(once);
    std::vector<Row> back;
    if (Status s = read(again, name, &back); !s.ok())
      o.violation = "rejects its own formatting of accepted rows: " + s.message();
    else if (text_of(back) != once)
      o.violation = "rows change when formatted and read again";
    return o;
  });
}

Outcome truth_csv(const uint8_t* data, size_t size) {
  return csv_table<TruthRow>(
      data, size, "truth.csv", kTruthHeader,
      [](std::istream& in, const std::string& name, std::vector<TruthRow>* rows) {
        return read_truth_csv(in, name, rows);
      },
      format_truth_row);
}

Outcome poses_csv(const uint8_t* data, size_t size) {
  return csv_table<PoseRow>(
      data, size, "poses.csv", std::string(kPosesHeader) + "," + kPosesExtraHeader,
      [](std::istream& in, const std::string& name, std::vector<PoseRow>* rows) {
        return read_poses_csv(in, name, rows);
      },
      format_pose_row);
}

Outcome events_csv(const uint8_t* data, size_t size) {
  return csv_table<Event>(
      data, size, "events.csv", kEventsCsvHeader,
      [](std::istream& in, const std::string& name, std::vector<Event>* rows) {
        return read_events_csv(in, name, rows);
      },
      format_event_csv_row);
}

// ---------------------------------------------------------------------------------------------
// The task timeline (--tasks FILE): read_tasks_csv opens the file and runs this parser.

Outcome tasks_csv(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    const std::string name = "tasks.csv";
    std::istringstream in(detail::as_string(data, size));
    std::vector<TaskInterval> tasks;
    Outcome o{parse_task_timeline(in, name, &tasks), ""};
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, name);
      return o;
    }
    for (const TaskInterval& t : tasks) {
      if (Status c = t.Check(); !c.ok()) return {o.status, "accepted a task that fails Check(): " + c.message()};
      if (t.label != detail::trimmed(t.label) || t.zone != detail::trimmed(t.zone))
        return {o.status, "a field was not trimmed: '" + t.label + "', '" + t.zone + "'"};
    }
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// JSON (summary.json, eval.json)

Outcome json(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    const std::string text = detail::as_string(data, size);
    json::Value v;
    Outcome o{json::parse(text, &v), ""};
    if (!o.status.ok()) {
      const std::string prefix = "JSON error at byte ";
      const std::string& m = o.status.message();
      if (m.rfind(prefix, 0) != 0)
        o.violation = "unexpected error form: " + m;
      else if (std::strtoull(m.c_str() + prefix.size(), nullptr, 10) > size)
        o.violation = "the error names a byte past the end: " + m;
      return o;
    }
    if (!detail::json_numbers_finite(v)) return {o.status, "accepted a non-finite number"};
    const std::string once = detail::json_text(v);
    json::Value back;
    if (Status s = json::parse(once, &back); !s.ok())
      o.violation = "rejects what JsonWriter wrote: " + s.message();
    else if (detail::json_text(back) != once)
      o.violation = "the document changes when written and parsed again";
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// The generic CSV helpers, line by line as the readers use them.

Outcome csv(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    std::istringstream in(detail::as_string(data, size));
    std::string line;
    while (std::getline(in, line)) {
      const std::vector<std::string> fields = csv::split(line);
      std::string joined, expected;
      for (size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
      for (char c : line)
        if (c != '\r' && c != '\n') expected += c;
      if (joined != expected) return {Status::Ok(), "split() loses or adds characters"};
      for (const std::string& f : fields) {
        const std::optional<double> v = csv::parse(f);
        if (!v) continue;
        if (!std::isfinite(*v)) return {Status::Ok(), "parse() accepted a non-finite value"};
        if (f.find('\0') != std::string::npos)
          return {Status::Ok(), "parse() accepted a field with a NUL byte"};
        const std::optional<double> back = csv::parse(csv::num(*v, 17));
        if (!back || *back != *v)
          return {Status::Ok(), "num(v, 17) does not read back as v for field '" + f + "'"};
        if (!csv::parse(csv::num(*v)))
          return {Status::Ok(), "num(v) is not a number for field '" + f + "'"};
      }
    }
    return Outcome{};
  });
}

// ---------------------------------------------------------------------------------------------
// Frame images (read_grey_image: libpng for plain 8-bit PNG, cv::imdecode for the rest).
// libpng rejects a chunk whose CRC is wrong, which almost every mutation makes it: the CRCs of
// a PNG's chunks are recomputed first, so that mutated sizes and chunk orders reach the code.

namespace detail {

inline uint32_t crc32(const unsigned char* p, size_t n) {
  static const auto table = [] {
    std::vector<uint32_t> t(256);
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

inline void fix_png_crcs(std::string* b) {
  static const char kSig[] = "\x89PNG\r\n\x1a\n";
  if (b->size() < 8 || b->compare(0, 8, kSig, 8) != 0) return;
  auto* u = reinterpret_cast<unsigned char*>(b->data());
  for (size_t at = 8; at + 12 <= b->size();) {
    const size_t len = size_t(u[at]) << 24 | size_t(u[at + 1]) << 16 | size_t(u[at + 2]) << 8 | u[at + 3];
    if (len > b->size() - at - 12) return;
    const uint32_t c = crc32(u + at + 4, len + 4);
    for (int k = 0; k < 4; ++k) u[at + 8 + len + k] = static_cast<unsigned char>(c >> (24 - 8 * k));
    at += 12 + len;
  }
}

}  // namespace detail

Outcome grey_image(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    std::string bytes = detail::as_string(data, size);
    detail::fix_png_crcs(&bytes);
    const std::string& path =
        detail::input_file(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    cv::Mat grey;
    Outcome o{read_grey_image(path, &grey), ""};
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, path);
      return o;
    }
    if (grey.empty() || grey.type() != CV_8UC1)
      o.violation = "not an 8-bit grey image (type " + std::to_string(grey.type()) + ", " +
                    std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + ")";
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// The session directory lister (SessionReader::open on PNG folders).
//
// Input: records separated by '\n'. A record "!" turns on allow_gaps. Any other record is a
// control byte c and a file name (at most 64 bytes; '/' and NUL become '_'; "", "." and ".."
// are skipped; at most 32 records):
//   c & 3         folder: 0 right/, 1 left/, 2 and 3 both
//   (c >> 2) & 7  entry: 0 a valid 4x4 image, 1 an empty file, 2 a 3x4 image (wrong size),
//                 3 a directory, 4 a symlink to ../rig.yml (a file but no image),
//                 5 a dangling symlink, 6 a symlink to itself, 7 a symlink to a valid image
// e.g. "B000000.png\nB000001.png\n" is a two-frame session. The rig is 4x4 pixels.
//
// The model below states the documented rules (session_reader.h): every regular file with an
// image extension is a frame, numbered by the last run of (at most 9) digits of its stem; no
// number, or one number twice, is an error; both folders must hold the same numbers without a
// gap, or with allow_gaps the common numbers are read and the others counted as missing; the
// first right frame must be a readable image of the rig's size. Entries that are not regular
// files, or whose type cannot be read (a symlink loop), are not frames.

namespace detail {

enum Entry { kImage, kEmpty, kWrongSize, kDir, kToRig, kDangling, kLoop, kToImage };

struct SessionScratch {
  fs::path dir;  // the session directory
  std::string rig_text;
  StereoRig rig;
  std::string image, wrong_size;  // PGM files

  SessionScratch() {
    dir = scratch_dir() / "session";
    fs::create_directories(dir);
    rig.image_width = rig.image_height = 4;
    rig.fps = 25;
    rig.right.K = rig.left.K = cv::Matx33d(100, 0, 2, 0, 100, 2, 0, 0, 1);
    rig.T = cv::Vec3d(-100, 0, 0);
    if (!save_rig((dir / "rig.yml").string(), rig).ok()) std::abort();
    image = "P5\n4 4\n255\n" + std::string(16, '\x80');
    wrong_size = "P5\n3 4\n255\n" + std::string(12, '\x80');
    std::ofstream(dir / "frame.pgm", std::ios::binary) << image;
  }
};

inline bool write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
  return static_cast<bool>(out);
}

// Creates the entry; false when the name is taken (or cannot be created).
inline bool make_entry(const SessionScratch& s, const fs::path& p, Entry kind) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(p, ec))) return false;
  switch (kind) {
    case kImage: return write_file(p, s.image);
    case kEmpty: return write_file(p, "");
    case kWrongSize: return write_file(p, s.wrong_size);
    case kDir: return fs::create_directory(p, ec);
    case kToRig: fs::create_symlink("../rig.yml", p, ec); return !ec;
    case kDangling: fs::create_symlink("nowhere.png", p, ec); return !ec;
    case kLoop: fs::create_symlink(p.filename(), p, ec); return !ec;
    case kToImage: fs::create_symlink("../frame.pgm", p, ec); return !ec;
  }
  return false;
}

// The model's frame number of a file name; -1 when it has none.
inline long model_frame_number(const std::string& name) {
  const std::string stem = fs::path(name).stem().string();
  long end = static_cast<long>(stem.size());
  while (end > 0 && !(stem[end - 1] >= '0' && stem[end - 1] <= '9')) --end;
  long begin = end;
  while (begin > 0 && stem[begin - 1] >= '0' && stem[begin - 1] <= '9') --begin;
  if (begin == end || end - begin > 9) return -1;
  return std::stol(stem.substr(begin, end - begin));
}

// The model's frames of one folder (number -> entry); false when the folder is an error.
inline bool model_folder(const std::map<std::string, Entry>& entries, std::map<long, Entry>* frames) {
  static const std::set<std::string> kExt = {".png", ".jpg", ".jpeg", ".pgm", ".bmp", ".tif", ".tiff"};
  for (const auto& [name, kind] : entries) {
    if (kind == kDir || kind == kDangling || kind == kLoop) continue;  // not regular files
    std::string ext = fs::path(name).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!kExt.count(ext)) continue;
    const long k = model_frame_number(name);
    if (k < 0 || frames->count(k)) return false;
    (*frames)[k] = kind;
  }
  return true;
}

}  // namespace detail

Outcome session_dir(const uint8_t* data, size_t size) {
  using detail::Entry;
  namespace fs = std::filesystem;
  static const detail::SessionScratch scratch;
  return detail::guarded([&]() -> Outcome {
    // Fresh right/ and left/ folders: emptied rather than removed (cheaper).
    const fs::path right = scratch.dir / "right", left = scratch.dir / "left";
    for (const fs::path& d : {right, left}) {
      fs::create_directory(d);
      std::vector<fs::path> old;
      for (const auto& e : fs::directory_iterator(d)) old.push_back(e.path());
      for (const fs::path& p : old) fs::remove_all(p);
    }

    bool allow_gaps = false;
    std::map<std::string, Entry> entries[2];  // right, left
    const std::string text = detail::as_string(data, size);
    size_t records = 0;
    for (size_t from = 0; from < text.size() && records < 32;) {
      size_t to = text.find('\n', from);
      if (to == std::string::npos) to = text.size();
      const std::string rec = text.substr(from, to - from);
      from = to + 1;
      if (rec == "!") { allow_gaps = true; continue; }
      if (rec.empty()) continue;
      ++records;
      const unsigned c = static_cast<unsigned char>(rec[0]);
      std::string name = rec.substr(1, 64);
      for (char& ch : name)
        if (ch == '/' || ch == '\0') ch = '_';
      if (name.empty() || name == "." || name == "..") continue;
      const Entry kind = static_cast<Entry>((c >> 2) & 7);
      const unsigned folder = c & 3;
      for (int side = 0; side < 2; ++side) {
        if (folder < 2 && static_cast<int>(folder) != side) continue;
        if (detail::make_entry(scratch, (side == 0 ? right : left) / name, kind))
          entries[side].emplace(name, kind);
      }
    }

    // What the documented rules say.
    std::map<long, Entry> frames[2];
    bool model_ok = detail::model_folder(entries[0], &frames[0]) &&
                    detail::model_folder(entries[1], &frames[1]) && !frames[0].empty();
    std::vector<std::pair<long, std::pair<Entry, Entry>>> read;  // number, (right, left)
    long missing = 0;
    if (model_ok) {
      for (const auto& [k, kind] : frames[0]) {
        auto it = frames[1].find(k);
        if (it != frames[1].end()) read.push_back({k, {kind, it->second}});
      }
      if (allow_gaps) {
        model_ok = !read.empty();
        if (model_ok)
          missing = read.back().first - read.front().first + 1 - static_cast<long>(read.size());
      } else {
        model_ok = read.size() == frames[0].size() && read.size() == frames[1].size() &&
                   read.back().first - read.front().first + 1 == static_cast<long>(read.size());
      }
    }
    auto readable = [](Entry e) { return e == detail::kImage || e == detail::kToImage; };
    if (model_ok) model_ok = readable(read.front().second.first);

    SessionReader reader;
    Outcome o{reader.open(scratch.dir.string(), allow_gaps), ""};
    const std::string sdir = scratch.dir.string();
    if (o.status.ok() != model_ok) {
      o.violation = o.status.ok() ? "open() accepted a session the rules reject"
                                  : "open() rejected a session the rules accept";
      return o;
    }
    if (!o.status.ok()) {
      o.violation = detail::check_error_names(o.status, sdir);
      return o;
    }
    if (reader.frame_count() != static_cast<int>(read.size()))
      return {o.status, "frame_count() " + std::to_string(reader.frame_count()) + ", expected " +
                            std::to_string(read.size())};
    if (reader.missing_frames() != missing)
      return {o.status, "missing_frames() " + std::to_string(reader.missing_frames()) +
                            ", expected " + std::to_string(missing)};
    for (const auto& [k, kinds] : read) {
      StereoFrame f;
      Status s;
      const bool got = reader.next(&f, &s);
      const bool want = readable(kinds.first) && readable(kinds.second);
      if (got != want || got != s.ok())
        return {o.status, "next() at frame " + std::to_string(k) + " returned " +
                              (got ? "a frame" : "no frame") + " (" +
                              (s.ok() ? "ok" : s.message()) + ")"};
      if (!got) {
        if (std::string v = detail::check_error_names(s, sdir); !v.empty()) return {o.status, v};
        return o;
      }
      if (f.index != k || f.right.size() != cv::Size(4, 4) || f.left.size() != cv::Size(4, 4))
        return {o.status, "next() returned frame " + std::to_string(f.index) + ", expected " +
                              std::to_string(k)};
    }
    StereoFrame f;
    Status s;
    if (reader.next(&f, &s) || !s.ok()) return {o.status, "next() reads past the last frame"};
    return o;
  });
}

}  // namespace gazeflow::fuzz

// The session-list and job-script targets (manifest, slurm_script).
#include "perf/fuzz/targets_lists_impl.h"
