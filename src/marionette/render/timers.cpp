#include "marionette/render/timers.hpp"

#include <ctime>

namespace marionette {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

GpuTimer::GpuTimer() {
  for (gl::Query& q : queries_) q = gl::make_query();
}

void GpuTimer::begin() {
  if (pending_[next_]) {
    // Four frames on, the oldest result is in; reading it frees the query.
    GLuint64 ns = 0;
    glGetQueryObjectui64v(queries_[next_].get(), GL_QUERY_RESULT, &ns);
    latest_ = static_cast<double>(ns) * 1e-6;
    pending_[next_] = false;
  }
  glBeginQuery(GL_TIME_ELAPSED, queries_[next_].get());
}

void GpuTimer::end() {
  glEndQuery(GL_TIME_ELAPSED);
  pending_[next_] = true;
  next_ = (next_ + 1) % kInFlight;
}

double GpuTimer::milliseconds() {
  // Oldest first, so that the last one read is the newest that has arrived.
  for (int i = 0; i < kInFlight; ++i) {
    const int slot = (next_ + i) % kInFlight;
    if (!pending_[slot]) continue;
    GLint available = 0;
    glGetQueryObjectiv(queries_[slot].get(), GL_QUERY_RESULT_AVAILABLE, &available);
    if (available == 0) break;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(queries_[slot].get(), GL_QUERY_RESULT, &ns);
    latest_ = static_cast<double>(ns) * 1e-6;
    pending_[slot] = false;
  }
  return latest_;
}

}  // namespace marionette
