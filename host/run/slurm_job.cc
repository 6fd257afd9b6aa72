// sbatch script and job files of `gazeflow slurm`; submission through sbatch itself.
#include "host/run/slurm_job.h"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "host/io/atomic_file.h"
#include "host/io/file_head.h"
#include "host/io/json.h"
#include "host/io/quote.h"
#include "host/run/batch_share.h"
#include "host/run/manifest.h"

namespace gazeflow {

namespace {

Status no_nul(const char* what, const std::string& v) {
  if (v.find('\0') == std::string::npos) return Status::Ok();
  return Status::Error(std::string(what) + " \"" + quote::c_escape(v) + "\": holds a NUL byte");
}

}  // namespace

Status check_slurm_spec(const SlurmJobSpec& spec) {
  if (spec.sessions.empty()) return Status::Error("the job has no session");
  if (spec.sessions_per_task < 1 || spec.cpus_per_task < 1)
    return Status::Error("--sessions-per-task and --cpus-per-task must be >= 1");
  if (spec.root.empty() || spec.root[0] != '/')
    return Status::Error("-o \"" + quote::c_escape(spec.root) + "\": ROOT must be an absolute path");
  if (spec.gazeflow.empty() || spec.gazeflow[0] != '/')
    return Status::Error("the gazeflow binary \"" + quote::c_escape(spec.gazeflow) +
                         "\": not an absolute path");
  // ROOT/slurm/task-%a.log is --output: a filename pattern, where '%' is Slurm's.
  if (Status s = quote::sbatch_value("-o", spec.root, quote::SbatchValue::kFilename); !s.ok())
    return s;
  if (!spec.partition.empty())
    if (Status s = quote::sbatch_value("--partition", spec.partition); !s.ok()) return s;
  if (!spec.time_limit.empty())
    if (Status s = quote::sbatch_value("--time", spec.time_limit); !s.ok()) return s;
  // Everything else goes through quote::shell, which passes any byte but NUL.
  if (Status s = no_nul("the gazeflow binary", spec.gazeflow); !s.ok()) return s;
  for (const std::string& a : spec.batch_args)
    if (Status s = no_nul("the run option", a); !s.ok()) return s;
  std::string manifest;
  return resolved_list(spec.sessions, &manifest);
}

Status slurm_script(const SlurmJobSpec& spec, int tasks, std::string* script) {
  if (Status st = check_slurm_spec(spec); !st.ok()) return st;
  const std::string dir = spec.root + "/slurm";
  std::string s = "#!/bin/bash\n";
  s += "# Written by gazeflow slurm: " + std::to_string(spec.sessions.size()) + " sessions in " +
       std::to_string(tasks) + " array tasks of at most " +
       std::to_string(spec.sessions_per_task) + ".\n";
  s += "# Each task is a resumable gazeflow batch over its share: submitting this script again\n";
  s += "# redoes only what is not finished. Then: gazeflow slurm --collect " +
       quote::shell(spec.root) + "\n";
  // The values of these lines were checked by check_slurm_spec (quote::sbatch_value).
  s += "#SBATCH --job-name=gazeflow\n";
  s += "#SBATCH --array=0-" + std::to_string(tasks - 1) + "\n";
  s += "#SBATCH --output=" + dir + "/task-%a.log\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(spec.cpus_per_task) + "\n";
  if (!spec.partition.empty()) s += "#SBATCH --partition=" + spec.partition + "\n";
  if (!spec.time_limit.empty()) s += "#SBATCH --time=" + spec.time_limit + "\n";
  s += "set -eu\n";
  s += "exec " + quote::shell(spec.gazeflow) + " batch --manifest " +
       quote::shell(dir + "/manifest.txt") + " --share \"$SLURM_ARRAY_TASK_ID/" +
       std::to_string(tasks) + "\" -o " + quote::shell(spec.root) + " --batch-json " +
       quote::shell(dir) + "\"/batch-$SLURM_ARRAY_TASK_ID.json\" -j \"${SLURM_CPUS_PER_TASK:-" +
       std::to_string(spec.cpus_per_task) + "}\"";
  for (const std::string& a : spec.batch_args) s += " " + quote::shell(a);
  *script = s + "\n";
  return Status::Ok();
}

namespace {
// Bytes read of an existing job file to tell whether gazeflow slurm wrote it.
constexpr size_t kOwnHeadBytes = 4096;
}  // namespace

Status write_slurm_job(const SlurmJobSpec& spec, std::string* script, int* tasks) {
  namespace fs = std::filesystem;
  // Everything is checked and composed before the first file is written.
  const int n_tasks = parts_for(spec.sessions.size(), spec.sessions_per_task);
  std::string manifest, text;
  if (Status s = slurm_script(spec, n_tasks, &text); !s.ok()) return s;
  if (Status s = resolved_list(spec.sessions, &manifest); !s.ok()) return s;
  const std::string dir = spec.root + "/slurm";
  std::error_code ec;
  // ROOT/slurm of an earlier job is rewritten; a folder of the user's own by that name is not
  // (docs/guarantees.md): each of our three files must be absent or ours.
  for (const char* name : {"manifest.txt", "job.json", "job.sbatch"}) {
    const std::string p = dir + "/" + name;
    if (!fs::exists(fs::symlink_status(p, ec))) continue;
    const std::string head = file_head(p, kOwnHeadBytes);
    const bool ours = fs::is_regular_file(fs::symlink_status(p, ec)) &&
                      (head.rfind(kResolvedListHeader, 0) == 0 ||
                       head.rfind("# gazeflow slurm:", 0) == 0 ||  // an older job's manifest
                       head.find("Written by gazeflow slurm") != std::string::npos ||
                       head.find("\"batch_args\"") != std::string::npos);
    if (!ours)
      return Status::Error(p + ": exists and was not written by gazeflow slurm: not overwritten "
                           "(choose another -o)");
  }
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create: " + ec.message());
  *tasks = n_tasks;
  if (Status s = write_file_atomic(dir + "/manifest.txt", manifest); !s.ok()) return s;
  json::JsonWriter w;
  w.begin_object();
  w.key("sessions").value(static_cast<int64_t>(spec.sessions.size()));
  w.key("tasks").value(*tasks);
  w.key("sessions_per_task").value(spec.sessions_per_task);
  w.key("gazeflow").value(spec.gazeflow);
  w.key("batch_args").begin_array();
  for (const std::string& a : spec.batch_args) w.value(a);
  w.end_array();
  w.end_object();
  if (Status s = write_file_atomic(dir + "/job.json", w.str()); !s.ok()) return s;
  *script = dir + "/job.sbatch";
  if (Status s = write_file_atomic(*script, text); !s.ok()) return s;
  fs::permissions(*script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  return Status::Ok();
}

Status submit_slurm_job(const std::string& script, std::string* job_id) {
  const std::string cmd = "sbatch --parsable " + quote::shell(script) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return Status::Error("sbatch: cannot start it");
  std::string out;
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (status == -1 || !WIFEXITED(status))
    return Status::Error("sbatch " + script + ": did not run to its end");
  if (WEXITSTATUS(status) == 127)
    return Status::Error("sbatch not found: install Slurm (slurm-client), or run `sbatch " +
                         script + "` where Slurm is");
  if (WEXITSTATUS(status) != 0)
    return Status::Error("sbatch " + script + " failed: " + (out.empty() ? "no message" : out));
  // --parsable: "jobid" or "jobid;cluster"
  *job_id = out.substr(0, out.find(';'));
  if (job_id->empty() || job_id->find_first_not_of("0123456789") != std::string::npos)
    return Status::Error("sbatch " + script + ": unexpected reply '" + out + "'");
  return Status::Ok();
}

}  // namespace gazeflow
