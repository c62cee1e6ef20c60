#include "gearilc/io/output_stage.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

namespace gearilc::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMark = ".gearsim";
constexpr const char* kLock = ".lock";

std::string Hidden(const fs::path& final_path, const std::string& tag) {
  return (final_path.parent_path() / ("." + final_path.filename().string() + "." + tag + std::to_string(::getpid())))
      .string();
}

[[noreturn]] void Fail(const std::string& what, const std::string& path, const std::error_code& ec) {
  throw std::runtime_error(what + " " + path + ": " + ec.message());
}

// the staging an interrupt removes: temporary folders and files of the live stages
std::mutex& StagingMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& Staging() {
  static std::set<std::string> s;
  return s;
}
void Register(const std::string& p) {
  std::lock_guard<std::mutex> g(StagingMutex());
  Staging().insert(p);
}
void Unregister(const std::string& p) {
  std::lock_guard<std::mutex> g(StagingMutex());
  Staging().erase(p);
}

// a pid that names no running process (EPERM: it runs, as another user)
bool PidDead(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// the pid in a staging name: ".X.tmp123", ".X.old123" or "X.tmp123_456"; 0 when it is none
long StagingPid(const std::string& name) {
  for (const char* tag : {".tmp", ".old"}) {
    const auto at = name.rfind(tag);
    if (at == std::string::npos) continue;
    std::size_t i = at + 4, j = i;
    while (j < name.size() && name[j] >= '0' && name[j] <= '9') ++j;
    if (j == i || j - i > 9) continue;
    const bool hidden_form = name[0] == '.' && j == name.size();
    const bool journal_form = std::string(tag) == ".tmp" && j < name.size() && name[j] == '_';
    if (hidden_form || journal_form) return std::stol(name.substr(i, j - i));
  }
  return 0;
}

nlohmann::json ReadMark(const fs::path& dir) {
  std::ifstream in(dir / kMark);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

void WriteMark(const fs::path& dir, const std::string& command, const std::vector<std::string>& files) {
  const std::string path = (dir / kMark).string();
  std::ofstream out(path, std::ios::binary);
  out << nlohmann::json{{"written_by", "gearsim"}, {"command", command}, {"files", files}}.dump(1) << "\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

// what a folder is, and (for messages) a few of the entries that make it foreign
std::string Describe(const fs::path& dir, std::vector<std::string>* foreign) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  bool any = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kLock) continue;
    any = true;
    if (foreign && foreign->size() < 4) foreign->push_back(n + (e.is_directory() ? "/" : ""));
  }
  if (!any) return "";
  const auto mark = ReadMark(dir);
  if (mark.is_object() && mark.value("written_by", "") == "gearsim" && mark.contains("command") &&
      mark["command"].is_string())
    return mark["command"].get<std::string>();
  // outputs written before the mark existed: their summary, or their journal
  {
    std::ifstream in(dir / "summary.json");
    if (in) try {
        const auto j = nlohmann::json::parse(in);
        if (j.is_object() && j.contains("command") && j["command"].is_string() && j.contains("gearsim_version"))
          return j["command"].get<std::string>();
      } catch (const std::exception&) {
      }
  }
  if (fs::is_directory(dir / "cases", ec)) return "perturb";
  if (fs::is_directory(dir / "items", ec)) return "sweep";
  if (fs::exists(dir / "evaluations.jsonl", ec)) return "calibrate";
  return "foreign";
}

// the files of a marked replace-mode folder that its mark does not list (a user's additions)
std::vector<std::string> Unlisted(const fs::path& dir) {
  std::vector<std::string> out;
  const auto mark = ReadMark(dir);
  if (!mark.is_object() || !mark.contains("files") || !mark["files"].is_array()) return out;
  std::set<std::string> listed;
  for (const auto& f : mark["files"])
    if (f.is_string()) listed.insert(f.get<std::string>());
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_directory()) continue;
    const std::string rel = fs::relative(it->path(), dir).string();
    if (rel == kMark || rel == kLock || listed.count(rel)) continue;
    out.push_back(rel);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string List(const std::vector<std::string>& names, std::size_t shown = 3) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < shown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > shown) s += ", ...";
  return s;
}

