// Progress display for running tasks.
//
// On a terminal (stderr is a tty and $CI is unset) a live block shows one line
// per running task -- done/total, rate, ETA -- redrawn a few times a second,
// with permanent log lines printed above it. Elsewhere (CI, pipes) the same
// information comes as plain log lines, at most one per task every
// `plain_interval` seconds.
//
// A status line (set_status: an executor's pending / running / done /
// failed counts) is drawn under the running tasks on a terminal; elsewhere
// it is printed when it changes, at most once every `plain_interval`
// seconds, and its last value once more when the board closes.
//
// Quiet (--quiet): no progress, no status and no log lines, only warn()
// lines (failures, damaged artifacts) -- the command's summary is printed by
// its caller.
#pragma once

#include <chrono>
#include <condition_variable>
#include <list>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

#include "pipeline/stage.h"

namespace granudrag::pipeline {

class ProgressBoard {
 public:
  ProgressBoard(std::ostream& out, bool live, double plain_interval_seconds = 30.0);
  ~ProgressBoard();
  ProgressBoard(const ProgressBoard&) = delete;
  ProgressBoard& operator=(const ProgressBoard&) = delete;

  // True when stderr is a terminal and the CI variable is not set.
  static bool terminal_is_live();

  // Quiet (see above); before any task starts.
  void set_quiet(bool quiet);

  std::unique_ptr<TaskProgress> start(const std::string& label);
  // An informational line (not shown when quiet).
  void log(const std::string& line);
  // A line that is shown even when quiet: a failure, a damaged artifact.
  void warn(const std::string& line);
  // Replaces the status line (empty: none).
  void set_status(const std::string& line);

  struct Entry;

 private:
  friend class BoardTaskProgress;
  void finish(Entry* e);
  void report(Entry* e);
  void redraw_locked();
  void clear_locked();
  void render_loop();

  std::ostream& out_;
  bool live_;
  double plain_interval_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::list<std::unique_ptr<Entry>> entries_;
  int drawn_lines_ = 0;
  std::string status_;
  bool status_printed_ = true;  // plain mode: the last value has been printed
  std::chrono::steady_clock::time_point status_printed_at_{};
  bool stop_ = false;
  bool quiet_ = false;
  std::thread renderer_;
};

// "1h02m", "3m05s", "12s"
std::string format_duration(double seconds);

// The overall line of a run: "granudrag: k/N tasks done (c cached, m
// computed[, f failed]), r running, ETA t" (ETA left out when negative:
// unknown).
std::string overall_progress_line(std::size_t done, std::size_t total, std::size_t cached,
                                  std::size_t computed, std::size_t failed, std::size_t running,
                                  double eta_seconds);

}  // namespace granudrag::pipeline
