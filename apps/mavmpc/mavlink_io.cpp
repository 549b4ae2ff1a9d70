#include "mavlink_io.hpp"

#include <cmath>
#include <csignal>

#include "mavmpc/core/output_files.hpp"

namespace mavmpc::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

const std::atomic<bool>& stop_requested() { return g_stop; }

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

nlohmann::json timing_json(const TimingStats& t) {
  return {{"mean", finite_or_null(t.mean)},
          {"p50", finite_or_null(t.p50)},
          {"p99", finite_or_null(t.p99)},
          {"max", finite_or_null(t.max)},
          {"count", t.count}};
}

nlohmann::json link_stats_json(const mavlink::LinkStats& s) {
  nlohmann::json in = nlohmann::json::object();
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < mavlink::kKnownMessageCount; ++i) {
    in[mavlink::kKnownMessages[i].name] = s.received[i];
    out[mavlink::kKnownMessages[i].name] = s.sent[i];
  }
  nlohmann::json senders = nlohmann::json::array();
  for (std::size_t i = 0; i < s.sender_count; ++i) {
    const mavlink::SenderSequence& p = s.senders[i];
    senders.push_back({{"system_id", p.system_id},
                       {"component_id", p.component_id},
                       {"frames", p.frames},
                       {"sequence_gaps", p.sequence_gaps}});
  }
  return {{"messages_in", in},
          {"messages_out", out},
          {"crc_errors", s.parser.crc_errors},
          {"sequence_gaps", s.sequence_gaps},
          {"senders", senders},
          {"untracked_sender_frames", s.untracked_sender_frames},
          {"unknown_messages", s.parser.unknown_messages},
          {"bad_length", s.parser.bad_length},
          {"signed_rejected", s.parser.signed_rejected},
          {"bad_incompat_flags", s.parser.bad_incompat_flags},
          {"v1_markers", s.parser.v1_markers},
          {"garbage_bytes", s.parser.garbage_bytes},
          {"send_failures", s.send_failures},
          {"receive_errors", s.receive_errors},
          {"bytes_in", s.bytes_received},
          {"bytes_out", s.bytes_sent}};
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, text);
}

}  // namespace mavmpc::cli