// an --out that cannot be a folder of outputs, whatever it holds
void CheckTarget(const fs::path& final_dir, const std::string& shown) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(final_dir)) && !fs::exists(final_dir))
    throw OutputRefused("--out " + shown + " is a dangling symbolic link (to " + fs::read_symlink(final_dir).string() + ")");
  if (fs::exists(final_dir) && !fs::is_directory(final_dir))
    throw OutputRefused("--out " + shown + " exists and is not a folder");
  const fs::path abs = fs::weakly_canonical(fs::absolute(final_dir), ec);
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (abs == abs.root_path())
    throw OutputRefused("--out " + shown + " is the root folder: give a folder for the outputs");
  // the current folder, or one that holds it: replacing it would pull the ground from under us
  auto rel = fs::relative(cwd, abs, ec);
  if (!ec && !rel.empty() && *rel.begin() != "..")
    throw OutputRefused("--out " + shown + (rel == "." ? " is the current folder" : " holds the current folder") +
                        ": give a folder of its own for the outputs (for example --out out/run)");
  struct stat self {}, parent {};
  if (::stat(abs.c_str(), &self) == 0 && ::stat(abs.parent_path().c_str(), &parent) == 0 &&
      (self.st_dev != parent.st_dev || self.st_ino == parent.st_ino))
    throw OutputRefused("--out " + shown + " is a mount point (it cannot be swapped for a new folder): give a "
                        "folder inside it");
}

}  // namespace

void SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot sync " + path + ": " + std::strerror(err));
}

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / kLock).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    const std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
    throw OutputRefused(dir + " is in use by another gearsim (pid " + holder.substr(0, holder.find('\n')) +
                        "); wait for it to finish, or use another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // the lock holds without the pid; only the message of a second process is poorer
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

std::string FolderKind(const std::string& dir) { return Describe(dir, nullptr); }

void ReapStaleStaging(const std::string& folder, bool recurse) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  std::vector<fs::path> dead;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    const long pid = StagingPid(n);
    if (pid > 0 && pid != ::getpid() && PidDead(pid)) dead.push_back(e.path());
    else if (recurse && e.is_directory() && (n == "cases" || n == "items" || n == "traces"))
      ReapStaleStaging(e.path().string(), false);
  }
  for (const auto& p : dead) {
    fs::remove_all(p, ec);
    if (!ec) std::fprintf(stderr, "gearsim: removed %s (left by an interrupted gearsim)\n", p.string().c_str());
  }
}

namespace {
// the staging folders of one output folder beside it (.NAME.tmpPID, .NAME.oldPID) whose gearsim
// died: only those that carry gearsim's mark (or are empty), so a user's look-alike stays
void ReapSiblings(const fs::path& final_dir) {
  std::error_code ec;
  fs::path parent = final_dir.parent_path();
  if (parent.empty()) parent = ".";
  const std::string stem = "." + final_dir.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(stem, 0) != 0 || !e.is_directory()) continue;
    const std::string tail = n.substr(stem.size());
    if (tail.rfind("tmp", 0) != 0 && tail.rfind("old", 0) != 0) continue;
    const long pid = StagingPid(n);
    if (pid <= 0 || pid == ::getpid() || !PidDead(pid)) continue;
    if (!fs::is_empty(e.path(), ec) && !fs::exists(e.path() / kMark)) continue;
    fs::remove_all(e.path(), ec);
    if (!ec) std::fprintf(stderr, "gearsim: removed %s (left by an interrupted gearsim)\n", e.path().c_str());
  }
}
}  // namespace

