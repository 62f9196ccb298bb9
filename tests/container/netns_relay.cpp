// msl_netns_relay IF_A IF_B [--loss PERCENT] [--delay-ms MS] [--seed N]
// A lossy, slow cable for the network-namespace tests, where the kernel has no netem: a user-space Ethernet
// bridge between two interfaces of its namespace that drops each frame with the given probability and
// delivers the others after the given delay, both ways (multicast discovery and unicast data alike). Runs
// until SIGINT / SIGTERM, then prints "netns_relay: A->B forwarded N dropped M, B->A forwarded N dropped M".
// Needs CAP_NET_RAW (the tests run as root). Exit 0, 1 on a socket error, 2 on bad usage.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "msl/common/signals.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Port {
  std::string name;
  int fd = -1;
  int index = 0;
  std::uint64_t forwarded = 0;  // frames received here and sent out of the other port
  std::uint64_t dropped = 0;
};

struct Pending {
  Clock::time_point due;
  int to = 0;  // port index 0 / 1
  std::vector<unsigned char> frame;
};

bool open_port(Port* p) {
  p->fd = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (p->fd < 0) return false;
  p->index = static_cast<int>(if_nametoindex(p->name.c_str()));
  if (p->index == 0) return false;
  sockaddr_ll addr{};
  addr.sll_family = AF_PACKET;
  addr.sll_protocol = htons(ETH_P_ALL);
  addr.sll_ifindex = p->index;
  if (bind(p->fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return false;
  packet_mreq mreq{};  // every frame, not only those addressed to this interface
  mreq.mr_ifindex = p->index;
  mreq.mr_type = PACKET_MR_PROMISC;
  const int on = 1;  // tells which frames left their sender with the checksum still to be filled in
  return setsockopt(p->fd, SOL_PACKET, PACKET_ADD_MEMBERSHIP, &mreq, sizeof mreq) == 0 &&
         setsockopt(p->fd, SOL_PACKET, PACKET_AUXDATA, &on, sizeof on) == 0;
}

// A veth hands frames on with the UDP checksum left to the receiving side (checksum offload); copied as
// bytes, that promise is lost. IPv4 lets UDP go without a checksum: 0.
void clear_pending_udp_checksum(unsigned char* frame, std::size_t size) {
  constexpr std::size_t kEth = 14;
  if (size < kEth + 20 || frame[12] != 0x08 || frame[13] != 0x00) return;  // IPv4 only
  const unsigned char* ip = frame + kEth;
  const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0f) * 4;
  const bool first_fragment = ((ip[6] & 0x1f) == 0 && ip[7] == 0);
  if (ip[9] != 17 || !first_fragment || size < kEth + ihl + 8) return;  // UDP header here
  frame[kEth + ihl + 6] = 0;
  frame[kEth + ihl + 7] = 0;
}

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  if (argc < 3) {
    std::fprintf(stderr, "usage: msl_netns_relay IF_A IF_B [--loss PERCENT] [--delay-ms MS] [--seed N]\n");
    return 2;
  }
  Port ports[2];
  ports[0].name = argv[1];
  ports[1].name = argv[2];
  double loss = 0.0, delay_ms = 0.0;
  unsigned seed = 1;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    char* end = nullptr;
    const double v = std::strtod(argv[i + 1], &end);
    if (end == argv[i + 1] || *end != '\0' || v < 0) {
      std::fprintf(stderr, "msl_netns_relay: %s: not a number >= 0: %s\n", key.c_str(), argv[i + 1]);
      return 2;
    }
    if (key == "--loss" && v <= 100) {
      loss = v / 100.0;
    } else if (key == "--delay-ms") {
      delay_ms = v;
    } else if (key == "--seed") {
      seed = static_cast<unsigned>(v);
    } else {
      std::fprintf(stderr, "msl_netns_relay: unknown option or value: %s %s\n", key.c_str(), argv[i + 1]);
      return 2;
    }
  }
  if ((argc - 3) % 2 != 0) {
    std::fprintf(stderr, "msl_netns_relay: %s needs a value\n", argv[argc - 1]);
    return 2;
  }
  for (Port& p : ports) {
    if (!open_port(&p)) {
      std::fprintf(stderr, "msl_netns_relay: %s: %s\n", p.name.c_str(), std::strerror(errno));
      return 1;
    }
  }
  std::mt19937 rng(seed);
  std::bernoulli_distribution drop(loss);
  const auto delay = std::chrono::microseconds(static_cast<std::int64_t>(delay_ms * 1000.0));
  std::deque<Pending> queue;  // in due order: one delay for every frame
  std::vector<unsigned char> buffer(65536);
  std::printf("netns_relay: %s <-> %s, loss %.1f %%, delay %.1f ms\n", ports[0].name.c_str(),
              ports[1].name.c_str(), loss * 100.0, delay_ms);
  std::fflush(stdout);
  while (signals.received() == 0) {
    int timeout_ms = 100;
    if (!queue.empty()) {
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(queue.front().due - Clock::now());
      timeout_ms = static_cast<int>(std::max<std::int64_t>(0, wait.count()));
    }
    pollfd fds[2] = {{ports[0].fd, POLLIN, 0}, {ports[1].fd, POLLIN, 0}};
    const int n = poll(fds, 2, timeout_ms);
    if (n < 0 && errno != EINTR) {
      std::fprintf(stderr, "msl_netns_relay: poll: %s\n", std::strerror(errno));
      return 1;
    }
    for (int i = 0; i < 2 && n > 0; ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      sockaddr_ll from{};
      iovec iov{buffer.data(), buffer.size()};
      alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(tpacket_auxdata))];
      msghdr msg{};
      msg.msg_name = &from;
      msg.msg_namelen = sizeof from;
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t got = recvmsg(ports[i].fd, &msg, MSG_DONTWAIT);
      if (got <= 0 || from.sll_pkttype == PACKET_OUTGOING) continue;  // what this relay sent itself
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_PACKET || c->cmsg_type != PACKET_AUXDATA) continue;
        tpacket_auxdata aux{};
        std::memcpy(&aux, CMSG_DATA(c), sizeof aux);
        if (aux.tp_status & TP_STATUS_CSUMNOTREADY)
          clear_pending_udp_checksum(buffer.data(), static_cast<std::size_t>(got));
      }
      if (drop(rng)) {
        ++ports[i].dropped;
        continue;
      }
      ++ports[i].forwarded;
      queue.push_back({Clock::now() + delay, 1 - i, {buffer.begin(), buffer.begin() + got}});
    }
    const auto now = Clock::now();
    while (!queue.empty() && queue.front().due <= now) {
      const Pending& p = queue.front();
      // A full send buffer drops the frame, as a congested link would.
      (void)send(ports[p.to].fd, p.frame.data(), p.frame.size(), MSG_DONTWAIT);
      queue.pop_front();
    }
  }
  std::printf(
      "netns_relay: %s->%s forwarded %llu dropped %llu, %s->%s forwarded %llu dropped %llu\n",
      ports[0].name.c_str(), ports[1].name.c_str(), static_cast<unsigned long long>(ports[0].forwarded),
      static_cast<unsigned long long>(ports[0].dropped), ports[1].name.c_str(), ports[0].name.c_str(),
      static_cast<unsigned long long>(ports[1].forwarded), static_cast<unsigned long long>(ports[1].dropped));
  for (Port& p : ports) close(p.fd);
  return 0;
}
