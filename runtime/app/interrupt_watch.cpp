#include "runtime/app/interrupt_watch.h"

#include <fcntl.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>

namespace fovea::runtime::app {

namespace {

constexpr char kInterrupt = 'i';
constexpr char kQuit = 'q';

// The write end of the pipe of the one watch; read by the handler, so lock-free.
std::atomic<int> g_interrupt_fd{-1};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_interrupt_signal(int) {
    const int saved = errno;
    const int fd = g_interrupt_fd.load();
    if (fd >= 0) (void)!::write(fd, &kInterrupt, 1);  // a full pipe has enough of them
    errno = saved;
}

}  // namespace

InterruptWatch::InterruptWatch(std::function<void()> on_interrupt)
    : on_interrupt_(std::move(on_interrupt)) {
    [[maybe_unused]] const int made = ::pipe2(pipe_, O_CLOEXEC);
    assert(made == 0 && g_interrupt_fd.load() < 0);
    ::fcntl(pipe_[1], F_SETFL, O_NONBLOCK);  // the handler must never block
    g_interrupt_fd.store(pipe_[1]);
    struct sigaction action {};
    action.sa_handler = on_interrupt_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &action, &previous_int_);
    ::sigaction(SIGTERM, &action, &previous_term_);
    thread_ = std::thread([this] { watch(); });
}

InterruptWatch::~InterruptWatch() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
    g_interrupt_fd.store(-1);
    // Blocking write: the quit byte must arrive even behind a pipe full of interrupts.
    ::fcntl(pipe_[1], F_SETFL, 0);
    while (::write(pipe_[1], &kQuit, 1) < 0 && errno == EINTR) {
    }
    thread_.join();
    ::close(pipe_[0]);
    ::close(pipe_[1]);
}

void InterruptWatch::watch() {
    for (char c = 0;;) {
        const auto n = ::read(pipe_[0], &c, 1);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0 || c == kQuit) return;
        interrupted_.store(true);
        if (on_interrupt_) on_interrupt_();
    }
}

}  // namespace fovea::runtime::app