OutputStage::OutputStage(std::string dir, std::string command, Mode mode, bool force)
    : dir_(std::move(dir)), command_(std::move(command)), mode_(mode) {
  std::error_code ec;
  if (dir_.empty()) throw OutputRefused("--out is empty: give a folder for the outputs");
  const std::string shown = dir_;
  fs::path final_dir(dir_);
  if (final_dir.filename().empty()) final_dir = final_dir.parent_path();  // "out/run/"
  if (final_dir.filename() == "." || final_dir.filename() == "..")
    final_dir = fs::weakly_canonical(fs::absolute(final_dir), ec);
  dir_ = final_dir.string();
  CheckTarget(final_dir, shown);
  fs::path parent = final_dir.parent_path();
  if (parent.empty()) parent = ".";
  ReapSiblings(final_dir);

  // whose folder it is: ours to replace or resume, or refused untouched
  std::vector<std::string> entries;
  const std::string kind = Describe(final_dir, &entries);
  if (kind == command_) ReapStaleStaging(dir_, true);
  bool clear = false;
  if (!kind.empty() && kind != command_) {
    const std::string what = kind == "foreign" ? "holds files that gearsim did not write (" + List(entries) + ")"
                                               : "is the output of `gearsim " + kind + "`";
    if (!force)
      throw OutputRefused("--out " + shown + " " + what + ", not of `gearsim " + command_ +
                          "`: give another --out, or --force to replace it");
    clear = mode_ == Mode::kInPlace;
  }
  if (kind == command_ && mode_ == Mode::kReplace && !force) {
    const auto extra = Unlisted(final_dir);
    if (!extra.empty())
      throw OutputRefused("--out " + shown + " holds files that `gearsim " + command_ + "` did not write (" +
                          List(extra) + "): move them out, give another --out, or --force to replace the folder");
  }

  if (!fs::exists(parent)) {
    fs::create_directories(parent, ec);
    if (ec) Fail("cannot create the folder", parent.string(), ec);
    made_parent_ = true;
  }
  if (!fs::exists(final_dir)) {
    fs::create_directory(final_dir, ec);
    if (ec) Fail("cannot create the output folder", dir_, ec);
    made_dir_ = true;
  }
  // the lock before anything is changed: a second gearsim on this folder stops here
  try {
    lock_ = std::make_unique<FolderLock>(dir_);
  } catch (...) {
    if (made_dir_) fs::remove_all(final_dir, ec);
    throw;
  }
  if (made_dir_ && mode_ == Mode::kReplace) Register(dir_);
  if (clear) Clear();
  if (mode_ == Mode::kInPlace) WriteMark(final_dir, command_, {});

  if (mode_ == Mode::kReplace) {
    temp_dir_ = Hidden(final_dir, "tmp");
    fs::remove_all(temp_dir_, ec);
    fs::create_directory(temp_dir_, ec);
    if (ec) Fail("cannot write the output folder", dir_ + " (making " + temp_dir_ + ")", ec);
    Register(temp_dir_);
    WriteMark(temp_dir_, command_, {});
  }
  // the folder must take a file now, not after an hour of simulation
  const std::string probe = (mode_ == Mode::kReplace ? fs::path(temp_dir_) : final_dir) / ".write_probe";
  {
    std::ofstream p(probe);
    p << "gearsim\n";
    p.close();
    if (!p) throw std::runtime_error("cannot write into the output folder " + dir_ + " (" + probe + ")");
  }
  fs::remove(probe, ec);
}

OutputStage::~OutputStage() {
  std::error_code ec;
  if (!committed_) {
    if (mode_ == Mode::kReplace) fs::remove_all(temp_dir_, ec);
    for (const auto& [tmp, final_path] : staged_) fs::remove(tmp, ec);
    // a folder made for this run that got nothing: it goes (with its lock)
    if (made_dir_ && mode_ == Mode::kReplace) fs::remove_all(dir_, ec);
    // in place: a folder made for this run that holds only its lock and mark goes too
    if (made_dir_ && mode_ == Mode::kInPlace) {
      bool bare = true;
      for (const auto& e : fs::directory_iterator(dir_, ec)) {
        const std::string n = e.path().filename().string();
        if (n != kLock && n != kMark && !(e.is_directory() && fs::is_empty(e.path(), ec))) bare = false;
      }
      if (bare && !ec) fs::remove_all(dir_, ec);
    }
    if (made_parent_) fs::remove(fs::path(dir_).parent_path(), ec);  // only if it is still empty
  }
  Unregister(temp_dir_);
  Unregister(dir_);
  for (const auto& [tmp, final_path] : staged_) Unregister(tmp);
}

