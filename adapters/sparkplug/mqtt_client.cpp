#include "adapters/sparkplug/mqtt_client.h"

#include <mosquitto.h>

#include <charconv>
#include <cstring>
#include <fstream>
#include <mutex>
#include <utility>

namespace fovea::adapters::sparkplug {

namespace {

std::once_flag library_ready;

std::string error_text(int rc) {
    return rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno))
                                : std::string(mosquitto_strerror(rc));
}

models::Expected<std::string, std::string> read_password(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) return models::unexpected("cannot read the password file '" + file.string() + "'");
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
}

}  // namespace

models::Expected<BrokerAddress, std::string> parse_broker_url(std::string_view url) {
    BrokerAddress a;
    std::string_view rest = url;
    if (rest.starts_with("mqtt://")) {
        rest.remove_prefix(7);
    } else if (rest.starts_with("mqtts://")) {
        rest.remove_prefix(8);
        a.tls = true;
        a.port = 8883;
    } else {
        return models::unexpected("'" + std::string(url) +
                                  "' is not a broker URL (mqtt://HOST:PORT or mqtts://HOST:PORT)");
    }
    if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
    const auto colon = rest.rfind(':');
    std::string_view host = rest.substr(0, colon);
    if (colon != std::string_view::npos) {
        const std::string_view port = rest.substr(colon + 1);
        int value = 0;
        const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
        if (ec != std::errc{} || end != port.data() + port.size() || value < 1 || value > 65535)
            return models::unexpected("'" + std::string(url) + "': the port '" + std::string(port) +
                                      "' is not a number from 1 to 65535");
        a.port = value;
    }
    if (host.empty() || host.find('/') != std::string_view::npos)
        return models::unexpected("'" + std::string(url) + "' names no host");
    a.host = std::string(host);
    return a;
}

