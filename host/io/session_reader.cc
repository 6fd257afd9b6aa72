// Session directory reader (PNG folders or videos).
#include "host/io/session_reader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/io/grey_image.h"
#include "host/io/rig_yaml.h"

namespace gazeflow {
namespace fs = std::filesystem;

namespace {

// The non-throwing forms throughout: a dangling or looping symlink among the frames is not a
// frame, and must not throw out of the reader (perf/fuzz/regressions/session_dir/).
std::vector<std::string> list_images(const fs::path& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& e = *it;
    std::error_code type_ec;
    if (!e.is_regular_file(type_ec)) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".bmp" ||
        ext == ".tif" || ext == ".tiff")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A frame's number: the last run of digits in its file name's stem; -1 when there is none.
long frame_number(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == end || end - begin > 9) return -1;
  return std::stol(stem.substr(begin, end - begin));
}

// Numbers the files of a folder and orders them by number; a name without a number, or two
// files with one number, is an error.
Status number_frames(const fs::path& dir, std::vector<std::string>* files, std::vector<int>* numbers) {
  std::vector<std::pair<long, std::string>> n;
  for (const std::string& f : *files) {
    const long k = frame_number(f);
    if (k < 0) return Status::Error(f + ": no frame number in the file name (expected e.g. 000031.png)");
    n.emplace_back(k, f);
  }
  std::sort(n.begin(), n.end());
  files->clear();
  numbers->clear();
  for (size_t i = 0; i < n.size(); ++i) {
    if (i && n[i].first == n[i - 1].first)
      return Status::Error(dir.string() + ": " + n[i - 1].second + " and " + n[i].second +
                           " are both frame " + std::to_string(n[i].first));
    files->push_back(n[i].second);
    numbers->push_back(static_cast<int>(n[i].first));
  }
  return Status::Ok();
}

// left.<ext> / right.<ext>: the first regular file with that stem.
std::string find_video(const fs::path& dir, const std::string& stem) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && it->path().stem() == stem)
      found.push_back(it->path().string());
  }
  std::sort(found.begin(), found.end());
  return found.empty() ? "" : found.front();
}


// --allow-gaps: keeps the frames both folders have; the rest between the first and the last
// frame are missing.
int keep_common_frames(std::vector<std::string>* right, std::vector<int>* right_numbers,
                       std::vector<std::string>* left, const std::vector<int>& left_numbers) {
  std::vector<std::string> r, l;
  std::vector<int> n;
  size_t j = 0;
  for (size_t i = 0; i < right_numbers->size(); ++i) {
    while (j < left_numbers.size() && left_numbers[j] < (*right_numbers)[i]) ++j;
    if (j < left_numbers.size() && left_numbers[j] == (*right_numbers)[i]) {
      r.push_back((*right)[i]);
      l.push_back((*left)[j]);
      n.push_back((*right_numbers)[i]);
    }
  }
  *right = std::move(r);
  *left = std::move(l);
  *right_numbers = std::move(n);
  if (right_numbers->empty()) return 0;
  return right_numbers->back() - right_numbers->front() + 1 -
         static_cast<int>(right_numbers->size());
}

}  // namespace

constexpr const char* kGapHint = " (--allow-gaps runs it with rows of success 0 for missing frames)";

