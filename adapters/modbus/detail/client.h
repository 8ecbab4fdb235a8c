#pragma once
// One libmodbus context and what Fovea adds around it: our own TCP connect (poll(), a
// timeout, and the FD_SETSIZE guard before libmodbus ever calls select() on the socket),
// replies checked beyond what libmodbus 3.1.6 checks (returned count, stray bytes after
// the reply), errors classified as Outcomes, and the recovery a timeout needs (a late
// reply would otherwise be taken for the answer to the next request).
// Thread contract: one thread only (a libmodbus context is never shared).

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "adapters/modbus/config.h"
#include "adapters/modbus/health.h"
#include "models/expected.h"

struct _modbus;  // libmodbus' modbus_t

namespace fovea::adapters::modbus::detail {

class Client {
  public:
    explicit Client(const LineConfig& line);
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    // Opens the connection or the serial port; the error says why it could not.
    models::Expected<void, std::string> connect();
    void close();
    bool connected() const { return connected_; }
    int fd() const;

    // Selects the device (unit id, timeouts) for the following calls.
    void select_device(const DeviceConfig& device);

    // Reads `count` registers or bits of `table` from `address` into `words` (FC 3/4) or
    // `bits` (FC 1/2, one byte per bit); the buffer must hold exactly `count` entries.
    // The result is Ok only when the reply is well-formed, has the requested count and
    // nothing follows it; otherwise its message says what was wrong.
    PollResult read(Table table, int address, int count, std::span<std::uint16_t> words,
                    std::span<std::uint8_t> bits);

    // FC 5 (one coil), FC 6 (one register) or FC 16 (several registers).
    PollResult write(Table table, int address, std::span<const std::uint16_t> words);

    // After a timeout or a malformed reply: TCP closes the connection (the caller
    // reconnects: nothing late can arrive on a new one); RTU waits until the line has
    // been quiet for two response timeouts, discarding what arrives, then flushes, and
    // the next reply counts only if no second one follows it within a response timeout.
    void recover();
    std::uint64_t bytes_discarded() const { return discarded_; }

  private:
    models::Expected<void, std::string> connect_tcp();
    models::Expected<void, std::string> connect_rtu();
    PollResult classify(int rc, int expected);
    // What is wrong with a reply that looked complete; nullopt when nothing is.
    std::optional<std::string> stray_bytes() const;
    std::optional<std::string> second_reply();
    void drain_serial();

    const LineConfig& line_;
    _modbus* ctx_ = nullptr;
    bool connected_ = false;
    std::int64_t response_timeout_ns_ = 500'000'000;
    std::uint64_t discarded_ = 0;
    bool suspect_ = false;  // RTU: the line was recovered; the next reply is checked twice
};

}  // namespace fovea::adapters::modbus::detail