std::string OutputStage::Path(const std::string& name) {
  const fs::path final_path = fs::path(dir_) / name;
  std::error_code ec;
  names_.push_back(name);
  if (mode_ == Mode::kReplace) {
    const fs::path p = fs::path(temp_dir_) / name;
    fs::create_directories(p.parent_path(), ec);
    if (ec) Fail("cannot create the folder", p.parent_path().string(), ec);
    staged_.emplace_back(p.string(), final_path.string());
    return p.string();
  }
  fs::create_directories(final_path.parent_path(), ec);
  if (ec) Fail("cannot create the folder", final_path.parent_path().string(), ec);
  const std::string tmp = Hidden(final_path, "tmp");
  staged_.emplace_back(tmp, final_path.string());
  Register(tmp);
  return tmp;
}

void OutputStage::WriteText(const std::string& name, const std::string& text) {
  const std::string p = Path(name);
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + p + " (the output folder " + dir_ + "): " + std::strerror(errno));
}

void OutputStage::Clear() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kLock || n == kMark) continue;
    fs::remove_all(e.path(), ec);
    if (ec) Fail("cannot clear the output folder: removing", e.path().string(), ec);
  }
}

void OutputStage::Commit() {
  std::error_code ec;
  for (const auto& [tmp, final_path] : staged_) SyncPath(tmp);
  if (mode_ == Mode::kInPlace) {
    // in staging order: the completion mark (staged last) appears last
    for (const auto& [tmp, final_path] : staged_) {
      fs::rename(tmp, final_path, ec);
      if (ec) Fail("cannot rename " + tmp + " to", final_path, ec);
    }
    SyncPath(dir_);
    committed_ = true;
    return;
  }
  WriteMark(temp_dir_, command_, names_);
  SyncPath((fs::path(temp_dir_) / kMark).string());
  for (const auto& dir : fs::recursive_directory_iterator(temp_dir_))
    if (dir.is_directory()) SyncPath(dir.path().string());
  SyncPath(temp_dir_);
  // swap the new folder in: the old one (if any) moves aside, then goes
  const std::string old = Hidden(fs::path(dir_), "old");
  const bool had_old = fs::exists(dir_);
  {
    // an interrupt waits for the swap: it removes the old folder or the staging, never the new one
    std::lock_guard<std::mutex> g(StagingMutex());
    if (had_old) {
      fs::remove_all(old, ec);
      fs::rename(dir_, old, ec);
      if (ec) Fail("cannot move the old output folder aside:", dir_, ec);
      Staging().insert(old);
    }
    fs::rename(temp_dir_, dir_, ec);
    if (ec) Fail("cannot rename " + temp_dir_ + " to", dir_, ec);
    committed_ = true;
    Staging().erase(dir_);
    Staging().erase(temp_dir_);
  }
  std::string parent = fs::path(dir_).parent_path().string();
  SyncPath(parent.empty() ? "." : parent);
  if (had_old) fs::remove_all(old, ec);
  Unregister(old);
}

void InstallInterruptCleanup() {
  sigset_t set;
  sigemptyset(&set);
  // a signal the caller ignores stays ignored (nohup's SIGHUP, a background job's SIGINT):
  // blocked, Linux would hold it for the waiter instead of dropping it
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&set, sig);
  }
  // every thread started after this inherits the mask: the signals reach only the waiter
  if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  std::thread([set]() {
    int sig = 0;
    if (::sigwait(&set, &sig) != 0) return;
    {
      std::lock_guard<std::mutex> g(StagingMutex());
      std::error_code ec;
      for (const auto& p : Staging()) fs::remove_all(p, ec);
    }
    const char msg[] = "\ngearsim: interrupted; the outputs staged so far were removed (a batch's finished items "
                       "stay journaled)\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }).detach();
}

}  // namespace gearilc::io