MqttClient::MqttClient(MqttHandlers handlers, BrokerAddress address, std::int64_t keepalive_ns)
    : handlers_(std::move(handlers)),
      address_(std::move(address)),
      keepalive_s_(static_cast<int>(std::max<std::int64_t>(1, keepalive_ns / 1'000'000'000))) {}

models::Expected<std::unique_ptr<MqttClient>, std::string> MqttClient::create(
    const ConnectionConfig& config, const std::string& client_id, MqttHandlers handlers) {
    std::call_once(library_ready, [] { mosquitto_lib_init(); });
    auto address = parse_broker_url(config.broker);
    if (!address) return models::unexpected(std::move(address).error());
    std::unique_ptr<MqttClient> client(
        new MqttClient(std::move(handlers), std::move(*address), config.keepalive_ns));
    // clean session: a new connection starts afresh (Sparkplug 3.0, 7.1 and 7.2 ask for
    // it), so nothing of an old session is replayed behind a new birth.
    client->mosq_ = mosquitto_new(client_id.c_str(), true, client.get());
    if (!client->mosq_) return models::unexpected("mosquitto_new: " + error_text(MOSQ_ERR_ERRNO));
    mosquitto_int_option(client->mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    // Nagle's algorithm held an NDATA back until the broker acknowledged the one before
    // (a delayed ACK away): batches are already as large as they should be.
    mosquitto_int_option(client->mosq_, MOSQ_OPT_TCP_NODELAY, 1);
    mosquitto_connect_callback_set(client->mosq_, &MqttClient::on_connect);
    mosquitto_disconnect_callback_set(client->mosq_, &MqttClient::on_disconnect);
    mosquitto_message_callback_set(
        client->mosq_, [](mosquitto*, void* self, const mosquitto_message* m) {
            auto& c = *static_cast<MqttClient*>(self);
            if (!c.handlers_.message) return;
            c.handlers_.message(m->topic, {static_cast<const std::uint8_t*>(m->payload),
                                           static_cast<std::size_t>(m->payloadlen)});
        });
    mosquitto_publish_callback_set(client->mosq_, [](mosquitto*, void* self, int mid) {
        auto& c = *static_cast<MqttClient*>(self);
        if (c.handlers_.published) c.handlers_.published(mid);
    });
    mosquitto_reconnect_delay_set(client->mosq_, 1, 10, true);
    if (!config.username.empty()) {
        std::string password;
        if (!config.password_file.empty()) {
            auto read = read_password(config.password_file);
            if (!read) return models::unexpected(std::move(read).error());
            password = std::move(*read);
        }
        const int rc =
            mosquitto_username_pw_set(client->mosq_, config.username.c_str(),
                                      config.password_file.empty() ? nullptr : password.c_str());
        if (rc != MOSQ_ERR_SUCCESS)
            return models::unexpected("username and password: " + error_text(rc));
    }
    if (client->address_.tls) {
        const std::string ca = config.ca_file.string();
        const int rc =
            mosquitto_tls_set(client->mosq_, ca.empty() ? nullptr : ca.c_str(),
                              ca.empty() ? "/etc/ssl/certs" : nullptr, nullptr, nullptr, nullptr);
        if (rc != MOSQ_ERR_SUCCESS)
            return models::unexpected("TLS with the CA '" + (ca.empty() ? "/etc/ssl/certs" : ca) +
                                      "': " + error_text(rc));
    }
    return client;
}

MqttClient::~MqttClient() {
    stop();
    if (mosq_) mosquitto_destroy(mosq_);
}

void MqttClient::set_will(const MqttWill& will) {
    mosquitto_will_set(mosq_, will.topic.c_str(), static_cast<int>(will.payload.size()),
                       will.payload.data(), will.qos, will.retain);
}

models::Expected<void, std::string> MqttClient::start() {
    if (started_) return {};
    int rc = mosquitto_loop_start(mosq_);
    if (rc != MOSQ_ERR_SUCCESS)
        return models::unexpected("mosquitto_loop_start: " + error_text(rc));
    started_ = true;
    // An unreachable broker is no error here: the network thread keeps retrying.
    rc = mosquitto_connect_async(mosq_, address_.host.c_str(), address_.port, keepalive_s_);
    if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO)
        return models::unexpected("connect to " + address_.host + ":" +
                                  std::to_string(address_.port) + ": " + error_text(rc));
    return {};
}

void MqttClient::stop() {
    if (!started_) return;
    started_ = false;
    mosquitto_disconnect(mosq_);
    mosquitto_loop_stop(mosq_, false);
}

models::Expected<int, std::string> MqttClient::publish(std::string_view topic,
                                                       std::string_view payload, int qos,
                                                       bool retain) {
    int mid = 0;
    const std::string t(topic);
    const int rc = mosquitto_publish(mosq_, &mid, t.c_str(), static_cast<int>(payload.size()),
                                     payload.data(), qos, retain);
    if (rc != MOSQ_ERR_SUCCESS) return models::unexpected(error_text(rc));
    return mid;
}

models::Expected<void, std::string> MqttClient::subscribe(std::string_view filter, int qos) {
    const std::string f(filter);
    const int rc = mosquitto_subscribe(mosq_, nullptr, f.c_str(), qos);
    if (rc != MOSQ_ERR_SUCCESS) return models::unexpected(error_text(rc));
    return {};
}

void MqttClient::on_connect(mosquitto*, void* self, int rc) {
    auto& c = *static_cast<MqttClient*>(self);
    c.refused_ = rc != 0;
    if (rc == 0) {
        if (c.handlers_.connected) c.handlers_.connected();
    } else if (c.handlers_.disconnected) {
        c.handlers_.disconnected(mosquitto_connack_string(rc));
    }
}

void MqttClient::on_disconnect(mosquitto*, void* self, int rc) {
    auto& c = *static_cast<MqttClient*>(self);
    // The disconnect that follows a refused CONNACK says only "refused": the reason
    // (not authorised, bad user name) went out with on_connect.
    if (std::exchange(c.refused_, false)) return;
    if (c.handlers_.disconnected)
        c.handlers_.disconnected(rc == 0 ? "disconnected" : error_text(rc));
}

}  // namespace fovea::adapters::sparkplug
