// What the launcher records of a process that ignores SIGINT: the threads of its process group from a made-up
// /proc and from a real sleeping child, and the child's stacks when gdb is installed.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "msl/launcher/stuck_report.hpp"

namespace fs = std::filesystem;
using msl::launcher::ThreadState;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text << "\n";
}

TEST(StuckReport, ListsEveryThreadOfTheGroupOnlyWithItsSystemCall) {
  const fs::path proc = fs::path(::testing::TempDir()) / "msl_stuck_proc";
  fs::remove_all(proc);
  // Group 100: its leader with two threads (a comm with spaces and parentheses), and a child in the group.
  write(proc / "100/stat", "100 (node (x) y) S 1 100 100 0 -1");
  write(proc / "100/task/100/stat", "100 (node (x) y) S 1 100 100 0 -1");
  write(proc / "100/task/100/syscall", "202 0x1 0x0 0x0 0x0 0x0 0x0 0x7ffc 0x7f00");
  write(proc / "100/task/103/stat", "103 (dds.udp) R 1 100 100 0 -1");
  write(proc / "100/task/103/syscall", "running");
  write(proc / "104/stat", "104 (sleep) S 100 100 100 0 -1");
  write(proc / "104/task/104/stat", "104 (sleep) S 100 100 100 0 -1");
  write(proc / "104/task/104/syscall", "-1 0x7ffc 0x7f00");
  // Another group, and a file that is not a process.
  write(proc / "200/stat", "200 (other) S 1 200 200 0 -1");
  write(proc / "200/task/200/stat", "200 (other) S 1 200 200 0 -1");
  write(proc / "self/stat", "1 (x) S 1 100 100");

  const std::vector<ThreadState> threads = msl::launcher::group_threads(100, proc.string());
  ASSERT_EQ(threads.size(), 3u);
  EXPECT_EQ(threads[0].tid, 100);
  EXPECT_EQ(threads[0].name, "node (x) y");
  EXPECT_EQ(threads[0].syscall, "futex");
  EXPECT_EQ(threads[1].tid, 103);
  EXPECT_EQ(threads[1].state, 'R');
  EXPECT_EQ(threads[1].syscall, "running");
  EXPECT_EQ(threads[2].pid, 104);
  EXPECT_EQ(threads[2].syscall, "no system call");
  EXPECT_EQ(msl::launcher::summarize_threads(threads),
            "3 threads in 2 processes: 1 in futex, 1 in no system call, 1 running");
  EXPECT_EQ(msl::launcher::format_threads(threads),
            "  pid 100 tid 100 (node (x) y) S in futex\n"
            "  pid 100 tid 103 (dds.udp) R running\n"
            "  pid 104 tid 104 (sleep) S in no system call\n");
  EXPECT_TRUE(msl::launcher::group_threads(555, proc.string()).empty());
}

TEST(StuckReport, NamesTheCallsAThreadWaitsIn) {
  EXPECT_EQ(msl::launcher::syscall_name(SYS_futex), "futex");
  EXPECT_EQ(msl::launcher::syscall_name(SYS_recvfrom), "recvfrom");
  EXPECT_EQ(msl::launcher::syscall_name(SYS_clock_nanosleep), "clock_nanosleep");
  EXPECT_EQ(msl::launcher::syscall_name(100000), "syscall 100000");
}

// A child in its own process group, sleeping: what a stuck node looks like from the launcher.
struct SleepingChild {
  SleepingChild() {
    pid = ::fork();
    if (pid == 0) {
      ::setpgid(0, 0);
      ::execl("/bin/sleep", "sleep", "30", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::setpgid(pid, pid);
  }
  ~SleepingChild() {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  // Until the child runs sleep (exec done, in its system call).
  bool sleeping() const {
    for (int i = 0; i < 200; ++i) {
      const auto threads = msl::launcher::group_threads(pid);
      if (threads.size() == 1 && threads[0].name == "sleep" &&
          threads[0].syscall.find("sleep") != std::string::npos)
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  pid_t pid = -1;
};

TEST(StuckReport, SeesARealProcessAsleepInItsSystemCall) {
  SleepingChild child;
  ASSERT_GT(child.pid, 0);
  ASSERT_TRUE(child.sleeping()) << msl::launcher::format_threads(msl::launcher::group_threads(child.pid));
  const auto threads = msl::launcher::group_threads(child.pid);
  EXPECT_EQ(threads[0].pid, child.pid);
  EXPECT_EQ(threads[0].state, 'S');
  EXPECT_EQ(msl::launcher::summarize_threads(threads).rfind("1 thread in 1 process: 1 in ", 0), 0u);
}

// Polls a capture as the launcher's loop does, until its gdbs are done.
std::string capture(const std::vector<int>& pids, const std::string& gdb, double timeout_s) {
  msl::launcher::StackCapture c(pids, gdb, timeout_s, std::chrono::steady_clock::now());
  while (!c.done(std::chrono::steady_clock::now())) {
    std::vector<pollfd> fds;
    for (int fd : c.fds()) fds.push_back({fd, POLLIN, 0});
    ::poll(fds.data(), fds.size(), 50);
    c.read();
  }
  return c.finish();
}

TEST(StuckReport, TakesTheStacksWithGdbWhenItIsInstalled) {
  EXPECT_EQ(capture({1234}, "", 1.0), "  (no stacks: gdb is not installed)\n");
  const std::string gdb = msl::launcher::find_on_path("gdb");
  if (gdb.empty()) GTEST_SKIP() << "gdb is not installed";
  SleepingChild child;
  ASSERT_TRUE(child.sleeping());
  const std::string stacks = capture({child.pid}, gdb, 20.0);
  EXPECT_NE(stacks.find("stacks of pid " + std::to_string(child.pid)), std::string::npos) << stacks;
  EXPECT_NE(stacks.find("#0 "), std::string::npos) << stacks;
  EXPECT_NE(stacks.find("nanosleep"), std::string::npos) << stacks;
  EXPECT_EQ(stacks.find("did not finish in time"), std::string::npos) << stacks;
  // gdb detached: the child sleeps on (in restart_syscall, its sleep interrupted by the attach).
  EXPECT_EQ(::waitpid(child.pid, nullptr, WNOHANG), 0);
  const auto threads = msl::launcher::group_threads(child.pid);
  ASSERT_EQ(threads.size(), 1u);
  EXPECT_EQ(threads[0].state, 'S') << msl::launcher::format_threads(threads);
}

TEST(StuckReport, AGdbThatTakesTooLongIsEndedAndItsProcessGoesOn) {
  const std::string gdb = msl::launcher::find_on_path("gdb");
  if (gdb.empty()) GTEST_SKIP() << "gdb is not installed";
  SleepingChild child;
  ASSERT_TRUE(child.sleeping());
  // A deadline gdb cannot meet: it is killed, the report says so, and the child is not left stopped.
  const std::string stacks = capture({child.pid}, gdb, 0.0);
  EXPECT_NE(stacks.find("did not finish in time"), std::string::npos) << stacks;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto threads = msl::launcher::group_threads(child.pid);
  ASSERT_EQ(threads.size(), 1u);
  EXPECT_EQ(threads[0].state, 'S') << msl::launcher::format_threads(threads);
}

}  // namespace
