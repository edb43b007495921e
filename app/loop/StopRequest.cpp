#include "StopRequest.h"

#include <csignal>

namespace primservo {
namespace {

volatile std::sig_atomic_t g_signal = 0;
struct sigaction g_previous_int, g_previous_term;

extern "C" void onStopSignal(int signal) {
  g_signal = signal;
  // The next one is not caught: a second Ctrl-C ends a run that does not stop.
  std::signal(signal, SIG_DFL);
}

}  // namespace

StopRequest::StopRequest() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // writes to the log are not cut short
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

StopRequest::~StopRequest() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

bool StopRequest::requested() { return g_signal != 0; }
int StopRequest::signalNumber() { return g_signal; }
std::string StopRequest::signalName() {
  switch (g_signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return g_signal ? "signal " + std::to_string(g_signal) : "";
  }
}
void StopRequest::clear() { g_signal = 0; }

}  // namespace primservo
