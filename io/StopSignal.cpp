#include "io/StopSignal.hpp"

#include <csignal>
#include <stdexcept>

namespace cgdem::io {

namespace {

volatile std::sig_atomic_t receivedSignal = 0;
bool installed = false;
struct sigaction previousInt {}, previousTerm {};

extern "C" void recordSignal(int signal) {
    receivedSignal = signal;
    // The next one of the same kind is not caught: an impatient user can still kill the run.
    std::signal(signal, SIG_DFL);
}

} // namespace

StopSignal::StopSignal() {
    if (installed) throw std::logic_error("StopSignal: already installed");
    receivedSignal = 0;
    struct sigaction action {};
    action.sa_handler = recordSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;   // system calls of the step (file writes) resume instead of failing
    sigaction(SIGINT, &action, &previousInt);
    sigaction(SIGTERM, &action, &previousTerm);
    installed = true;
}

StopSignal::~StopSignal() {
    sigaction(SIGINT, &previousInt, nullptr);
    sigaction(SIGTERM, &previousTerm, nullptr);
    installed = false;
}

int StopSignal::received() const { return receivedSignal; }

} // namespace cgdem::io
