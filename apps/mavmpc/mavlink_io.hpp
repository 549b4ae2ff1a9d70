#pragma once
// Shared by `mavmpc fly` and `mavmpc sim`: link statistics as JSON, the signal flag, and the
// text file writer of their outputs.
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "mavmpc/flight/metrics.hpp"
#include "mavmpc/mavlink/link.hpp"

namespace mavmpc::cli {

/// Set by SIGINT/SIGTERM once install_stop_signals() ran.
const std::atomic<bool>& stop_requested();
void install_stop_signals();

nlohmann::json link_stats_json(const mavlink::LinkStats& s);
nlohmann::json timing_json(const TimingStats& t);
/// The whole file or nothing under its final name (core/output_files.hpp).
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace mavmpc::cli