Status SessionReader::open(const std::string& session_dir, bool allow_gaps) {
  dir_ = session_dir;
  const fs::path dir(session_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(session_dir + ": not a session directory");
  if (Status s = load_rig((dir / "rig.yml").string(), &rig_); !s.ok()) return s;

  const fs::path rdir = dir / "right", ldir = dir / "left";
  if (fs::is_directory(rdir, ec) && fs::is_directory(ldir, ec)) {
    video_ = false;
    right_files_ = list_images(rdir);
    left_files_ = list_images(ldir);
    if (right_files_.empty()) return Status::Error(rdir.string() + ": no image frames");
    std::vector<int> left_numbers;
    if (Status s = number_frames(rdir, &right_files_, &numbers_); !s.ok()) return s;
    if (Status s = number_frames(ldir, &left_files_, &left_numbers); !s.ok()) return s;
    missing_ = 0;
    if (allow_gaps) {
      missing_ = keep_common_frames(&right_files_, &numbers_, &left_files_, left_numbers);
      if (right_files_.empty())
        return Status::Error(session_dir + ": right/ and left/ have no frame number in common");
      left_numbers = numbers_;
    }
    // Frame numbers are what the outputs and the truth are matched by: a frame missing in
    // one camera, or in both, must not shift the frames after it.
    for (size_t i = 0; i < numbers_.size() || i < left_numbers.size(); ++i) {
      if (i >= left_numbers.size() || i >= numbers_.size() || numbers_[i] != left_numbers[i]) {
        const bool in_right = i < numbers_.size() &&
                              (i >= left_numbers.size() || numbers_[i] < left_numbers[i]);
        const int k = in_right ? numbers_[i] : left_numbers[i];
        const std::string counts =
            numbers_.size() == left_numbers.size()
                ? std::string()
                : "right/ has " + std::to_string(numbers_.size()) + " frames but left/ has " +
                      std::to_string(left_numbers.size()) + "; ";
        return Status::Error(session_dir + ": " + counts + "frame " + std::to_string(k) +
                             " is in " + (in_right ? "right/" : "left/") + " but not in " +
                             (in_right ? "left/" : "right/") + kGapHint);
      }
      if (!allow_gaps && i && numbers_[i] != numbers_[i - 1] + 1)
        return Status::Error(session_dir +
                             (numbers_[i] - 1 > numbers_[i - 1] + 1
                                  ? ": frames " + std::to_string(numbers_[i - 1] + 1) + "-" +
                                        std::to_string(numbers_[i] - 1) + " are"
                                  : ": frame " + std::to_string(numbers_[i - 1] + 1) + " is") +
                             " missing (" + fs::path(right_files_[i - 1]).filename().string() +
                             " is followed by " + fs::path(right_files_[i]).filename().string() +
                             ")" + kGapHint);
    }
    frames_ = static_cast<int>(right_files_.size());
    cv::Mat first;
    if (Status s = read_image(right_files_.front(), &first); !s.ok()) return s;
    return Status::Ok();
  }
  const std::string rv = find_video(dir, "right"), lv = find_video(dir, "left");
  if (rv.empty() || lv.empty())
    return Status::Error(session_dir + ": needs right/ and left/ frame folders or right.<ext> and left.<ext> videos");
  video_ = true;
  if (!right_cap_.open(rv)) return Status::Error(rv + ": cannot open video");
  if (!left_cap_.open(lv)) return Status::Error(lv + ": cannot open video");
  const int nr = static_cast<int>(right_cap_.get(cv::CAP_PROP_FRAME_COUNT));
  const int nl = static_cast<int>(left_cap_.get(cv::CAP_PROP_FRAME_COUNT));
  frames_ = nr > 0 && nl > 0 ? std::min(nr, nl) : -1;
  return Status::Ok();
}

Status SessionReader::read_image(const std::string& path, cv::Mat* grey) const {
  if (Status s = read_grey_image(path, grey); !s.ok()) return s;
  if (grey->cols != rig_.image_width || grey->rows != rig_.image_height)
    return Status::Error(path + ": image is " + std::to_string(grey->cols) + "x" +
                         std::to_string(grey->rows) + " but rig.yml says " +
                         std::to_string(rig_.image_width) + "x" + std::to_string(rig_.image_height));
  return Status::Ok();
}

bool SessionReader::claim(int* position) {
  if (video_ || next_ >= frames_) return false;
  *position = next_++;
  return true;
}

Status SessionReader::read_frame(int position, StereoFrame* f) const {
  if (video_ || position < 0 || position >= frames_)
    return Status::Error(dir_ + ": no folder frame at position " + std::to_string(position));
  f->index = numbers_[position];
  f->time_s = f->index / rig_.fps;
  if (Status s = read_image(right_files_[position], &f->right); !s.ok()) return s;
  return read_image(left_files_[position], &f->left);
}

bool SessionReader::next(StereoFrame* f, Status* status) {
  *status = Status::Ok();
  if (frames_ >= 0 && next_ >= frames_) return false;
  if (!video_) {
    if (!(*status = read_frame(next_, f)).ok()) return false;
  } else {
    f->index = next_;
    f->time_s = f->index / rig_.fps;
    cv::Mat r, l;
    if (!right_cap_.read(r) || !left_cap_.read(l)) return false;
    to_grey(r, &f->right);
    to_grey(l, &f->left);
    if (f->right.cols != rig_.image_width || f->right.rows != rig_.image_height ||
        f->left.size() != f->right.size()) {
      *status = Status::Error(dir_ + ": video frame " + std::to_string(next_) +
                              " size differs from rig.yml");
      return false;
    }
  }
  ++next_;
  return true;
}

}  // namespace gazeflow
