#include "steerfeel/lcm/timing.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>

namespace steerfeel::lcmio {

WaitResult WaitReadable(int fd, double wait_s) {
  if (fd < 0) return WaitResult::kFailed;
  wait_s = std::max(0.0, wait_s);
  pollfd p{fd, POLLIN, 0};
  const double whole = std::floor(wait_s);
  timespec ts{static_cast<time_t>(whole), static_cast<long>((wait_s - whole) * 1e9)};
  const int r = ppoll(&p, 1, &ts, nullptr);
  if (r < 0) return errno == EINTR ? WaitResult::kTimeout : WaitResult::kFailed;
  if (r == 0) return WaitResult::kTimeout;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return WaitResult::kFailed;
  return WaitResult::kReadable;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(
      std::clamp(std::ceil(q * static_cast<double>(v.size())) - 1.0, 0.0,
                 static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void PeriodErrorWindow::Add(double error_s) {
  if (errors_s_.size() < kMaxSamples) errors_s_.push_back(error_s);
  max_s_ = std::max(max_s_, error_s);
}

void PeriodErrorWindow::Report(status_t* s) {
  s->period_error_p50_s = Percentile(errors_s_, 0.50);
  s->period_error_p99_s = Percentile(errors_s_, 0.99);
  s->period_error_max_s = max_s_;
  errors_s_.clear();
  max_s_ = 0.0;
}

}  // namespace steerfeel::lcmio
