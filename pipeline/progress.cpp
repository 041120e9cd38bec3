#include "pipeline/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace granudrag::pipeline {

using Clock = std::chrono::steady_clock;

struct ProgressBoard::Entry {
  std::string label;
  double done = 0, total = 0;
  std::string unit;
  Clock::time_point started = Clock::now();
  Clock::time_point last_plain = Clock::now();
  std::string line() const {
    double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    char buf[256];
    if (total > 0) {
      double rate = elapsed > 0 ? done / elapsed : 0;
      double eta = rate > 0 ? (total - done) / rate : 0;
      std::snprintf(buf, sizeof buf, "%5.1f%% %.0f/%.0f %s, %.3g %s/s, ETA %s",
                    100.0 * done / total, done, total, unit.c_str(), rate, unit.c_str(),
                    format_duration(eta).c_str());
    } else if (done > 0) {
      std::snprintf(buf, sizeof buf, "%.0f %s, %s elapsed", done, unit.c_str(),
                    format_duration(elapsed).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "running, %s elapsed", format_duration(elapsed).c_str());
    }
    return label + ": " + buf;
  }
};

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  long t = std::lround(s);
  char buf[64];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string overall_progress_line(std::size_t done, std::size_t total, std::size_t cached,
                                  std::size_t computed, std::size_t failed, std::size_t running,
                                  double eta_seconds) {
  std::string out = "granudrag: " + std::to_string(done) + "/" + std::to_string(total) +
                    " tasks done (" + std::to_string(cached) + " cached, " +
                    std::to_string(computed) + " computed";
  if (failed) out += ", " + std::to_string(failed) + " failed";
  out += ")";
  if (running) out += ", " + std::to_string(running) + " running";
  if (eta_seconds >= 0 && done < total) out += ", ETA " + format_duration(eta_seconds);
  return out;
}

class BoardTaskProgress final : public TaskProgress {
 public:
  BoardTaskProgress(ProgressBoard& board, ProgressBoard::Entry* e) : board_(board), e_(e) {}
  ~BoardTaskProgress() override { board_.finish(e_); }
  void update(double done, double total, const std::string& unit) override {
    {
      std::lock_guard<std::mutex> lock(board_.mu_);
      e_->done = done;
      e_->total = total;
      e_->unit = unit;
    }
    board_.report(e_);
  }
  void note(const std::string& message) override { board_.log(e_->label + ": " + message); }

 private:
  ProgressBoard& board_;
  ProgressBoard::Entry* e_;
};

ProgressBoard::ProgressBoard(std::ostream& out, bool live, double plain_interval_seconds)
    : out_(out), live_(live), plain_interval_(plain_interval_seconds) {
  if (const char* env = std::getenv("GRANUDRAG_PROGRESS_INTERVAL"))
    plain_interval_ = std::atof(env);
  if (live_) renderer_ = std::thread([this] { render_loop(); });
}

ProgressBoard::~ProgressBoard() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (renderer_.joinable()) renderer_.join();
  std::lock_guard<std::mutex> lock(mu_);
  clear_locked();
  if (!status_.empty() && (live_ || !status_printed_)) out_ << status_ << "\n";
  out_.flush();
}

bool ProgressBoard::terminal_is_live() {
  const char* ci = std::getenv("CI");
  return ::isatty(STDERR_FILENO) && !(ci && *ci);
}

std::unique_ptr<TaskProgress> ProgressBoard::start(const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  entries_.push_back(std::make_unique<Entry>());
  Entry* e = entries_.back().get();
  e->label = label;
  return std::make_unique<BoardTaskProgress>(*this, e);
}

void ProgressBoard::finish(Entry* e) {
  std::lock_guard<std::mutex> lock(mu_);
  clear_locked();
  entries_.remove_if([e](const std::unique_ptr<Entry>& p) { return p.get() == e; });
  if (live_) redraw_locked();
}

void ProgressBoard::set_quiet(bool quiet) {
  std::lock_guard<std::mutex> lock(mu_);
  quiet_ = quiet;
  if (quiet_) live_ = false;  // the renderer draws nothing while quiet
}

void ProgressBoard::report(Entry* e) {
  if (live_) return;  // the renderer thread draws
  std::lock_guard<std::mutex> lock(mu_);
  if (quiet_) return;
  auto now = Clock::now();
  if (std::chrono::duration<double>(now - e->last_plain).count() < plain_interval_) return;
  e->last_plain = now;
  out_ << e->line() << "\n";
  out_.flush();
}

void ProgressBoard::log(const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  if (quiet_) return;
  clear_locked();
  out_ << line << "\n";
  if (live_) redraw_locked();
  out_.flush();
}

void ProgressBoard::warn(const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  clear_locked();
  out_ << line << "\n";
  if (live_) redraw_locked();
  out_.flush();
}

void ProgressBoard::set_status(const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  if (line == status_) return;
  status_ = line;
  status_printed_ = false;
  if (quiet_) {
    status_printed_ = true;
    return;
  }
  if (live_) {
    redraw_locked();
    return;
  }
  auto now = Clock::now();
  if (status_.empty() ||
      std::chrono::duration<double>(now - status_printed_at_).count() < plain_interval_)
    return;
  out_ << status_ << "\n";
  out_.flush();
  status_printed_ = true;
  status_printed_at_ = now;
}

void ProgressBoard::clear_locked() {
  if (!live_ || drawn_lines_ == 0) return;
  for (int i = 0; i < drawn_lines_; ++i) out_ << "\x1b[1A\x1b[2K";
  out_ << "\r";
  drawn_lines_ = 0;
}

void ProgressBoard::redraw_locked() {
  clear_locked();
  for (const auto& e : entries_) {
    std::string l = e->line();
    if (l.size() > 150) l.resize(150);
    out_ << l << "\n";
    ++drawn_lines_;
  }
  if (!status_.empty()) {
    out_ << status_.substr(0, 150) << "\n";
    ++drawn_lines_;
  }
  out_.flush();
}

void ProgressBoard::render_loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::milliseconds(250));
    if (stop_) break;
    if (live_) redraw_locked();
  }
}

}  // namespace granudrag::pipeline
