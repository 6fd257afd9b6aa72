// A real single-node Slurm for the tests: munged, slurmctld and slurmd (Debian's slurm-wlm and
// munge) started with a generated slurm.conf on free loopback ports in a temporary folder,
// SLURM_CONF pointing at it for sbatch / squeue / scancel, all stopped at the end. slurmd
// must run as root.
#pragma once
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

namespace gazeflow::testing {

class SlurmCluster {
 public:
  SlurmCluster() {
    namespace fs = std::filesystem;
    dir_ = fs::temp_directory_path() / ("gzslurm-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    {
      std::ofstream key(dir_ / "munge.key", std::ios::binary);
      std::mt19937_64 rng(std::random_device{}());
      for (int i = 0; i < 128; ++i) {
        const uint64_t v = rng();
        key.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
    fs::permissions(dir_ / "munge.key", fs::perms::owner_read, fs::perm_options::replace);
    const std::string d = dir_.string();
    socket_ = d + "/munge.sock";
    if (!sh("munged -f --key-file=" + d + "/munge.key -S " + socket_ + " --log-file=" + d +
            "/munged.log --pid-file=" + d + "/munged.pid --seed-file=" + d + "/munged.seed")) {
      error_ = "munged did not start (" + d + "/munged.log)";
      return;
    }
    const int ctld_port = free_port(), slurmd_port = free_port();
    std::ofstream(dir_ / "slurm.conf")
        << "ClusterName=gazeflowtest\nSlurmctldHost=localhost\nSlurmUser=root\nSlurmdUser=root\n"
        << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
        << "AuthType=auth/munge\nAuthInfo=socket=" << socket_ << "\nCredType=cred/munge\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
        << "SchedulerType=sched/backfill\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
        << "ReturnToService=2\nMpiDefault=none\n"
        << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
        << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    ::setenv("SLURM_CONF", (d + "/slurm.conf").c_str(), 1);
    if (!sh("slurmctld -i -f " + d + "/slurm.conf") ||
        !sh("slurmd -N localhost -f " + d + "/slurm.conf")) {
      error_ = "slurmctld or slurmd did not start (" + d + "/slurmctld.log, slurmd.log)";
      return;
    }
    for (int i = 0; i < 300; ++i) {  // up to 30 s for the node to register
      if (output("sinfo -h -o %t") == "idle\n") return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    error_ = "the Slurm node never became idle: " + output("sinfo 2>&1");
  }

  ~SlurmCluster() {
    sh("scontrol shutdown");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const std::string d = dir_.string();
    for (const char* pid : {"slurmd.pid", "slurmctld.pid", "munged.pid"})
      sh("test -f " + d + "/" + pid + " && kill $(cat " + d + "/" + pid + ") 2>/dev/null; true");
    ::unsetenv("SLURM_CONF");
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  const std::string& error() const { return error_; }  // empty once the cluster is up

  // The jobs still queued or running.
  std::string queue() const { return output("squeue -h -o %i"); }

  // Waits until job `id` has left the queue; false after `seconds`.
  bool wait_done(const std::string& id, int seconds) const {
    for (int i = 0; i < seconds * 10; ++i) {
      if (output("squeue -h -j " + id + " -o %i 2>/dev/null").empty()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  static bool sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; }
  static std::string output(const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[256];
      while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
      ::pclose(p);
    }
    return out;
  }

 private:
  static int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    const int port = ntohs(a.sin_port);
    ::close(fd);
    return port;
  }

  std::filesystem::path dir_;
  std::string socket_;
  std::string error_;
};

}  // namespace gazeflow::testing
