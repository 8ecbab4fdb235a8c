#pragma once
// A Modbus TCP server for fault tests: it knows the right answer to every request and
// lets the test decide what to send instead (a wrong echo, a wrong count, stray bytes,
// an exception, fuzz), when (delays), or to hang up. Listens on 127.0.0.1 at a port the
// kernel picks, one connection at a time.
// Thread contract: its own thread; every public member from any thread.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fovea::testing {

struct FakeRequest {
    std::uint16_t tid = 0;
    std::uint8_t unit = 0;
    std::uint8_t function = 0;
    std::uint16_t address = 0;
    std::uint16_t count = 0;  // quantity (reads, FC 15/16); 1 for FC 5/6
    std::uint64_t index = 0;  // 0 for the first request the server ever saw
};

struct FakeReply {
    std::vector<std::uint8_t> bytes;  // the whole ADU (MBAP header and PDU)
    int delay_ms = 0;
    bool close = false;   // hang up after sending
    bool silent = false;  // send nothing at all
};

// Gets the request and the correct reply; returns what to do.
using Responder = std::function<FakeReply(const FakeRequest&, FakeReply correct)>;

class FakeServer {
  public:
    // Holding register i holds holding_value(i); input register i input_value(i); coil i is
    // (i % 3 == 0); discrete input i is (i % 2 == 0). Tables span 0..9999.
    static std::uint16_t holding_value(int i) { return static_cast<std::uint16_t>(1000 + 7 * i); }
    static std::uint16_t input_value(int i) { return static_cast<std::uint16_t>(20000 + i); }

    // port 0: any free port.
    explicit FakeServer(int port = 0);
    ~FakeServer();
    FakeServer(const FakeServer&) = delete;
    FakeServer& operator=(const FakeServer&) = delete;

    int port() const { return port_; }
    void set_responder(Responder r);
    void set_holding(int address, std::uint16_t value);
    std::uint16_t holding(int address) const;
    // Stops listening and drops the connection (a killed server); start() again later.
    void stop();
    bool start();

    std::uint64_t requests() const { return requests_.load(); }
    std::uint64_t writes() const { return writes_.load(); }
    std::uint64_t connections() const { return connections_.load(); }

    // Sets a reply's byte count and the MBAP length to match its (changed) PDU.
    static void fix_lengths(std::vector<std::uint8_t>& adu);

  private:
    void run();
    void serve(int fd);
    FakeReply answer(const std::vector<std::uint8_t>& adu, FakeRequest& request);

    int port_;
    int listen_fd_ = -1;
    std::thread thread_;
    std::atomic<bool> stopping_{false};
    mutable std::mutex mutex_;
    Responder responder_;
    std::vector<std::uint16_t> holding_, input_;
    std::vector<std::uint8_t> coils_, discrete_;
    std::atomic<std::uint64_t> requests_{0}, writes_{0}, connections_{0};
};

}  // namespace fovea::testing
