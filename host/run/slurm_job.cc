// sbatch script and job files of `gazeflow slurm`; submission through sbatch itself.
#include "host/run/slurm_job.h"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/batch_share.h"

namespace gazeflow {

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string slurm_script(const SlurmJobSpec& spec, int tasks) {
  const std::string dir = spec.root + "/slurm";
  std::string s = "#!/bin/bash\n";
  s += "# Written by gazeflow slurm: " + std::to_string(spec.sessions.size()) + " sessions in " +
       std::to_string(tasks) + " array tasks of at most " +
       std::to_string(spec.sessions_per_task) + ".\n";
  s += "# Each task is a resumable gazeflow batch over its share: submitting this script again\n";
  s += "# redoes only what is not finished. Then: gazeflow slurm --collect " +
       shell_quote(spec.root) + "\n";
  s += "#SBATCH --job-name=gazeflow\n";
  s += "#SBATCH --array=0-" + std::to_string(tasks - 1) + "\n";
  s += "#SBATCH --output=" + dir + "/task-%a.log\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(spec.cpus_per_task) + "\n";
  if (!spec.partition.empty()) s += "#SBATCH --partition=" + spec.partition + "\n";
  if (!spec.time_limit.empty()) s += "#SBATCH --time=" + spec.time_limit + "\n";
  s += "set -eu\n";
  s += "exec " + shell_quote(spec.gazeflow) + " batch --manifest " +
       shell_quote(dir + "/manifest.txt") + " --share \"$SLURM_ARRAY_TASK_ID/" +
       std::to_string(tasks) + "\" -o " + shell_quote(spec.root) + " --batch-json " +
       shell_quote(dir) + "\"/batch-$SLURM_ARRAY_TASK_ID.json\" -j \"${SLURM_CPUS_PER_TASK:-" +
       std::to_string(spec.cpus_per_task) + "}\"";
  for (const std::string& a : spec.batch_args) s += " " + shell_quote(a);
  return s + "\n";
}

Status write_slurm_job(const SlurmJobSpec& spec, std::string* script, int* tasks) {
  namespace fs = std::filesystem;
  const std::string dir = spec.root + "/slurm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create: " + ec.message());
  *tasks = parts_for(spec.sessions.size(), spec.sessions_per_task);
  std::string manifest = "# gazeflow slurm: the job's sessions, in order\n";
  for (const std::string& s : spec.sessions) {
    if (s.find('\n') != std::string::npos)
      return Status::Error(s + ": a session path with a newline cannot go into a manifest");
    manifest += s + "\n";
  }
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
  if (Status s = write_file_atomic(*script, slurm_script(spec, *tasks)); !s.ok()) return s;
  fs::permissions(*script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  return Status::Ok();
}

Status submit_slurm_job(const std::string& script, std::string* job_id) {
  const std::string cmd = "sbatch --parsable " + shell_quote(script) + " 2>&1";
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
